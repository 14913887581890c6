# The benchmark kit in use: coscad's own RK45 and CVODE results, written as
# another tool's, pass `coscad compare`; a deliberately wrong set (contact
# force scaled by 1.05) fails, naming the case and the quantity.
file(REMOVE_RECURSE "${WORK}")
foreach(method rk45 cvode)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env COSCAD=${COSCAD} bash "${SOURCE}/scripts/write-tool-results" "${WORK}/${method}" --set solver.method=${method} --set solver.rtol=1e-8 --set solver.atol=1e-12
    RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "writing ${method} results failed")
  endif()
  execute_process(COMMAND "${COSCAD}" compare "${WORK}/${method}" --report "${WORK}/${method}-report"
    RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "compare failed the ${method} results:\n${out}")
  endif()
  if(NOT out MATCHES "\n[0-9]+ passed, 0 failed\n")
    message(FATAL_ERROR "compare of ${method}: no closing line:\n${out}")
  endif()
  if(NOT EXISTS "${WORK}/${method}-report/report.html")
    message(FATAL_ERROR "compare wrote no report for ${method}")
  endif()
endforeach()
execute_process(COMMAND ${CMAKE_COMMAND} -E env COSCAD=${COSCAD} bash "${SOURCE}/scripts/write-tool-results" "${WORK}/wrong" --wrong RESULT_VARIABLE rc)
execute_process(COMMAND "${COSCAD}" compare "${WORK}/wrong" RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(rc EQUAL 0)
  message(FATAL_ERROR "compare passed the wrong result set")
endif()
if(NOT out MATCHES "fail +basic_cycloidal\\.trace\\.contact_force_N\\.rms")
  message(FATAL_ERROR "compare did not name the failing case and quantity:\n${out}")
endif()

# Only some cases submitted: the others are "not submitted", not failed;
# --require-all fails them.
set(part "${WORK}/part")
file(MAKE_DIRECTORY "${part}")
file(COPY "${WORK}/rk45/basic_cycloidal.csv" "${WORK}/rk45/basic_cycloidal.json" DESTINATION "${part}")
execute_process(COMMAND "${COSCAD}" compare "${part}" --report "${WORK}/part-report" RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "drrd_345 +not submitted" OR NOT out MATCHES "23 of 24 cases not submitted")
  message(FATAL_ERROR "a partial submission should pass with the rest not submitted (rc ${rc}):\n${out}")
endif()
file(READ "${WORK}/part-report/report.md" md)
if(NOT md MATCHES "## Summary per case" OR NOT md MATCHES "\\| basic_cycloidal \\| pass \\| 20 \\| 0 \\|"
   OR NOT md MATCHES "## Accuracy and cost")
  message(FATAL_ERROR "the compare report does not open with the case summary and the cost table:\n${md}")
endif()
# The JSON carries the same per-case summary.
execute_process(COMMAND "${COSCAD}" compare "${part}" --json "${WORK}/part.json" RESULT_VARIABLE rc OUTPUT_QUIET)
file(READ "${WORK}/part.json" pj)
string(JSON not_submitted GET "${pj}" not_submitted)
set(submitted_passed "")
string(JSON ncases LENGTH "${pj}" cases)
math(EXPR last "${ncases} - 1")
foreach(i RANGE ${last})
  string(JSON nm GET "${pj}" cases ${i} name)
  if(nm STREQUAL "basic_cycloidal")
    string(JSON submitted_passed GET "${pj}" cases ${i} passed)
  endif()
endforeach()
if(NOT rc EQUAL 0 OR NOT ncases EQUAL 24 OR NOT not_submitted EQUAL 23 OR NOT submitted_passed EQUAL 20)
  message(FATAL_ERROR "compare --json should list all 24 cases, 23 not submitted, basic_cycloidal with 20 passed "
                      "(rc ${rc}, ${ncases} cases, ${not_submitted} not submitted, ${submitted_passed} passed)")
endif()
execute_process(COMMAND "${COSCAD}" compare "${part}" --require-all RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(rc EQUAL 0 OR NOT out MATCHES "fail +drrd_345\\.submitted")
  message(FATAL_ERROR "--require-all should fail the cases not submitted:\n${out}")
endif()

# Bad input: each names the file, the line and the problem, and the other
# cases are still scored.
set(bad "${WORK}/bad")
file(REMOVE_RECURSE "${bad}")
file(MAKE_DIRECTORY "${bad}")
file(COPY "${WORK}/rk45/basic_cycloidal.csv" "${WORK}/rk45/basic_cycloidal.json" DESTINATION "${bad}")
# unreadable: a folder where the file should be
file(MAKE_DIRECTORY "${bad}/drrd_345.csv")
file(COPY "${WORK}/rk45/drrd_345.json" DESTINATION "${bad}")
# wrong header (accelerations in mm/s^2), no header, angles not increasing
# (the first row twice), not covering the cycle (the first 2000 rows only)
execute_process(COMMAND python3 -c "
import sys
src, out = sys.argv[1], sys.argv[2]
lines = open(src + '/drrd_345.csv').read().splitlines(True)
head, body = lines[0], lines[1:]
open(out + '/modified_sine_1900.csv', 'w').write(head.replace('follower_accel_m_per_s2', 'follower_accel_mm_per_s2') + ''.join(body))
open(out + '/parabolic_jump.csv', 'w').write(''.join(body))
open(out + '/frictionless_cycloidal.csv', 'w').write(head + body[0] + ''.join(body))
open(out + '/offset_follower.csv', 'w').write(head + ''.join(body[:2000]))
" "${WORK}/rk45" "${bad}")
# NaN in the contact force of the third data line (file line 4);
# accelerations in mm/s^2 under the metre name (no semicolons: CMake lists)
execute_process(COMMAND python3 -c "
import csv, sys
src, out = sys.argv[1], sys.argv[2]
r = list(csv.reader(open(src + '/flexible_camshaft.csv')))
r[3][r[0].index('contact_force_N')] = 'nan'
csv.writer(open(out + '/flexible_camshaft.csv', 'w', newline='')).writerows(r)
r = list(csv.reader(open(src + '/rrr_cycloidal.csv')))
i = r[0].index('follower_accel_m_per_s2')
for row in r[1:]:
    row[i] = repr(float(row[i]) * 1000)
csv.writer(open(out + '/rrr_cycloidal.csv', 'w', newline='')).writerows(r)
" "${WORK}/rk45" "${bad}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "making the bad submission failed")
endif()
execute_process(COMMAND "${COSCAD}" compare "${bad}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "compare passed the bad submission:\n${out}")
endif()
foreach(expect
    "pass +basic_cycloidal\\.trace\\.contact_force_N\\.rms"
    "drrd_345\\.csv: expected a readable trace CSV"
    "modified_sine_1900\\.csv:1: header: expected the column follower_accel_m_per_s2 in metres, got the column follower_accel_mm_per_s2 in millimetres"
    "parabolic_jump\\.csv:1: header: expected a column named cam_angle_deg, got numbers, no header line"
    "flexible_camshaft\\.csv:4: contact_force_N: expected a finite number, got nan"
    "frictionless_cycloidal\\.csv:3: cam_angle_deg: expected increasing cam angles \\(after 0\\), got 0"
    "offset_follower\\.csv: cam_angle_deg: expected angles covering the cycle, 0 to 359\\.9 deg, got 0 to"
    "rrr_cycloidal\\.csv: follower_accel_m_per_s2: expected m/s\\^2 .*millimetres where metres are expected")
  if(NOT out MATCHES "${expect}")
    message(FATAL_ERROR "compare of bad input: no line matching '${expect}':\n${out}")
  endif()
endforeach()
