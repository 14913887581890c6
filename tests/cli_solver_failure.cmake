# A solver failure on the command line: an RK4 step far beyond the stability
# limit is warned about before the run, the run diverges, and coscad exits 4
# with the time, cam angle and last good state, leaving no output file.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
execute_process(COMMAND "${COSCAD}" simulate --set solver.step_deg=2 --set solver.output_step_deg=2
  --set cycles=1 --json out.json --csv out.csv
  WORKING_DIRECTORY "${WORK}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 4)
  message(FATAL_ERROR "expected exit 4 for a diverging RK4 run, got ${rc}: ${err}")
endif()
foreach(expected "beyond RK4's stability limit" "is not finite at t = " "nominal cam angle" "last good state [")
  string(FIND "${err}" "${expected}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "expected '${expected}' in: ${err}")
  endif()
endforeach()
file(GLOB left "${WORK}/*")
if(left)
  message(FATAL_ERROR "output left behind by a failed run: ${left}")
endif()
