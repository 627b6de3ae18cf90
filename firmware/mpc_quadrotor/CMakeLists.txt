# The embedded-MPC benchmark on the target: the quadrotor's 100-step closed loop of
# tests/data/mpc_quadrotor at NH = 10, 20, 30 knot points, one image each (its capacity is the
# horizon, so its RAM is that horizon's), instruction counts per step under -icount shift=0; by
# the condensed factored form (fw_mpc_quadrotor_nh*) and by the Riccati interior point of the
# multiple-shooting QP (fw_mpc_quadrotor_ipm_nh*, memory linear in the horizon).
set(_data ${PROJECT_SOURCE_DIR}/tests/data/mpc_quadrotor)
foreach(_nh 10 20 30)
  set(_gen ${CMAKE_CURRENT_BINARY_DIR}/generated_nh${_nh}/firmware/mpc_quadrotor/quadrotor_data.h)
  add_custom_command(OUTPUT ${_gen}
    COMMAND ${CMAKE_COMMAND} -DOUT=${_gen} -DMODEL=${_data}/model.json
      -DLOOP=${_data}/closed_loop_N${_nh}.json -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_quadrotor.cmake
    DEPENDS ${_data}/model.json ${_data}/closed_loop_N${_nh}.json
      ${CMAKE_CURRENT_SOURCE_DIR}/embed_quadrotor.cmake
    COMMENT "Embedding the quadrotor closed loop (NH = ${_nh})"
    VERBATIM)
  hqpctl_add_firmware_image(NAME fw_mpc_quadrotor_nh${_nh} SOURCES mpc_quadrotor_main.cpp ${_gen}
    LIBS hqpctl_mpc DEFINITIONS HQPCTL_SCALAR=${HQPCTL_SCALAR}
    COUNT_INSTRUCTIONS OUTPUT_REGEX "quadrotor NH=${_nh}: 100 of 100 steps optimal" TIMEOUT 120)
  target_include_directories(fw_mpc_quadrotor_nh${_nh} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated_nh${_nh})
  # The same loop by the linear-memory multiple-shooting path (Riccati interior point).
  hqpctl_add_firmware_image(NAME fw_mpc_quadrotor_ipm_nh${_nh} SOURCES mpc_quadrotor_ipm_main.cpp ${_gen}
    LIBS hqpctl_mpc DEFINITIONS HQPCTL_SCALAR=${HQPCTL_SCALAR}
    COUNT_INSTRUCTIONS OUTPUT_REGEX "quadrotor ipm NH=${_nh}: 100 of 100 steps optimal" TIMEOUT 300)
  target_include_directories(fw_mpc_quadrotor_ipm_nh${_nh} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated_nh${_nh})
endforeach()
