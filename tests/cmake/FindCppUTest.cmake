# FindCppUTest: imported targets CppUTest and CppUTestExt.
#
# Why a find module: Debian 12's libcpputest-dev 4.0-2 installs a CppUTestConfig.cmake whose
# computed prefix is wrong (/usr/lib instead of /usr): it fails with "File or directory
# /usr/lib/include ... does not exist" and its targets point at /usr/lib/lib/libCppUTest.a.
# We find the same headers and static libraries directly.
find_path(CppUTest_INCLUDE_DIR NAMES CppUTest/TestHarness.h)
find_library(CppUTest_LIBRARY NAMES CppUTest)
find_library(CppUTestExt_LIBRARY NAMES CppUTestExt)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CppUTest
  REQUIRED_VARS CppUTest_LIBRARY CppUTestExt_LIBRARY CppUTest_INCLUDE_DIR)

if(CppUTest_FOUND AND NOT TARGET CppUTest)
  add_library(CppUTest STATIC IMPORTED)
  set_target_properties(CppUTest PROPERTIES
    IMPORTED_LOCATION "${CppUTest_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${CppUTest_INCLUDE_DIR}")
  add_library(CppUTestExt STATIC IMPORTED)
  set_target_properties(CppUTestExt PROPERTIES
    IMPORTED_LOCATION "${CppUTestExt_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${CppUTest_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES CppUTest)
endif()
