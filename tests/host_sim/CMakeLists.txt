# Tests of the simulation: plant against physics, lockstep and drive models against hand
# computations, short scenario runs with stated tolerances, and (label vcan) the same seed over
# a real vcan0 against loopback, checked with can-utils' candump.
# The controller the vcan test drives the simulation with.
set(HQPCTL_SIM_TEST_CONTROLLER wbc)

if(NOT TARGET hqpctl_sim)
  return()  # no MuJoCo
endif()

hqpctl_add_test(NAME test_host_sim
  SOURCES test_plant.cpp test_lockstep.cpp test_control_loop.cpp test_scenarios.cpp test_robot_drives.cpp
  LIBS hqpctl_sim
  LABELS mujoco
  TIMEOUT 300)
# The faulty bus (unit tests without the plant) and every row of the documented fault table
# on the whole simulation (~1.5 s of simulated time per row).
hqpctl_add_test(NAME test_host_sim_faults
  SOURCES test_fault_bus.cpp test_fault_table.cpp
  LIBS hqpctl_sim
  LABELS mujoco
  TIMEOUT 300)
target_compile_definitions(test_host_sim_faults PRIVATE
  HQPCTL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HQPCTL_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}")
# Processor in the loop, host side (host_sim/sim/pil.h): the SLCAN stream bus against hand-written
# lines, QemuController's error paths with stand-in programs (< 1 s). The closed loop with the
# image: fw_control_pil_* in the cross builds.
hqpctl_add_test(NAME test_host_sim_pil SOURCES test_pil.cpp LIBS hqpctl_sim TIMEOUT 20)
target_compile_definitions(test_host_sim_pil PRIVATE HQPCTL_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}")
if(TARGET hqpctl_plant_render)
  find_package(ZLIB REQUIRED)  # the test decodes the PNG writer's output itself
  hqpctl_add_test(NAME test_host_sim_render SOURCES test_render.cpp LIBS hqpctl_plant_render ZLIB::ZLIB
                  LABELS mujoco TIMEOUT 120)
  target_compile_definitions(test_host_sim_render PRIVATE
    HQPCTL_QUADRUPED_MJCF="${PROJECT_SOURCE_DIR}/host_sim/models/quadruped.xml"
    HQPCTL_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}")
endif()
target_compile_definitions(test_host_sim PRIVATE
  HQPCTL_QUADRUPED_MJCF="${PROJECT_SOURCE_DIR}/host_sim/models/quadruped.xml"
  HQPCTL_MIT_DBC="${PROJECT_SOURCE_DIR}/hal/dbc/quadruped_mit.dbc"
  HQPCTL_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}")

# vcan0: natively where it exists, else inside User-Mode Linux (the runner decides; 77 = skip).
add_test(NAME host_sim.vcan_lockstep
  COMMAND ${PROJECT_SOURCE_DIR}/tests/support/vcan/run_with_vcan.sh
          ${CMAKE_CURRENT_SOURCE_DIR}/vcan_lockstep_test.sh $<TARGET_FILE_DIR:hqp_sim>
          ${CMAKE_CURRENT_BINARY_DIR}/vcan_work ${HQPCTL_SIM_TEST_CONTROLLER})
set(_vcan_env "HQPCTL_VCAN_TIMEOUT=200")
if(HQPCTL_SANITIZE)
  list(APPEND _vcan_env "HQPCTL_VCAN_NO_UML=sanitizer build (ASan shadow memory cannot be mapped in UML)")
endif()
set_tests_properties(host_sim.vcan_lockstep PROPERTIES
  LABELS "vcan;mujoco" TIMEOUT 240 SKIP_RETURN_CODE 77
  ENVIRONMENT "${_vcan_env}")
# The script calls both programs: make sure `ctest` after a partial build still finds them.
add_dependencies(test_host_sim hqp_sim sim_drives)
