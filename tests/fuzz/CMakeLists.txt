# libFuzzer targets for every byte parser of hqpctl (see README.md). Built only by the `fuzz`
# preset (HQPCTL_FUZZ=ON, clang): the top-level CMakeLists.txt hands over to this file, which
# adds the libraries the targets link (EXCLUDE_FROM_ALL: only what a target needs is built),
# every one of them compiled with coverage instrumentation, ASan and UBSan.
if(NOT HQPCTL_FUZZ)
  return()  # tests/CMakeLists.txt adds every folder; the other builds have no fuzz targets
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang (libFuzzer): configure with --preset fuzz")
endif()

set(HQPCTL_FUZZ_SMOKE_SECONDS 12 CACHE STRING "Seconds per target of the ctest smoke run (label fuzz)")
option(HQPCTL_FUZZ_STRICT "Assert the properties of the hal/mit, hal/odrive findings too (fixed; OFF skips them, README)" ON)

add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                    -fno-omit-frame-pointer)
add_link_options(-fsanitize=address,undefined)

# The project's libraries, as the main build defines them (same sources, same usage rules).
add_subdirectory(${PROJECT_SOURCE_DIR}/core ${CMAKE_BINARY_DIR}/core EXCLUDE_FROM_ALL)
add_subdirectory(${PROJECT_SOURCE_DIR}/hal ${CMAKE_BINARY_DIR}/hal EXCLUDE_FROM_ALL)
foreach(_tool hqp_solve mjcf2model)
  add_subdirectory(${PROJECT_SOURCE_DIR}/host_sim/tools/${_tool} ${CMAKE_BINARY_DIR}/tools/${_tool} EXCLUDE_FROM_ALL)
endforeach()

enable_testing()
set(_run ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh)

# hqpctl_add_fuzzer(NAME <target> SOURCES <...> LIBS <...> [EXCEPTIONS])
# Builds fuzz_<target> and registers the smoke run fuzz.<target>: HQPCTL_FUZZ_SMOKE_SECONDS of
# fuzzing, starting from the committed corpus corpus/<target> (read only; new inputs and
# crash artifacts go to the build tree).
function(hqpctl_add_fuzzer)
  cmake_parse_arguments(F "EXCEPTIONS" "NAME" "SOURCES;LIBS" ${ARGN})
  set(_exe fuzz_${F_NAME})
  add_executable(${_exe} ${F_SOURCES})
  target_include_directories(${_exe} PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${_exe} PRIVATE ${F_LIBS} hqpctl_warnings)
  target_link_options(${_exe} PRIVATE -fsanitize=fuzzer)
  if(HQPCTL_FUZZ_STRICT)
    target_compile_definitions(${_exe} PRIVATE HQPCTL_FUZZ_STRICT=1)
  endif()
  if(F_EXCEPTIONS)
    set_source_files_properties(${F_SOURCES} PROPERTIES COMPILE_OPTIONS "-fexceptions;-frtti")
  endif()
  add_test(NAME fuzz.${F_NAME}
    COMMAND ${_run} $<TARGET_FILE:${_exe}> ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${F_NAME}
            ${CMAKE_CURRENT_BINARY_DIR}/work/${F_NAME} -max_total_time=${HQPCTL_FUZZ_SMOKE_SECONDS})
  math(EXPR _timeout "${HQPCTL_FUZZ_SMOKE_SECONDS} + 120")
  set_tests_properties(fuzz.${F_NAME} PROPERTIES LABELS fuzz TIMEOUT ${_timeout})
endfunction()

hqpctl_add_fuzzer(NAME mit SOURCES fuzz_mit.cpp LIBS hqpctl_hal_mit)
hqpctl_add_fuzzer(NAME odrive SOURCES fuzz_odrive.cpp LIBS hqpctl_hal_odrive)
hqpctl_add_fuzzer(NAME can_imu SOURCES fuzz_can_imu.cpp LIBS hqpctl_hal_can)
hqpctl_add_fuzzer(NAME lockstep SOURCES fuzz_lockstep.cpp LIBS hqpctl_hal_can)
hqpctl_add_fuzzer(NAME qp_json SOURCES fuzz_qp_json.cpp LIBS hqp_solve_files EXCEPTIONS)
hqpctl_add_fuzzer(NAME hqp_json SOURCES fuzz_hqp_json.cpp LIBS hqp_solve_files EXCEPTIONS)
hqpctl_add_fuzzer(NAME mjcf SOURCES fuzz_mjcf.cpp LIBS hqpctl_mjcf_convert EXCEPTIONS)
