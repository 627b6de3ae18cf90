# The vcan runner must hand the inner command's exit code back (it crosses a UML boot there).
execute_process(COMMAND ${RUNNER} sh -c "test -d /sys/class/net/vcan0 && exit 42" RESULT_VARIABLE rc)
if(rc EQUAL 77)
  message("SKIPPED: no vcan route on this machine")
  # ctest maps 77 to "skipped" via SKIP_RETURN_CODE, but -P cannot exit 77; report and pass.
  return()
endif()
if(NOT rc EQUAL 42)
  message(FATAL_ERROR "runner returned ${rc}, expected 42 (inner command's code, vcan0 present)")
endif()
message("runner returned the inner exit code 42 with vcan0 present")
