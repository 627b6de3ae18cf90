# firmware/control_task: the control loop as firmware runs it, driven by a timer interrupt
# (control_task.h: overrun policy, instructions per phase), the quadruped's target
# configuration (quadruped_config.h), and, in cross builds, the fw_control image (image/):
# the whole control step with the whole-body controller under QEMU. See firmware/README.md.
add_library(hqpctl_control_task STATIC control_task.cpp)
target_include_directories(hqpctl_control_task PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_control_task PUBLIC hqpctl_control_loop hqpctl_target_rules)

if(HQPCTL_HOST OR NOT TARGET hqpctl_control_loop_wbc)
  return()
endif()

# The image. Its RAM is the point of the sizes table: the stack is sized from the measured
# high-water mark (fw_control prints it; fw_control_sizes checks the margin), not the
# runtime's 64 KiB default.
set(HQPCTL_FW_CONTROL_STACK 16384 CACHE STRING "Stack of the fw_control image, bytes")
hqpctl_add_firmware_image(NAME fw_control
  SOURCES image/fw_control_main.cpp image/system.cpp image/image_args.cpp image/step_stats.cpp
          image/held_link.cpp image/replay_link.cpp image/pc_sampler.cpp
  LIBS hqpctl_control_task hqpctl_control_loop_wbc hqpctl_replay hqpctl_hal_mit
  DEFINITIONS HQPCTL_SCALAR=${HQPCTL_SCALAR} HQPCTL_CORE_NAME="${HQPCTL_TARGET_CORE}"
  NO_TEST)
target_link_options(fw_control PRIVATE -Wl,--defsym=__stack_size=${HQPCTL_FW_CONTROL_STACK})
