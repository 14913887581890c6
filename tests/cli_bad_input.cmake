# The command line on bad input: non-zero exit, the one-line message on
# stderr, and no output file left behind.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

# Bad input exits 2 (README, "Exit status"); a solver failure 4.
function(expect_status status message)
  execute_process(COMMAND "${COSCAD}" ${ARGN}
    WORKING_DIRECTORY "${WORK}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL status)
    message(FATAL_ERROR "expected exit ${status}, got ${rc}: ${ARGN}\n${err}")
  endif()
  string(FIND "${err}" "${message}" pos)
  if(pos EQUAL -1)
    message(FATAL_ERROR "for ${ARGN}\nexpected message: ${message}\ngot: ${err}")
  endif()
  file(GLOB left "${WORK}/*")
  if(left)
    message(FATAL_ERROR "output left behind by ${ARGN}: ${left}")
  endif()
endfunction()

function(expect_failure message)
  expect_status(2 "${message}" ${ARGN})
endfunction()

expect_failure("coscad: error: --set: follower.mass_kg: expected a number in (0, 1000] kg, got -1"
  simulate --set follower.mass_kg=-1 --json out.json --csv out.csv)
expect_failure("coscad: error: --set: spring.stiffness_N_per_m: expected a number in (0, 1e+10] N/m, got 0"
  simulate --set spring.stiffness_N_per_m=0 --json out.json)
expect_failure("coscad: error: --set: speed_rpm: expected a number in (0, 100000] rpm, got the text 'abc'"
  theory --set speed_rpm=abc --json out.json)
expect_failure("coscad: error: --set: gravity: expected a known case key"
  theory --set gravity=9.81 --json out.json)
expect_failure("coscad: error: case file 'missing.toml': expected a readable TOML file, got no such readable file"
  simulate missing.toml --json out.json)
expect_failure("coscad: error: program.segment: expected segments covering 0-360 deg (last end_deg = 360), got last end_deg = 330"
  simulate "${DATA}/uncovered.toml" --json out.json --csv out.csv)
expect_failure("coscad: error: --suite: expected one of analytic, joint, solvers, statistical, thesis, got 'nosuch'"
  validate --suite nosuch --json out.json --report rep)
expect_failure("coscad: error: --samples: expected --suite joint beside it (realisations per joint family), got --samples 20 without --suite joint"
  validate --suite analytic --samples 20 --json out.json --report rep)
expect_failure("--samples: Value 1 not in range 2 to 100000"
  validate --suite joint --samples 1 --json out.json)
# A step too coarse for the stiffest mode: warned before the run, then the
# non-finite state stops it with the time, cam angle, index and last values.
expect_status(4 "coscad: warning: solver.step_deg = 0.5 deg is a time step of"
  simulate --set solver.step_deg=0.5 --set solver.output_step_deg=0.5 --json out.json --csv out.csv)
expect_status(4 "coscad: error: solver rk4: state 2 is not finite at t = "
  simulate --set solver.step_deg=0.5 --set solver.output_step_deg=0.5 --json out.json --csv out.csv)
expect_failure("coscad: error: --set: solver.rtol: expected a number in (0, 0.1] (relative, rk45, dop853 and cvode), got -1"
  simulate --set solver.method=rk45 --set solver.rtol=-1 --json out.json)
expect_failure("coscad: error: study: expected one of solvers convergence step_table ringing jump_speed precision ratings liftoff surge_pairs manufactured rigid_jump residual_vibration spring_modes table_rounding, got 'fourier'"
  study fourier --json out.json)
expect_failure("--repeat: Value 0 not in range 1 to 1000"
  simulate --repeat 0 --json out.json)
expect_failure("coscad: error: --set: solver.rk45_beta: expected a number in [0, 0.2]"
  simulate --set solver.method=rk45 --set solver.rk45_beta=-0.1 --json out.json)
expect_failure("--samples: Value 0 not in range 1 to 10000000"
  study surge_pairs --samples 0 --json out.json)
expect_failure("--seed: Value -3 not in range 0 to 9007199254740992"
  study table_rounding --seed -3 --json out.json)
expect_failure("--seed: Value -3 not in range 0 to 9007199254740992"
  montecarlo --seed -3 --samples 2 --set lift_error.mode=simulated --json out.json)
expect_failure("--seed: Value -1 not in range 0 to 9007199254740992"
  sweep speed_rpm=1500,1600 --samples 2 --seed -1 --set lift_error.mode=simulated --json out.json)
expect_failure("coscad: error: program.motion: expected a law for study table_rounding"
  study table_rounding --set program.motion=table --set program.table_file=${DATA}/../../data/cases/valve_cam_0p5deg.csv --json out.json)
expect_failure("coscad: error: --set: speed_rpm: expected a number in (0, 100000] rpm, got the text 'fast'"
  sweep speed_rpm=1500,fast --json out.json)
expect_failure("coscad: error: --set: spring.stifness_N_per_m: expected a known case key (did you mean spring.stiffness_N_per_m?), got an unknown key"
  sweep spring.stifness_N_per_m=1e4,2e4 --json out.json)
# Lift tables and work-load tables: the file, the line, the expected form
# and the value received.
expect_failure("lift_mm_under_m.csv:3: field 2: expected a lift in m up to 1 (the header says lift_m; millimetres given?), got 9"
  simulate --set program.motion=table --set program.table_file=${DATA}/lift_mm_under_m.csv --json out.json)
expect_failure("lift_nan.csv:3: field 2: expected a lift (finite), got nan"
  simulate --set program.motion=table --set program.table_file=${DATA}/lift_nan.csv --json out.json)
expect_failure("lift_few.csv: expected at least 8 data lines of cam angle and lift, got 3"
  theory --set program.motion=table --set program.table_file=${DATA}/lift_few.csv --json out.json)
expect_failure("lift_duplicate.csv:4: field 1: expected a cam angle above 1 deg (a duplicate of line 3), got 1"
  simulate --set program.motion=table --set program.table_file=${DATA}/lift_duplicate.csv --json out.json)
expect_failure("lift_decreasing.csv:4: field 1: expected a cam angle above 2 deg (angles increasing), got 1"
  simulate --set program.motion=table --set program.table_file=${DATA}/lift_decreasing.csv --json out.json)
expect_failure("lift_gap.csv:3: field 1: expected a cam angle within 5 deg of the previous row's 0 deg, got 10"
  simulate --set program.motion=table --set program.table_file=${DATA}/lift_gap.csv --json out.json)
expect_failure("lift_open.csv:74: field 2: expected a whole-cam table that closes"
  simulate --set program.motion=table --set program.table_file=${DATA}/lift_open.csv --json out.json)
expect_failure("lift_short.csv:42: field 1: expected a last cam angle within 5 deg of 360"
  simulate --set program.motion=table --set program.table_file=${DATA}/lift_short.csv --json out.json)
expect_failure("lift_short.csv: expected a table covering its segment, 30-150 deg"
  simulate --set program.segment.2.motion=table --set program.segment.2.table_file=${DATA}/lift_short.csv --json out.json)
# A whole-cam table sets every segment's lift: a segment's own motion is refused.
expect_failure("coscad: error: program.segment[2].motion: expected no motion of its own (program.motion = table: every segment reads the table), got 'cycloidal'"
  simulate --set program.motion=table --set program.table_file=${DATA}/../../data/cases/valve_cam_0p5deg.csv
  --set program.segment.2.motion=cycloidal --json out.json)
expect_failure("work_load_columns.csv:1: expected a header line 'cam_angle_deg,work_load_N', got 'cam_angle_deg,force'"
  simulate --set follower.work_load_file=${DATA}/work_load_columns.csv --json out.json --csv out.csv)
expect_failure("program.table_file 'nosuch.csv': expected a readable CSV file, got no such readable file"
  simulate --set program.motion=table --set program.table_file=nosuch.csv --json out.json)
# Tables as spreadsheets and CAD programs export them: refused with the
# file, the line, the expected form and a hint.
expect_failure("lift_metres_under_mm.csv:15: field 2: expected lifts in mm under the header lift_mm, the largest at least 0.1 mm, got lift values 0 to 0.01 under lift_mm: these look like metres"
  simulate --set program.motion=table --set program.table_file=${DATA}/lift_metres_under_mm.csv --json out.json --csv out.csv)
expect_failure("lift_semicolon.csv:2: expected a header line 'cam_angle_deg,lift_m' or 'cam_angle_deg,lift_mm', got 'cam_angle_deg;lift_mm' (the line is ';'-separated, with decimal commas?"
  simulate --set program.motion=table --set program.table_file=${DATA}/lift_semicolon.csv --json out.json)
expect_failure("lift_decimal_comma.csv:3: expected 2 comma-separated fields like the header 'cam_angle_deg,lift_mm', got 4 (decimal commas? '0,5' for 0.5"
  simulate --set program.motion=table --set program.table_file=${DATA}/lift_decimal_comma.csv --json out.json)
expect_failure("lift_radians.csv:74: field 1: expected cam angles in deg covering 0-360 under the header cam_angle_deg, got angles 0 to 6.195919: these look like radians"
  theory --set program.motion=table --set program.table_file=${DATA}/lift_radians.csv --json out.json)
# A rise through the table's 0 deg: refused without program.table_start_deg,
# naming the row and the key; a start that lands no row on 0 deg is refused.
expect_failure("lift_bom_crossing_zero.csv:4: field 2: expected the lift at cam angle 0 on the base circle, 0 m within"
  simulate --set program.motion=table --set program.table_file=${DATA}/lift_bom_crossing_zero.csv --json out.json)
expect_failure("coscad: error: program.table_start_deg: expected a cam angle that puts a row of"
  simulate --set program.motion=table --set program.table_file=${DATA}/lift_bom_crossing_zero.csv
  --set program.table_start_deg=62 --json out.json)
expect_failure("coscad: error: --set: program.table_start_deg: expected a number in [0, 360) deg"
  simulate --set program.table_start_deg=-10 --json out.json)
expect_failure("work_load_closing.csv:7: field 2: expected the work load of the 0 deg row, 10 N"
  simulate --set follower.work_load_file=${DATA}/work_load_closing.csv --json out.json --csv out.csv)
# ... and the same table with its byte-order mark, turned, and a work-load
# table with its closing 360 row, run.
execute_process(COMMAND "${COSCAD}" simulate --set program.motion=table
  --set program.table_file=${DATA}/lift_bom_crossing_zero.csv --set program.table_start_deg=60
  --set follower.work_load_file=${DATA}/work_load_360.csv --set cycles=1 --json out.json
  WORKING_DIRECTORY "${WORK}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS "${WORK}/out.json")
  message(FATAL_ERROR "a turned table with a byte-order mark and a 360-row work load: expected a run, got ${rc}: ${err}")
endif()
file(REMOVE "${WORK}/out.json")

# Misuse of the command line is bad input too: CLI11's message, exit 2.
expect_failure("The following argument was not expected: --nosuch"
  simulate --nosuch --json out.json)
expect_failure("A subcommand is required")
expect_failure("--json: 1 required TEXT missing"
  simulate --json)
# --version names the program and its version, exit 0.
execute_process(COMMAND "${COSCAD}" --version RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "^coscad [0-9]+\\.[0-9]+\\.[0-9]+ \\(commit [^)]+\\)\n$")
  message(FATAL_ERROR "coscad --version: expected 'coscad X.Y.Z (commit C)' and exit 0, got ${rc}: '${out}' '${err}'")
endif()
