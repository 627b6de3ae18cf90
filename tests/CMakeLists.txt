# Tests mirror the layers (tests/qp, tests/hqp, ...); each needs only the layers below it.
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(CppUTest MODULE REQUIRED)  # see cmake/FindCppUTest.cmake for why MODULE
include(cmake/HqpctlTest.cmake)

add_subdirectory(support)
# Data the tests read (copied from the shared test set: users have no ../shared).
set(HQPCTL_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

file(GLOB _hqpctl_children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT _hqpctl_children)
list(REMOVE_ITEM _hqpctl_children support/CMakeLists.txt)
foreach(_child IN LISTS _hqpctl_children)
  get_filename_component(_dir ${_child} DIRECTORY)
  add_subdirectory(${_dir})
endforeach()
