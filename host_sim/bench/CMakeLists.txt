# Adds every sub-folder that has its own CMakeLists.txt, in a fixed (alphabetical) order.
# Benchmarks time optimized code and no test runs them: a sanitizer build (host-debug) configures
# them but leaves them out of its default build, which CI's time budget needs
# (`cmake --build build/host-debug --target wbc_bench` still builds one there).
file(GLOB _hqpctl_children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT _hqpctl_children)
foreach(_child IN LISTS _hqpctl_children)
  get_filename_component(_dir ${_child} DIRECTORY)
  if(HQPCTL_SANITIZE)
    add_subdirectory(${_dir} EXCLUDE_FROM_ALL)
  else()
    add_subdirectory(${_dir})
  endif()
endforeach()
