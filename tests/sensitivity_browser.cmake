# The tornado charts in a browser: coscad sensitivity --plot writes a PNG
# and an SVG per criterion and report.html; headless Chromium loads the
# page, every chart must have loaded and no link be broken
# (tests/report_browser_test.sh).
file(REMOVE_RECURSE "${WORK}")
execute_process(COMMAND "${COSCAD}" sensitivity --keys speed_rpm,follower.mass_kg,spring.initial_compression_m
  --criteria contact_force_N.rise_max,cam_torque_N_m.rise_max --keep-solver --plot "${WORK}"
  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "coscad sensitivity --plot failed (${rc}): ${err}")
endif()
foreach(name contact_force_N_rise_max cam_torque_N_m_rise_max)
  foreach(ext png svg)
    if(NOT EXISTS "${WORK}/figures/${name}.${ext}")
      message(FATAL_ERROR "no ${name}.${ext}")
    endif()
  endforeach()
  file(READ "${WORK}/figures/${name}.svg" svg)
  if(NOT svg MATCHES "spring\\.initial_compression_m")
    message(FATAL_ERROR "${name}.svg does not name the keys")
  endif()
endforeach()
execute_process(COMMAND bash "${SOURCE}/tests/report_browser_test.sh" "${WORK}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "browser check failed:\n${out}\n${err}")
endif()
string(REGEX MATCH "browser check: ([0-9]+) images loaded" m "${out}")
if(NOT m OR NOT CMAKE_MATCH_1 EQUAL 2)
  message(FATAL_ERROR "the page should show the 2 tornado charts:\n${out}")
endif()
