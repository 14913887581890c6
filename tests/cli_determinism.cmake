# Determinism: the same case and seed give byte-identical JSON and
# CSV across runs, for every solver, and Monte Carlo gives byte-identical
# JSON at 1, 2 and 4 threads.
include("${CMAKE_CURRENT_LIST_DIR}/expect_same_files.cmake")
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}" "${WORK}/1" "${WORK}/2")

function(run_twice name)
  foreach(i 1 2)
    execute_process(COMMAND "${COSCAD}" simulate ${ARGN} --no-timing --json "${WORK}/${i}/${name}.json"
      --csv "${WORK}/${i}/${name}.csv" RESULT_VARIABLE rc OUTPUT_QUIET)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "simulate ${ARGN} failed")
    endif()
  endforeach()
  foreach(ext json csv)
    expect_same_files("${WORK}/1/${name}.${ext}" "${WORK}/2/${name}.${ext}" "${name}: two runs gave different ${ext}")
  endforeach()
endfunction()

run_twice(rk4)
run_twice(rk45 --set solver.method=rk45)
run_twice(cvode --set solver.method=cvode)
run_twice(dop853 --set solver.method=dop853)
run_twice(lift_error --set lift_error.mode=simulated --set lift_error.seed=7)
run_twice(twelve --set lift_error.mode=simulated --set lift_error.generator=twelve_uniform)

foreach(threads 1 2 4)
  execute_process(COMMAND "${COSCAD}" montecarlo --set lift_error.mode=simulated --samples 12 --seed 5
    --threads ${threads} --json "${WORK}/mc.${threads}.json" RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "montecarlo --threads ${threads} failed")
  endif()
endforeach()
foreach(threads 2 4)
  expect_same_files("${WORK}/mc.1.json" "${WORK}/mc.${threads}.json"
                    "montecarlo at ${threads} threads differs from 1 thread")
endforeach()
