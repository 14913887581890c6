# coscad plot and simulate --plot: the figures of one run, PNG and SVG, from
# its JSON and the CSV the JSON names (trace_csv). What each figure shows is
# checked through DIR/traces/drawn.json (reports/make_figures.py) by
# tests/plot_checks.py, against closed forms where there are some.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/run")
execute_process(COMMAND "${COSCAD}" simulate --set speed_rpm=2200 --set solver.output_step_deg=0.5
  --json "${WORK}/run/r.json" --csv "${WORK}/run/r.csv" --plot "${WORK}/direct" RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "simulate --plot failed: ${rc}")
endif()
file(READ "${WORK}/run/r.json" j)
string(JSON trace GET "${j}" trace_csv)
if(NOT trace STREQUAL "r.csv")
  message(FATAL_ERROR "trace_csv is '${trace}', expected r.csv")
endif()

# check_png(FILE WIDTH_HEX HEIGHT_HEX): PNG signature, then IHDR width and
# height (e.g. 900 x 500 px: 9 x 5 in at 100 dpi, reports/make_figures.py).
function(check_png png width height)
  file(READ "${png}" head LIMIT 24 HEX)
  string(SUBSTRING "${head}" 0 16 signature)
  string(SUBSTRING "${head}" 32 16 size)
  if(NOT signature STREQUAL "89504e470d0a1a0a" OR NOT size STREQUAL "${width}${height}")
    message(FATAL_ERROR "${png}: not a ${width} x ${height} (hex) PNG (${head})")
  endif()
endfunction()
function(check_figures dir)
  foreach(name ${ARGN})
    set(png "${dir}/figures/${name}.png")
    set(svg "${dir}/figures/${name}.svg")
    if(NOT EXISTS "${png}" OR NOT EXISTS "${svg}")
      message(FATAL_ERROR "${dir}: ${name}.png or .svg missing")
    endif()
    if(name STREQUAL "svaj")
      check_png("${png}" 00000384 00000384)  # 900 x 900
    elseif(name STREQUAL "spring_margin")
      check_png("${png}" 00000384 000002bc)  # 900 x 700
    else()
      check_png("${png}" 00000384 000001f4)  # 900 x 500
    endif()
    file(READ "${svg}" text LIMIT 400)
    string(FIND "${text}" "<svg" pos)
    if(pos EQUAL -1)
      message(FATAL_ERROR "${svg}: not SVG")
    endif()
  endforeach()
endfunction()
# check_not_drawn(DIR NAME TEXT): no figure NAME, and report.html says why.
function(check_not_drawn dir name text)
  file(READ "${dir}/report.html" html)
  string(FIND "${html}" "<p class=\"note\" id=\"note-${name}\">Not drawn: ${text}" pos)
  if(EXISTS "${dir}/figures/${name}.png" OR pos EQUAL -1)
    message(FATAL_ERROR "${dir}: ${name} drawn, or report.html lacks the note 'Not drawn: ${text}'")
  endif()
endfunction()
function(plot_check)
  execute_process(COMMAND python3 "${SOURCE}/tests/plot_checks.py" ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "tests/plot_checks.py ${ARGN}:\n${out}")
  endif()
endfunction()

# The run has no lift error: no empty lift-error figure, a note instead.
check_figures("${WORK}/direct" acceleration contact_force torque_speed)
check_not_drawn("${WORK}/direct" lift_error "this run has no lift error (lift_error.mode = none)")
plot_check(titles "${WORK}/direct" "(cycloidal, 2200 rpm)" "0,30,150,210,330,360")
# coscad plot of a trace without the columns of the SVAJ, contact-stress and
# spring-margin figures (an older coscad's): those are skipped with a note.
file(MAKE_DIRECTORY "${WORK}/old")
plot_check(strip "${WORK}/run/r.csv" "${WORK}/old/r.csv")
file(COPY "${WORK}/run/r.json" DESTINATION "${WORK}/old")
execute_process(COMMAND "${COSCAD}" plot "${WORK}/old/r.json" --out "${WORK}/old_plot" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "coscad plot of an older trace failed: ${rc}")
endif()
check_figures("${WORK}/old_plot" acceleration contact_force torque_speed)
check_not_drawn("${WORK}/old_plot" lift_error "this run has no lift error (lift_error.mode = none)")
check_not_drawn("${WORK}/old_plot" svaj "the trace has no column theoretical_lift_m")
check_not_drawn("${WORK}/old_plot" spring_margin "the trace has no column spring_force_N")
check_not_drawn("${WORK}/old_plot" contact_stress "the trace has no column contact_stress_Pa")
# The flights are listed for the figures.
file(READ "${WORK}/old_plot/traces/index.json" index)
string(JSON name GET "${index}" 1 name)
string(JSON nf LENGTH "${index}" 1 flights)
if(NOT name STREQUAL "contact_force" OR NOT nf EQUAL 2)
  message(FATAL_ERROR "index.json: ${nf} flights on entry 1 (${name}), expected 2 on contact_force")
endif()

# The trace with those columns (those simulate does not write computed by
# tests/plot_checks.py from the trace's own) and lift-table breaks in the JSON:
# all figures but the lift error, checked against the closed forms.
file(MAKE_DIRECTORY "${WORK}/ext")
plot_check(extend "${WORK}/run/r.json" "${WORK}/run/r.csv" "${WORK}/ext/r.csv")
string(JSON j SET "${j}" lift_tables "[{\"breaks_deg\": [270.0, 95.5]}]")
file(WRITE "${WORK}/ext/r.json" "${j}")
execute_process(COMMAND "${COSCAD}" plot "${WORK}/ext/r.json" --out "${WORK}/ext_plot" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "coscad plot of the extended trace failed: ${rc}")
endif()
check_figures("${WORK}/ext_plot" svaj acceleration contact_force contact_stress spring_margin torque_speed)
check_not_drawn("${WORK}/ext_plot" lift_error "this run has no lift error")
plot_check(svaj "${WORK}/ext/r.json" "${WORK}/ext/r.csv" "${WORK}/ext_plot")

# Titles name the program as it is: a mixed program lists its laws and
# shades each segment (the two returns meet at 250 deg); a whole-cam table
# names its file and shades the segments found in it (63/180/297 deg for
# this table: from the trace's segment column, within half the 0.5 deg
# grid, or exactly from case.program.segment where the JSON's
# program.segments_source says they are the segments used), and with a
# lift error its figure is drawn.
execute_process(COMMAND "${COSCAD}" simulate "${SOURCE}/data/cases/mixed_program.toml"
  --set solver.output_step_deg=0.5 --plot "${WORK}/mixed" RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "simulate --plot of the mixed program failed: ${rc}")
endif()
plot_check(titles "${WORK}/mixed" "(mixed: cycloidal, user_polynomial, table mixed_program_return.csv, 1500 rpm)"
  "0,20,140,160,250,340,360")
execute_process(COMMAND "${COSCAD}" simulate --set program.motion=table
  --set "program.table_file=${SOURCE}/data/cases/valve_cam_0p5deg.csv" --set lift_error.mode=simulated
  --set solver.output_step_deg=0.5 --json "${WORK}/run/t.json" --csv "${WORK}/run/t.csv" --plot "${WORK}/table"
  RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "simulate --plot of the table cam failed: ${rc}")
endif()
plot_check(titles "${WORK}/table" "(table valve_cam_0p5deg.csv, 1500 rpm)" "0,63,180,297,360" 0.25)
plot_check(lift_error "${WORK}/table")
check_figures("${WORK}/table" lift_error)
file(READ "${WORK}/run/t.json" t)
string(JSON t SET "${t}" case program segments_source "\"found\"")
string(JSON t SET "${t}" case program segment "[{\"kind\": \"dwell\", \"end_deg\": 63.0}, \
{\"kind\": \"rise\", \"end_deg\": 180.0}, {\"kind\": \"return\", \"end_deg\": 297.0}, \
{\"kind\": \"dwell\", \"end_deg\": 360.0}]")
file(WRITE "${WORK}/run/t_found.json" "${t}")
execute_process(COMMAND "${COSCAD}" plot "${WORK}/run/t_found.json" --out "${WORK}/table_found" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "coscad plot of the table cam with segments_source failed: ${rc}")
endif()
plot_check(titles "${WORK}/table_found" "(table valve_cam_0p5deg.csv, 1500 rpm)" "0,63,180,297,360")

# Bad input: one line naming the file and the key, exit 2, no figures.
file(WRITE "${WORK}/lone.json" "{\"case\": {}, \"criteria\": {}}")
execute_process(COMMAND "${COSCAD}" plot "${WORK}/lone.json" --out "${WORK}/lone" RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR EXISTS "${WORK}/lone")
  message(FATAL_ERROR "plot of a JSON without trace_csv: exit ${rc}: ${err}")
endif()
string(JSON bad REMOVE "${j}" case program motion)
file(WRITE "${WORK}/ext/bad.json" "${bad}")
execute_process(COMMAND "${COSCAD}" plot "${WORK}/ext/bad.json" --out "${WORK}/bad" RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR EXISTS "${WORK}/bad"
   OR NOT err MATCHES "bad.json: case.program.motion: expected a string, got nothing \\(missing\\)\n$")
  message(FATAL_ERROR "plot of a JSON without case.program.motion: exit ${rc}: ${err}")
endif()
string(JSON bad SET "${j}" lift_tables 0 breaks_deg "[400]")
file(WRITE "${WORK}/ext/bad.json" "${bad}")
execute_process(COMMAND "${COSCAD}" plot "${WORK}/ext/bad.json" --out "${WORK}/bad" RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR EXISTS "${WORK}/bad"
   OR NOT err MATCHES "lift_tables\\[0\\].breaks_deg\\[0\\]: expected a cam angle in 0..360 deg, got 400")
  message(FATAL_ERROR "plot of a JSON with a break at 400 deg: exit ${rc}: ${err}")
endif()

file(WRITE "${WORK}/ext/other.csv" "angle,lift\n0,0\n")
string(JSON bad SET "${j}" trace_csv "\"other.csv\"")
file(WRITE "${WORK}/ext/bad.json" "${bad}")
execute_process(COMMAND "${COSCAD}" plot "${WORK}/ext/bad.json" --out "${WORK}/bad" RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR EXISTS "${WORK}/bad" OR NOT err MATCHES
   "bad.json: trace_csv: expected a coscad simulate trace, its header naming cam_angle_deg, got the header 'angle,lift'")
  message(FATAL_ERROR "plot of a trace that is not one: exit ${rc}: ${err}")
endif()

# The page of the figures in a browser (tests/report_browser_test.sh): all
# six load (the SVAJ and spring-margin figures among them), no link is
# broken, and a screenshot is taken.
execute_process(COMMAND bash "${SOURCE}/tests/report_browser_test.sh" "${WORK}/ext_plot"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REGEX MATCH "browser check: ([0-9]+) images loaded" m "${out}")
if(NOT rc EQUAL 0 OR NOT m OR NOT CMAKE_MATCH_1 EQUAL 6 OR NOT EXISTS "${WORK}/ext_plot/screenshot.png")
  message(FATAL_ERROR "browser check of the plot page failed:\n${out}\n${err}")
endif()
