# The vcan runner's contract (it crosses a UML boot where the kernel has no CAN):
#  1. the inner command's exit code comes back out (42), with vcan0 present inside;
#  2. with no vcan0 and no UML kernel it says SKIPPED and exits 77.
execute_process(COMMAND ${RUNNER} sh -c "test -d /sys/class/net/vcan0 && exit 42"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 77)
  message("SKIPPED: no vcan route on this machine: ${err}")
  return()
endif()
if(NOT rc EQUAL 42)
  message(FATAL_ERROR "runner returned ${rc}, expected 42 (inner code, vcan0 present)\n${out}${err}")
endif()
message("1. runner returned the inner exit code 42 with vcan0 present")

if(NOT EXISTS /sys/class/net/vcan0)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env HQPCTL_VCAN_ROUTE=uml HQPCTL_UML_BIN=/nonexistent/linux.uml
    ${RUNNER} true RESULT_VARIABLE rc2 ERROR_VARIABLE err2)
  if(NOT rc2 EQUAL 77 OR NOT err2 MATCHES "SKIPPED")
    message(FATAL_ERROR "without a UML kernel the runner returned ${rc2} (want 77 + SKIPPED): ${err2}")
  endif()
  message("2. without vcan0 and UML: exit 77 and '${err2}'")
endif()
