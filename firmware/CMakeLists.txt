# firmware/: where the math (core/) and the buses (hal/) meet.
#  - target/, smoke/, sizes/, tests/, mpc_quadrotor/: target only (startup, QEMU images, cross-build checks);
#    added in cross builds (NOT HQPCTL_HOST) only.
#  - any other sub-folder with a CMakeLists.txt (control_loop, control_task, replay): host and target.
set(_hqpctl_target_only target smoke sizes tests mpc_quadrotor)

if(NOT HQPCTL_HOST)
  # The top level enables testing only after adding this folder; tests declared in here
  # need it enabled first (CMake copies the setting into sub-folders when they are added).
  enable_testing()
  add_subdirectory(target)  # first: defines hqpctl_add_firmware_image()
endif()

file(GLOB _hqpctl_children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT _hqpctl_children)
foreach(_child IN LISTS _hqpctl_children)
  get_filename_component(_dir ${_child} DIRECTORY)
  if(_dir IN_LIST _hqpctl_target_only)
    if(NOT HQPCTL_HOST AND NOT _dir STREQUAL "target")
      add_subdirectory(${_dir})
    endif()
  else()
    add_subdirectory(${_dir})
  endif()
endforeach()
