# The kit scores a program that is not coscad: bench/peer_submission.py runs
# the independent scipy model over the cases given (CASES, a list; empty:
# every case it covers), and compare passes every case it submits; the same
# submission with the contact force scaled by 1.05 fails, naming the case
# and the quantity.
file(REMOVE_RECURSE "${WORK}")
set(case_args)
foreach(c ${CASES})
  list(APPEND case_args --case ${c})
endforeach()
foreach(kind good perturbed)
  set(extra)
  if(kind STREQUAL "perturbed")
    set(extra --perturb 1.05)
  endif()
  execute_process(COMMAND /usr/bin/python3 "${SOURCE}/bench/peer_submission.py" "${WORK}/${kind}" ${case_args} ${extra}
    RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the peer submission failed to run:\n${log}\n${err}")
  endif()
  execute_process(COMMAND "${COSCAD}" compare "${WORK}/${kind}" RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(kind STREQUAL "good")
    if(NOT rc EQUAL 0 OR NOT out MATCHES "\n[0-9]+ passed, 0 failed\n" OR NOT out MATCHES "basic_cycloidal +20 passed, 0 failed")
      message(FATAL_ERROR "compare failed the peer submission:\n${log}\n${out}")
    endif()
  elseif(rc EQUAL 0 OR NOT out MATCHES "fail +basic_cycloidal\\.trace\\.contact_force_N\\.rms"
         OR NOT out MATCHES "fail +basic_cycloidal\\.criteria\\.contact_force_N\\.rise_max")
    message(FATAL_ERROR "compare did not fail the perturbed peer submission by case and quantity:\n${out}")
  endif()
endforeach()
