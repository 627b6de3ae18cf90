# The vcan runner's skip contract, without booting anything: with no vcan0 and no UML kernel it
# says SKIPPED and exits 77 (the exit-code-through-UML contract is checked by hal.vcan itself,
# see vcan_suite.sh). Where vcan0 exists natively there is nothing to check here.
if(EXISTS /sys/class/net/vcan0)
  message("vcan0 exists natively: the UML skip path does not apply")
  return()
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=CI --unset=HQPCTL_VCAN_REQUIRED
  HQPCTL_VCAN_ROUTE=uml HQPCTL_UML_BIN=/nonexistent/linux.uml
  ${RUNNER} true RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 77 OR NOT err MATCHES "SKIPPED")
  message(FATAL_ERROR "without a UML kernel the runner returned ${rc} (want 77 + SKIPPED): ${err}")
endif()
# In CI (or when required) the same missing route must fail, not skip.
execute_process(COMMAND ${CMAKE_COMMAND} -E env CI=true
  HQPCTL_VCAN_ROUTE=uml HQPCTL_UML_BIN=/nonexistent/linux.uml
  ${RUNNER} true RESULT_VARIABLE rc_ci ERROR_VARIABLE err_ci)
if(NOT rc_ci EQUAL 1 OR NOT err_ci MATCHES "required")
  message(FATAL_ERROR "with CI=true and no route the runner returned ${rc_ci} (want 1): ${err_ci}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env "HQPCTL_VCAN_NO_UML=test reason"
  ${RUNNER} true RESULT_VARIABLE rc2 ERROR_VARIABLE err2)
if(NOT rc2 EQUAL 77 OR NOT err2 MATCHES "test reason")
  message(FATAL_ERROR "HQPCTL_VCAN_NO_UML: runner returned ${rc2} (want 77 + reason): ${err2}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env HQPCTL_VCAN_ROUTE=bogus ${RUNNER} true RESULT_VARIABLE rc3)
if(NOT rc3 EQUAL 2)
  message(FATAL_ERROR "a bad HQPCTL_VCAN_ROUTE gave ${rc3}, want 2")
endif()
message("runner: skip 77 without UML (fail 1 with CI=true), skip 77 with HQPCTL_VCAN_NO_UML, 2 for a bad route")
