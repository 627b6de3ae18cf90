# Adds every sub-folder that has its own CMakeLists.txt, in a fixed (alphabetical) order.
file(GLOB _hqpctl_children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT _hqpctl_children)
foreach(_child IN LISTS _hqpctl_children)
  get_filename_component(_dir ${_child} DIRECTORY)
  add_subdirectory(${_dir})
endforeach()

# Everything target-side of hal in one name, for firmware/ and host_sim/.
add_library(hqpctl_hal INTERFACE)
target_link_libraries(hqpctl_hal INTERFACE
  hqpctl_hal_can hqpctl_hal_joint hqpctl_hal_mit hqpctl_hal_odrive hqpctl_hal_supervision)

# UBSan's float-cast-overflow check is not part of -fsanitize=undefined; hal turns floats into
# integer codes everywhere, so its sanitized builds (host-debug) check that conversion too.
if(HQPCTL_SANITIZE AND HQPCTL_HOST)
  foreach(_t hqpctl_hal_can hqpctl_hal_mit hqpctl_hal_odrive hqpctl_hal_supervision hqpctl_hal_sim hqpctl_hal_linux)
    if(TARGET ${_t})
      target_compile_options(${_t} PRIVATE -fsanitize=float-cast-overflow)
    endif()
  endforeach()
endif()
