# tests/qp: the dense QP solver. Data (Maros-Meszaros JSON) comes from tests/data.
find_package(nlohmann_json 3 REQUIRED)

hqpctl_add_test(NAME test_qp
  SOURCES test_kkt_random.cpp test_brute_force.cpp test_degenerate.cpp test_warm_start.cpp
          test_alloc.cpp test_timing.cpp test_semidefinite_random.cpp
  LIBS hqpctl_qp TIMEOUT 120)

hqpctl_add_test(NAME test_qp_maros_meszaros SOURCES test_maros_meszaros.cpp
  LIBS hqpctl_qp nlohmann_json::nlohmann_json TIMEOUT 120)
target_compile_definitions(test_qp_maros_meszaros PRIVATE
  HQPCTL_MM_DIR="${HQPCTL_TEST_DATA_DIR}/maros_meszaros")

# The hqp_solve program itself (exit codes, output format), run through std::system.
if(TARGET hqp_solve)
  hqpctl_add_test(NAME test_hqp_solve_tool SOURCES test_hqp_solve_tool.cpp
    LIBS nlohmann_json::nlohmann_json TIMEOUT 60)
  add_dependencies(test_hqp_solve_tool hqp_solve)
  target_compile_definitions(test_hqp_solve_tool PRIVATE
    HQPCTL_HQP_SOLVE="$<TARGET_FILE:hqp_solve>"
    HQPCTL_TOOL_TMP="${CMAKE_CURRENT_BINARY_DIR}"
    HQPCTL_MM_DIR="${HQPCTL_TEST_DATA_DIR}/maros_meszaros")
endif()

# Level QPs from core/hqp's reference cascade that once broke the proximal mode (data/).
hqpctl_add_test(NAME test_qp_hqp_levels SOURCES test_hqp_levels.cpp
  LIBS hqpctl_qp nlohmann_json::nlohmann_json TIMEOUT 60)
target_compile_definitions(test_qp_hqp_levels PRIVATE HQPCTL_QP_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

# The host's baseline and AVX2 copies of the algorithm agree bit for bit (core/qp/
# solver_core_avx2.cpp), and no AVX2-compiled body can be linked in place of a baseline one.
hqpctl_add_test(NAME test_qp_host_simd SOURCES test_host_simd.cpp
  LIBS hqpctl_qp nlohmann_json::nlohmann_json TIMEOUT 120)
target_compile_definitions(test_qp_host_simd PRIVATE
  HQPCTL_MM_DIR="${HQPCTL_TEST_DATA_DIR}/maros_meszaros")
if(TARGET hqpctl_qp AND CMAKE_NM)
  add_test(NAME qp_host_simd_symbols
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_host_simd_symbols.sh ${CMAKE_NM}
            "$<TARGET_OBJECTS:hqpctl_qp>")
endif()

# The adversarial campaign (generator, independent oracle, CI test, long-run driver).
add_subdirectory(adversarial)
