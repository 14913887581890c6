# MPI build (COSCAD_WITH_MPI): montecarlo under `mpirun -np 2` gives the same
# bytes as one process, and as one process with 2 threads.
include("${CMAKE_CURRENT_LIST_DIR}/expect_same_files.cmake")
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(args montecarlo --set lift_error.mode=simulated --samples 12 --seed 9)
execute_process(COMMAND "${COSCAD}" ${args} --threads 1 --json "${WORK}/one.json" RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "single-process montecarlo failed")
endif()
execute_process(COMMAND "${COSCAD}" ${args} --threads 2 --json "${WORK}/threads.json" RESULT_VARIABLE rc OUTPUT_QUIET)
execute_process(COMMAND "${MPIEXEC}" --allow-run-as-root --oversubscribe -np 2 "${COSCAD}" ${args} --threads 1
  --json "${WORK}/mpi.json" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "mpirun -np 2 failed: ${out}${err}")
endif()
foreach(other threads mpi)
  expect_same_files("${WORK}/one.json" "${WORK}/${other}.json" "${other}.json differs from the single-process result")
endforeach()
