# hqpctl_add_test(NAME <exe> SOURCES <...> [LIBS <...>] [LABELS <...>] [TIMEOUT <s>])
#
# Builds a CppUTest executable and registers each of its tests (group.name) with CTest, so
# `ctest` reports every test. Discovery runs when ctest starts (TEST_INCLUDE_FILES), by asking
# the executable itself (`-ln`). Why not CppUTest's own cpputest_buildtime_discover_tests: it
# rewrites CTestTestfile.cmake after linking, so any re-configure without a relink silently
# drops every discovered test; a test list that can vanish unnoticed is worse than none.
set(HQPCTL_TEST_DISCOVER_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/CppUTestDiscover.cmake)

function(hqpctl_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE hqpctl_test_support hqpctl_warnings ${T_LIBS})
  set(_include ${CMAKE_CURRENT_BINARY_DIR}/${T_NAME}_tests.cmake)
  set(_list ${CMAKE_CURRENT_BINARY_DIR}/${T_NAME}_list.cmake)
  file(WRITE ${_include}.in
    "execute_process(COMMAND \"${CMAKE_COMMAND}\" -DEXE=$<TARGET_FILE:${T_NAME}> -DOUT=${_list}"
    " -DPREFIX=${T_NAME} \"-DLABELS=${T_LABELS}\" -DTIMEOUT=${T_TIMEOUT}"
    " -P \"${HQPCTL_TEST_DISCOVER_SCRIPT}\")\n"
    "include(\"${_list}\")\n")
  file(GENERATE OUTPUT ${_include} INPUT ${_include}.in)
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_include})
endfunction()
