# ctest driver for one processor-in-the-loop run (firmware/control_task/CMakeLists.txt): the host
# build's hqp_sim with the controller in QEMU (--controller-on), this tree's fw_control image.
# Passes only if hqp_sim exits 0 (the scenario completed and QEMU's exit status, the image's
# verdict on the link, was 0), the summary says the robot did not fall, and the largest tilt and
# height error after settling are below MAX_TILT_DEG and MAX_HEIGHT_MM.
# Inputs: HOST_SIM, ARGS ('|'-separated), MAX_TILT_DEG, MAX_HEIGHT_MM, TIMEOUT, LABEL;
#         or EXPECT_ERROR (a regex) instead of the bounds: the run must fail with that message.
string(REPLACE "|" ";" _args "${ARGS}")
if(NOT EXISTS "${HOST_SIM}")
  message(FATAL_ERROR "${LABEL}: no ${HOST_SIM} (build the host preset first, as toolchain/test.sh does)")
endif()
execute_process(
  COMMAND ${HOST_SIM} ${_args}
  INPUT_FILE /dev/null
  OUTPUT_VARIABLE _out
  ERROR_VARIABLE _err
  RESULT_VARIABLE _rc
  TIMEOUT ${TIMEOUT})
message("${_out}${_err}")
# The failure path: hqp_sim must fail, and say why (EXPECT_ERROR, a regex), within the timeout.
if(DEFINED EXPECT_ERROR)
  if("${_rc}" STREQUAL "0" OR NOT "${_out}${_err}" MATCHES "${EXPECT_ERROR}")
    message(FATAL_ERROR "${LABEL}: expected a failure matching '${EXPECT_ERROR}', got exit status '${_rc}'")
  endif()
  message("${LABEL}: failed as expected (exit status ${_rc})")
  return()
endif()
if(NOT "${_rc}" STREQUAL "0")
  message(FATAL_ERROR "${LABEL}: hqp_sim exit status '${_rc}', expected 0")
endif()
string(REGEX MATCH "fell +([a-z]+)" _m "${_out}")
if(NOT CMAKE_MATCH_1 STREQUAL "no")
  message(FATAL_ERROR "${LABEL}: the robot fell (or the summary has no 'fell' line)")
endif()
string(REGEX MATCH "max tilt +([0-9.]+) deg" _m "${_out}")
set(_tilt "${CMAKE_MATCH_1}")
string(REGEX MATCH "height error +([0-9.]+) mm max" _m "${_out}")
set(_height "${CMAKE_MATCH_1}")
if(_tilt STREQUAL "" OR _height STREQUAL "")
  message(FATAL_ERROR "${LABEL}: the summary has no tilt or height line")
endif()
# CMake compares decimals as versions: compare in micro-units instead.
foreach(_v _tilt _height MAX_TILT_DEG MAX_HEIGHT_MM)
  string(REGEX MATCH "^([0-9]+)\\.?([0-9]*)$" _m "${${_v}}")
  string(SUBSTRING "${CMAKE_MATCH_2}000000" 0 6 _frac)
  math(EXPR _u_${_v} "${CMAKE_MATCH_1} * 1000000 + 1${_frac} - 1000000")
endforeach()
if(_u__tilt GREATER_EQUAL _u_MAX_TILT_DEG)
  message(FATAL_ERROR "${LABEL}: max tilt ${_tilt} deg, bound ${MAX_TILT_DEG} deg")
endif()
if(_u__height GREATER_EQUAL _u_MAX_HEIGHT_MM)
  message(FATAL_ERROR "${LABEL}: height error ${_height} mm, bound ${MAX_HEIGHT_MM} mm")
endif()
message("${LABEL}: pass (max tilt ${_tilt} < ${MAX_TILT_DEG} deg, height error ${_height} < ${MAX_HEIGHT_MM} mm)")
