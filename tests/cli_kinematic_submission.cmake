# The kit's kinematic tier scores a program that is not coscad:
# bench/kinematic_submission.py (sympy, the textbook definitions, no coscad
# code) passes every kinematic case, and the same submission with the
# acceleration scaled by 1.001 (a tenth of a percent) fails on the two cases
# given, naming the case and the quantity.
file(REMOVE_RECURSE "${WORK}")
file(GLOB kinematic "${SOURCE}/data/benchmark/cases/kinematics_*.toml")
list(LENGTH kinematic n)
if(n LESS 10)
  message(FATAL_ERROR "the kit has ${n} kinematic cases, fewer than 10")
endif()
foreach(kind good perturbed)
  set(extra)
  if(kind STREQUAL "perturbed")
    set(extra --case kinematics_cycloidal --case kinematics_table --perturb 1.001)
  endif()
  execute_process(COMMAND /usr/bin/python3 "${SOURCE}/bench/kinematic_submission.py" "${WORK}/${kind}" ${extra}
    RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the kinematic submission failed to run:\n${log}\n${err}")
  endif()
  execute_process(COMMAND "${COSCAD}" compare "${WORK}/${kind}" --json "${WORK}/${kind}.json"
    RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(kind STREQUAL "good")
    if(NOT rc EQUAL 0 OR NOT out MATCHES "\n[0-9]+ passed, 0 failed\n"
       OR NOT out MATCHES "\n  kinematics +${n} +${n} +${n} +0 ")
      message(FATAL_ERROR "compare failed the kinematic submission, or not all ${n} cases passed:\n${out}")
    endif()
    message(STATUS "${out}")
  elseif(rc EQUAL 0
         OR NOT out MATCHES "fail +kinematics_cycloidal\\.trace\\.acceleration_m_per_s2\\.rms"
         OR NOT out MATCHES "fail +kinematics_table\\.trace\\.acceleration_m_per_s2\\.max"
         OR NOT out MATCHES "pass +kinematics_cycloidal\\.trace\\.velocity_m_per_s\\.max")
    message(FATAL_ERROR "compare did not fail the perturbed kinematic submission by case and quantity:\n${out}")
  endif()
endforeach()

# Bad input: each names the file (and line) and the problem; the other
# cases are still scored. A column in millimetres under its own name and
# under the metre name, a CSV with none of the kinematic columns, one that
# does not cover the cycle.
set(bad "${WORK}/bad")
file(MAKE_DIRECTORY "${bad}")
execute_process(COMMAND /usr/bin/python3 -c "
import sys
src, out = sys.argv[1], sys.argv[2]
def rows(name):
    return [l for l in open(src + '/' + name + '.csv') if not l.startswith('#')]
r = rows('kinematics_cycloidal')
open(out + '/kinematics_cycloidal.csv', 'w').write(r[0].replace('lift_m,', 'lift_mm,') + ''.join(r[1:]))
r = rows('kinematics_rrr')
open(out + '/kinematics_rrr.csv', 'w').write(''.join(l.split(',')[0] + chr(10) for l in r))
open(out + '/kinematics_drrd.csv', 'w').write(''.join(rows('kinematics_drrd')[:2000]))
r = [l.rstrip(chr(10)).split(',') for l in rows('kinematics_table')]
i = r[0].index('lift_m')
for row in r[1:]:
    row[i] = repr(float(row[i]) * 1000)
open(out + '/kinematics_table.csv', 'w').write(''.join(','.join(x) + chr(10) for x in r))
open(out + '/kinematics_parabolic.csv', 'w').write(''.join(rows('kinematics_parabolic')))
" "${WORK}/good" "${bad}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "making the bad kinematic submission failed")
endif()
execute_process(COMMAND "${COSCAD}" compare "${bad}" RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(rc EQUAL 0)
  message(FATAL_ERROR "compare passed the bad kinematic submission:\n${out}")
endif()
foreach(expect
    "pass +kinematics_parabolic\\.trace\\.lift_m\\.rms"
    "kinematics_cycloidal\\.csv:1: header: expected the column lift_m in metres, got the column lift_mm in millimetres"
    "kinematics_rrr\\.csv:1: header: expected at least one of the columns lift_m, velocity_m_per_s"
    "kinematics_drrd\\.csv: cam_angle_deg: expected angles covering the cycle, 0 to 359\\.9 deg, got 0 to"
    "fail +kinematics_table\\.trace\\.lift_m\\.units .*millimetres where metres are expected")
  if(NOT out MATCHES "${expect}")
    message(FATAL_ERROR "compare of bad kinematic input: no line matching '${expect}':\n${out}")
  endif()
endforeach()

# An export every degree (0, 1, ..., 359: every tenth row of the good
# submission) is compared at its own angles and passes as it does on the
# kit's grid.
set(coarse "${WORK}/coarse")
file(MAKE_DIRECTORY "${coarse}")
execute_process(COMMAND /usr/bin/python3 -c "
import sys
src, out = sys.argv[1], sys.argv[2]
for name in ('kinematics_cycloidal', 'kinematics_table'):
    r = [l for l in open(src + '/' + name + '.csv') if not l.startswith('#')]
    open(out + '/' + name + '.csv', 'w').write(r[0] + ''.join(r[1::10]))
" "${WORK}/good" "${coarse}" RESULT_VARIABLE rc)
execute_process(COMMAND "${COSCAD}" compare "${coarse}" RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "kinematics_cycloidal +22 passed, 0 failed"
   OR NOT out MATCHES "ref 0 \\(scale 0\\.0254, 360 samples\\)")
  message(FATAL_ERROR "compare of a 1 degree kinematic export:\n${out}")
endif()
