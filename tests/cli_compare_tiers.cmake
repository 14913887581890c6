# compare's table per tier, on a kit folder made here (--benchmark): the
# kit's basic_cycloidal (full tier) beside a hand-made one-mass reference
# with flights and a separation speed. A one-mass submission that gives the
# separation speed and the first flight only passes, its tier's table lists
# what it left out, and the text, the Markdown report and --json agree.
file(REMOVE_RECURSE "${WORK}")
set(kit "${WORK}/kit")
file(MAKE_DIRECTORY "${kit}/cases" "${kit}/reference" "${WORK}/results")
file(COPY "${SOURCE}/data/benchmark/cases/basic_cycloidal.toml" DESTINATION "${kit}/cases")
file(COPY "${SOURCE}/data/benchmark/reference/basic_cycloidal.json" "${SOURCE}/data/benchmark/reference/basic_cycloidal.csv"
     DESTINATION "${kit}/reference")
file(WRITE "${kit}/cases/one_mass_fixture.toml" "# a hand-made fixture: only its name is read\n")
file(WRITE "${kit}/reference/one_mass_fixture.json" [=[{
  "tier": "one_mass",
  "flights": [{"lift_off": {"cam_angle_deg": 95.89}, "duration_deg": 0.713, "separation_max_m": 6.76e-7,
               "recontact_velocity_m_per_s": 0.0431},
              {"lift_off": {"cam_angle_deg": 101.2}, "duration_deg": 0.2, "separation_max_m": 1.0e-7,
               "recontact_velocity_m_per_s": 0.01}],
  "separation_speed_rpm": 1480.0,
  "residual_vibration": {"amplitude_m": 2.0e-6, "frequency_Hz": 2600.0}}]=])
file(WRITE "${WORK}/results/one_mass_fixture.json" [=[{"tier": "one_mass", "separation_speed_rpm": 1482.0,
  "flights": [{"lift_off": {"cam_angle_deg": 95.9}, "duration_deg": 0.714, "separation_max_m": 6.8e-7,
               "recontact_velocity_m_per_s": 0.0432}], "cost": {"cpu_time_s": 0.5, "steps": 1000}}]=])
execute_process(COMMAND "${COSCAD}" compare "${WORK}/results" --benchmark "${kit}" --report "${WORK}/report"
  --json "${WORK}/out.json" RESULT_VARIABLE rc OUTPUT_VARIABLE out)
foreach(expect
    "pass +one_mass_fixture\\.separation_speed_rpm"
    "pass +one_mass_fixture\\.flights\\.1\\.recontact_velocity_m_per_s"
    "\n  full +1 +0 +0 +0 "
    "\n  one_mass +1 +1 +1 +0 +0\\.[0-9]+ +one_mass_fixture +0\\.5 +1000 "
    "tier one_mass: 1 of 1 cases submitted, 1 passed, 0 failed"
    "one_mass_fixture +pass, largest share of tolerance [0-9.e-]+; not submitted: flights\\.2, residual_vibration\\.amplitude_m, residual_vibration\\.frequency_Hz"
    "\n6 passed, 0 failed\n")
  if(NOT out MATCHES "${expect}")
    message(FATAL_ERROR "compare's tier tables: no match for '${expect}' (rc ${rc}):\n${out}")
  endif()
endforeach()
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "compare failed a passing one-mass submission:\n${out}")
endif()
file(READ "${WORK}/report/report.md" md)
if(NOT md MATCHES "## Summary per tier" OR NOT md MATCHES "\\| one_mass \\| 1 \\| 1 \\| 1 \\| 0 \\|"
   OR NOT md MATCHES "## Tier one_mass" OR NOT md MATCHES "flights\\.2, residual_vibration\\.amplitude_m")
  message(FATAL_ERROR "the report has no table per tier:\n${md}")
endif()
file(READ "${WORK}/out.json" j)
string(JSON t1 GET "${j}" tiers 1 tier)
string(JSON t1_passed GET "${j}" tiers 1 passed)
string(JSON t1_steps GET "${j}" tiers 1 cost steps)
string(JSON c1_tier GET "${j}" cases 1 tier)
string(JSON c1_missing GET "${j}" cases 1 not_submitted_quantities 0)
if(NOT t1 STREQUAL "one_mass" OR NOT t1_passed EQUAL 1 OR NOT t1_steps EQUAL 1000 OR NOT c1_tier STREQUAL "one_mass"
   OR NOT c1_missing STREQUAL "flights.2")
  message(FATAL_ERROR "compare --json: tiers and cases do not carry the tier table:\n${j}")
endif()
# The flights outside their tolerance fail by case and quantity.
file(WRITE "${WORK}/results/one_mass_fixture.json" [=[{"flights": [{"lift_off": {"cam_angle_deg": 96.2}}],
  "separation_speed_rpm": 1500.0}]=])
execute_process(COMMAND "${COSCAD}" compare "${WORK}/results" --benchmark "${kit}" RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(rc EQUAL 0 OR NOT out MATCHES "fail +one_mass_fixture\\.flights\\.1\\.lift_off\\.cam_angle_deg"
   OR NOT out MATCHES "fail +one_mass_fixture\\.separation_speed_rpm"
   OR NOT out MATCHES "\n  one_mass +1 +1 +0 +1 ")
  message(FATAL_ERROR "compare did not fail the wrong one-mass submission by case and quantity:\n${out}")
endif()
