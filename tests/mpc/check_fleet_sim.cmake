# ctest driver for fleet_sim (host tool): a short run reaches the formation (exit 0) and writes
# the CSV, PNG, GIF and frame strip; the same run with a deadline it cannot meet exits 1; bad
# arguments exit 2. Inputs: TOOL, OUT.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${TOOL} --n 3 --horizon 8 --path line --duration 12 --deadline 8 --seed 2 --out ${OUT}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fleet_sim: exit ${rc}, expected 0 (formation reached)")
endif()
foreach(f fleet.csv fleet.png fleet.gif fleet_frames.png)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "fleet_sim: ${OUT}/${f} missing")
  endif()
endforeach()
if(NOT out MATCHES "formation reached")
  message(FATAL_ERROR "fleet_sim: no 'formation reached' line")
endif()
execute_process(COMMAND ${TOOL} --n 3 --horizon 8 --duration 3 --deadline 0.5 --seed 2 --no-plots --out ${OUT}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 1)
  message(FATAL_ERROR "fleet_sim: exit ${rc} with an unreachable deadline, expected 1")
endif()
foreach(bad "--n;0" "--n;11;--horizon;10" "--path;spiral" "--radius;-1" "--horizon")
  execute_process(COMMAND ${TOOL} ${bad} --no-plots --out ${OUT} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "fleet_sim ${bad}: exit ${rc}, expected 2")
  endif()
endforeach()
