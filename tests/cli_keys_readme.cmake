# The README's "Case keys" table is `coscad keys` verbatim: every key with
# its range, unit and default.
execute_process(COMMAND "${COSCAD}" keys RESULT_VARIABLE rc OUTPUT_VARIABLE keys)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "coscad keys failed: ${rc}")
endif()
file(READ "${SOURCE}/README.md" readme)
string(FIND "${readme}" "${keys}" pos)
if(pos EQUAL -1)
  message(FATAL_ERROR "README.md's key table differs from `coscad keys`; replace it with that output")
endif()
