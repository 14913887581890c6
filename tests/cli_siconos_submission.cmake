# Siconos scored on the one-mass tier: bench/siconos_submission.py solves the
# one-mass cases with Siconos (rigid cam, rigid unilateral contact, Newton
# impact, Moreau-Jean time-stepping) and its submission must pass; the same
# submission with the flights' durations scaled by 1.05 must fail, naming the
# case and the quantity.
#   KIT=fixture    the cases of tests/data/siconos_fixture (references: the
#                  rigid closed forms, bench/rigid_one_mass.py), scored by its
#                  score.py; with FULL_LIMIT=ON also against coscad's full
#                  model toward the one-mass limit (full_limit.py, with
#                  JUMP_SPEED=ON its jump-speed too).
#   KIT=fixture_compare  the fixture scored by `coscad compare --benchmark`
#                  (the kit's per-tier compare, with the kit's tolerances).
#   KIT=benchmark  the kit's one_mass_*.toml cases with a near-rigid contact,
#                  scored by `coscad compare`.
# ARGS: extra options of the submission (step, resolution).
file(REMOVE_RECURSE "${WORK}")
if(KIT STREQUAL "benchmark")
  set(cases_dir "${SOURCE}/data/benchmark/cases")
  # coscad's references have the Hertz contact: only the near-rigid ones
  # (tests/data/siconos_fixture/full_limit.py, RIGID_ETA) are Siconos's.
  set(kit_args --rigid-eta-max 4.4e-15)
else()
  set(cases_dir "${SOURCE}/tests/data/siconos_fixture/cases")
endif()
# Bad input stops with the file, the key, its range and the value.
file(READ "${SOURCE}/tests/data/siconos_fixture/cases/one_mass_cycloidal_contact.toml" good_case)
string(REPLACE "speed_rpm = 1500.0" "speed_rpm = -5.0" bad_case "${good_case}")
file(WRITE "${WORK}/bad_cases/one_mass_bad_speed.toml" "${bad_case}")
execute_process(COMMAND /usr/bin/python3 "${SOURCE}/bench/siconos_submission.py" "${WORK}/bad"
    --cases-dir "${WORK}/bad_cases" --no-separation-speed
  RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "one_mass_bad_speed\.toml: speed_rpm: expected a number in \(0, 100000\] rpm, got -5\.0"
   OR EXISTS "${WORK}/bad/one_mass_bad_speed.json")
  message(FATAL_ERROR "a speed out of range did not stop the submission with its message (rc ${rc}):\n${log}\n${err}")
endif()
separate_arguments(extra_args UNIX_COMMAND "${ARGS}")
list(APPEND extra_args ${kit_args})
foreach(kind good perturbed)
  set(extra ${extra_args})
  if(kind STREQUAL "perturbed")
    list(APPEND extra --perturb 1.05 --no-separation-speed)
  endif()
  execute_process(COMMAND /usr/bin/python3 "${SOURCE}/bench/siconos_submission.py" "${WORK}/${kind}"
      --cases-dir "${cases_dir}" ${extra}
    RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the Siconos submission failed to run:\n${log}\n${err}")
  endif()
  message(STATUS "${kind} submission:\n${log}")
  if(KIT STREQUAL "benchmark")
    execute_process(COMMAND "${COSCAD}" compare "${WORK}/${kind}" RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  elseif(KIT STREQUAL "fixture_compare")
    execute_process(COMMAND "${COSCAD}" compare "${WORK}/${kind}" --benchmark "${SOURCE}/tests/data/siconos_fixture"
      RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  else()
    execute_process(COMMAND /usr/bin/python3 "${SOURCE}/tests/data/siconos_fixture/score.py" "${WORK}/${kind}"
      RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  endif()
  if(kind STREQUAL "good")
    if(NOT rc EQUAL 0 OR NOT out MATCHES "\n[1-9][0-9]* passed, 0 failed\n")
      message(FATAL_ERROR "the Siconos submission did not pass:\n${log}\n${out}\n${err}")
    endif()
    message(STATUS "scored:\n${out}")
  elseif(rc EQUAL 0 OR NOT out MATCHES "fail +one_mass_[a-z0-9_]+\\.flights\\.1\\.duration_deg")
    message(FATAL_ERROR "the perturbed Siconos submission did not fail by case and quantity:\n${out}")
  endif()
endforeach()
if(FULL_LIMIT AND NOT KIT STREQUAL "benchmark")
  set(jump)
  if(JUMP_SPEED)
    set(jump --jump-speed)
  endif()
  execute_process(COMMAND /usr/bin/python3 "${SOURCE}/tests/data/siconos_fixture/full_limit.py" "${COSCAD}"
      "${WORK}/good" ${jump}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "\n[1-9][0-9]* passed, 0 failed\n")
    message(FATAL_ERROR "Siconos against coscad's full model toward the one-mass limit:\n${out}\n${err}")
  endif()
  message(STATUS "against coscad's full model toward the one-mass limit:\n${out}")
endif()
