# run(COMMAND...): runs a command from ${WORK}/elsewhere (a folder with
# nothing of coscad's in it), stops the test with its output when it
# fails, and leaves its standard output in `out`.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
    WORKING_DIRECTORY "${WORK}/elsewhere")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${ARGN}\nfailed (${rc}):\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

# expect_python_package(DIST_PACKAGES DATA): when the Python module is built
# (PYTHON set), the package installed in DIST_PACKAGES imports and finds its
# data at DATA, relative to itself.
function(expect_python_package dist_packages data)
  if(NOT PYTHON)
    return()
  endif()
  set(ENV{PYTHONPATH} "${dist_packages}")
  run("${PYTHON}" -c "import coscad\nprint(coscad.data_dir())\nprint(coscad.theory()['preload_N'])")
  set(ENV{PYTHONPATH} "")
  file(REAL_PATH "${data}" want)
  if(NOT out MATCHES "^${want}\n")
    message(FATAL_ERROR "the Python package in ${dist_packages} reads its data from ${out}, expected ${want}")
  endif()
endfunction()
