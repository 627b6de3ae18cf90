# hqp_sim: the simulation application (host only) and its library, which the tests and
# sim_drives share.
if(NOT TARGET hqpctl_plant)
  return()  # no MuJoCo: see host_sim/plant
endif()
# Processor in the loop (hqp_sim --controller-on qemu-m7|qemu-m4f, pil.h): the fw_control images
# of the cross builds (presets cortex-m7, cortex-m4f), compiled in as defaults (--image overrides).
set(HQPCTL_FW_CONTROL_M7 "${PROJECT_SOURCE_DIR}/build/cortex-m7/bin/fw_control.elf" CACHE FILEPATH
  "fw_control image of the cortex-m7 build, for hqp_sim --controller-on qemu-m7")
set(HQPCTL_FW_CONTROL_M4F "${PROJECT_SOURCE_DIR}/build/cortex-m4f/bin/fw_control.elf" CACHE FILEPATH
  "fw_control image of the cortex-m4f build, for hqp_sim --controller-on qemu-m4f")
add_library(hqpctl_sim STATIC bus_meter.cpp can_bits.cpp command_check.cpp csv_log.cpp fault_bus.cpp fault_spec.cpp fault_table.cpp pil.cpp recorder.cpp run.cpp scenario.cpp
  sim_bus.cpp sim_robot.cpp wbc_setup.cpp)
target_include_directories(hqpctl_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(hqpctl_sim PRIVATE
  HQPCTL_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/host_sim/models/quadruped.xml"
  HQPCTL_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/host_sim/scripts/plot_run.gp"
  HQPCTL_FW_CONTROL_M7="${HQPCTL_FW_CONTROL_M7}" HQPCTL_FW_CONTROL_M4F="${HQPCTL_FW_CONTROL_M4F}")
target_link_libraries(hqpctl_sim PUBLIC hqpctl_plant hqpctl_control_loop hqpctl_replay hqpctl_hal_mit hqpctl_hal_can hqpctl_hal_sim hqpctl_hal_linux PRIVATE hqpctl_warnings)

if(TARGET hqpctl_control_loop_wbc)
  target_link_libraries(hqpctl_sim PUBLIC hqpctl_control_loop_wbc)
  target_compile_definitions(hqpctl_sim PRIVATE HQPCTL_HAVE_WBC=1)
else()
  target_compile_definitions(hqpctl_sim PRIVATE HQPCTL_HAVE_WBC=0)
endif()

if(TARGET hqpctl_plant_render)
  target_link_libraries(hqpctl_sim PUBLIC hqpctl_plant_render)
  target_compile_definitions(hqpctl_sim PRIVATE HQPCTL_HAVE_RENDER=1)
else()
  target_compile_definitions(hqpctl_sim PRIVATE HQPCTL_HAVE_RENDER=0)
endif()

add_executable(hqp_sim main.cpp)
target_link_libraries(hqp_sim PRIVATE hqpctl_sim hqpctl_warnings)
