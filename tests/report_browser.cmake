# The report in a browser: coscad validate writes the report with
# its figures; headless Chromium loads it, every figure must have loaded
# and no link be broken (tests/report_browser_test.sh), and a screenshot is
# saved beside the report.
file(REMOVE_RECURSE "${WORK}")
execute_process(COMMAND "${COSCAD}" validate --suite analytic --report "${WORK}" RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "coscad validate --report failed")
endif()
execute_process(COMMAND bash "${SOURCE}/tests/report_browser_test.sh" "${WORK}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "browser check failed:\n${out}\n${err}")
endif()
string(REGEX MATCH "browser check: ([0-9]+) images loaded" m "${out}")
if(NOT m OR CMAKE_MATCH_1 LESS 12)
  message(FATAL_ERROR "the report should show the 12 figures of data/report/figures.toml:\n${out}")
endif()
if(NOT EXISTS "${WORK}/screenshot.png")
  message(FATAL_ERROR "no screenshot")
endif()
