# solver.method = dop853 through the CLI: parabolic motion at the basic data
# (it lifts off on the rise), with events, the output grid, --json and
# --csv; its events and criteria against rk45's on the same case.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
foreach(method dop853 rk45)
  execute_process(COMMAND "${COSCAD}" simulate --set solver.method=${method} --set program.motion=parabolic
    --no-timing --json "${WORK}/${method}.json" --csv "${WORK}/${method}.csv" RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "simulate --set solver.method=${method} failed: ${rc}")
  endif()
  file(READ "${WORK}/${method}.json" j_${method})
endforeach()
string(JSON method GET "${j_dop853}" solver method)
if(NOT method STREQUAL "dop853")
  message(FATAL_ERROR "solver.method reads '${method}', expected dop853")
endif()
# The reported cycle on the 0.1 degree grid: 3600 rows and the header.
file(STRINGS "${WORK}/dop853.csv" rows REGEX "^[0-9]")
list(LENGTH rows n)
if(NOT n EQUAL 3600)
  message(FATAL_ERROR "dop853 CSV has ${n} rows, expected 3600 (one cycle at 0.1 deg)")
endif()
# The flight: one lift-off and one re-contact, located within 0.001 degree
# of rk45's (both locate events on their dense output to 1e-12 of a step).
foreach(kind lift_off_deg recontact_deg)
  string(JSON n8 LENGTH "${j_dop853}" events ${kind})
  string(JSON n5 LENGTH "${j_rk45}" events ${kind})
  if(NOT n8 EQUAL 1 OR NOT n5 EQUAL 1)
    message(FATAL_ERROR "events.${kind}: dop853 ${n8}, rk45 ${n5}, expected one each")
  endif()
  string(JSON a8 GET "${j_dop853}" events ${kind} 0)
  string(JSON a5 GET "${j_rk45}" events ${kind} 0)
  # CMake has no floating point: the angles agree to their third decimal.
  string(REGEX REPLACE "^([0-9]+\\.[0-9][0-9][0-9]).*" "\\1" r8 "${a8}")
  string(REGEX REPLACE "^([0-9]+\\.[0-9][0-9][0-9]).*" "\\1" r5 "${a5}")
  if(NOT r8 STREQUAL r5)
    message(FATAL_ERROR "events.${kind}: dop853 at ${a8} deg, rk45 at ${a5} deg (not the same to 0.001 deg)")
  endif()
endforeach()
string(JSON jump GET "${j_dop853}" criteria jump rise)
if(NOT jump STREQUAL "ON")
  message(FATAL_ERROR "dop853: criteria.jump.rise is ${jump}, expected the rise's jump")
endif()
