# bench/peer_compiled (the compiled-peer benchmark) still builds, runs and
# ends with its result line: a smoke run (--quick: one cycle, one pair),
# whose numbers are not checked (speed is measured, never asserted). Bad
# arguments stop with one line and exit 2.
execute_process(COMMAND "${PEER}" --quick RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "peer_compiled --quick exited ${rc}:\n${out}\n${err}")
endif()
if(NOT out MATCHES "\nspeedup_vs_best_peer: [0-9][0-9.e+-]*\n$")
  message(FATAL_ERROR "peer_compiled --quick: no last line 'speedup_vs_best_peer: X':\n${out}")
endif()
foreach(method "coscad RK45, events" "odeint dopri5, vector" "odeint fehlberg78" "ARKODE DP5" "ARKODE Verner 8")
  if(NOT out MATCHES "\n${method} +(located|through) ")
    message(FATAL_ERROR "peer_compiled --quick: no table row for ${method}:\n${out}")
  endif()
endforeach()
execute_process(COMMAND "${PEER}" --repeats 0 RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err STREQUAL "peer_compiled: --repeats must be an integer 1..1000, got '0'\n")
  message(FATAL_ERROR "peer_compiled --repeats 0: expected exit 2 and one line, got ${rc}:\n${err}")
endif()
