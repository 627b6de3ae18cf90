# Adds every sub-folder that has its own CMakeLists.txt, in a fixed (alphabetical) order.
file(GLOB _hqpctl_children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT _hqpctl_children)
foreach(_child IN LISTS _hqpctl_children)
  get_filename_component(_dir ${_child} DIRECTORY)
  add_subdirectory(${_dir})
endforeach()
