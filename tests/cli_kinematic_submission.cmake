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
