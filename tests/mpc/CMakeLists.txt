# Tests of core/mpc. References (Riccati in long double, the multiple-shooting QP and its KKT
# system, tests/mpc/mpc_test_util.h) share no code with the condensing.
find_package(nlohmann_json 3 REQUIRED)

hqpctl_add_test(NAME test_mpc
  SOURCES test_mpc_lqr.cpp test_mpc_constrained.cpp test_mpc_errors.cpp test_mpc_alloc.cpp
          test_mpc_quadrotor.cpp test_mpc_warm.cpp test_mpc_closed_loop.cpp
          test_mpc_ltv.cpp test_mpc_nonlinear.cpp test_mpc_hqp.cpp
          test_mpc_fleet.cpp test_mpc_riccati_ipm.cpp
  LIBS hqpctl_mpc hqpctl_alloc_counter nlohmann_json::nlohmann_json TIMEOUT 120)
target_compile_definitions(test_mpc PRIVATE HQPCTL_MPC_DATA="${HQPCTL_TEST_DATA_DIR}/mpc_quadrotor")

# mpc_solve (host tool) on tests/mpc/data: hand-worked results, exit codes.
if(TARGET mpc_solve)
  hqpctl_add_test(NAME test_mpc_solve_tool SOURCES test_mpc_solve_tool.cpp
    LIBS nlohmann_json::nlohmann_json TIMEOUT 60)
  add_dependencies(test_mpc_solve_tool mpc_solve)
  target_include_directories(test_mpc_solve_tool PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_mpc_solve_tool PRIVATE
    HQPCTL_MPC_SOLVE="$<TARGET_FILE:mpc_solve>"
    HQPCTL_TOOL_TMP="${CMAKE_CURRENT_BINARY_DIR}"
    HQPCTL_MPC_TOOL_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    HQPCTL_MPC_DATA="${HQPCTL_TEST_DATA_DIR}/mpc_quadrotor")
endif()

# fleet_sim (host tool): formation reached, outputs written, exit codes.
if(TARGET fleet_sim)
  add_test(NAME fleet_sim.run
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:fleet_sim> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fleet_sim_out
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_fleet_sim.cmake)
  set_tests_properties(fleet_sim.run PROPERTIES TIMEOUT 120)
endif()
