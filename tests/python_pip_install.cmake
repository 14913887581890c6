# pip install . as a user meets it (pyproject.toml, setup.py), offline.
#
# MODE=install: a fresh virtual environment made with
# `PYTHON -m venv --system-site-packages` (Debian's NumPy and pybind11 seen
# from it), `pip install --no-build-isolation --no-index SOURCE` into it; then,
# from a folder with nothing of coscad's in it and no PYTHONPATH or
# COSCAD_DATA_DIR, `import coscad` must come from the environment, hold every
# file of python/coscad/, read its data from the package's coscad/data, pass
# the analytic validation suite, and give the basic case's criteria equal,
# value by value, to this build's `coscad simulate --json`.
#
# MODE=no_numpy: a virtual environment without --system-site-packages (no
# NumPy in it) is refused by the build with the message naming its
# interpreter and the Debian package, before anything is configured.
#
# The wheel's CMake build folder is SOURCE/build/pip (setup.py), kept
# between runs; LAUNCHER (this build's CMAKE_CXX_COMPILER_LAUNCHER, e.g.
# ccache) is used when the environment names none.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/elsewhere")
include("${CMAKE_CURRENT_LIST_DIR}/run_from_elsewhere.cmake")

set(ENV{PYTHONPATH} "")
set(ENV{COSCAD_DATA_DIR} "")
set(ENV{PIP_DISABLE_PIP_VERSION_CHECK} 1)
set(ENV{PIP_NO_INPUT} 1)
if(LAUNCHER AND NOT DEFINED ENV{CMAKE_CXX_COMPILER_LAUNCHER})
  set(ENV{CMAKE_CXX_COMPILER_LAUNCHER} "${LAUNCHER}")
endif()

if(MODE STREQUAL "no_numpy")
  set(venv "${WORK}/venv_without_numpy")
  run("${PYTHON}" -m venv "${venv}")
  execute_process(COMMAND "${venv}/bin/python" -c "import numpy" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${venv} imports numpy: the test needs an environment without it")
  endif()
  set(ENV{COSCAD_PIP_BUILD_DIR} "${WORK}/cmake_build")
  execute_process(COMMAND "${venv}/bin/python" -m pip install --no-build-isolation --no-index "${SOURCE}"
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err WORKING_DIRECTORY "${WORK}/elsewhere")
  set(all "${out}\n${err}")
  if(rc EQUAL 0)
    message(FATAL_ERROR "pip install into ${venv} (no NumPy) succeeded; it must be refused:\n${all}")
  endif()
  string(CONCAT want "coscad: building the Python module needs NumPy for ${venv}/bin/python "
    "\\(it returns NumPy arrays\\), and that interpreter cannot import numpy \\(.*\\): "
    "apt install python3-numpy, and install with /usr/bin/python3 or in a virtual environment "
    "made with /usr/bin/python3 -m venv --system-site-packages")
  string(REGEX REPLACE "\n *" " " flat "${all}")  # pip may wrap the backend's lines
  if(NOT flat MATCHES "${want}")
    message(FATAL_ERROR "pip install into ${venv} (no NumPy) failed without the NumPy message:\n${all}")
  endif()
  if(EXISTS "${WORK}/cmake_build")
    message(FATAL_ERROR "the refused build still configured ${WORK}/cmake_build")
  endif()
  execute_process(COMMAND "${venv}/bin/python" -c "import coscad" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET
    WORKING_DIRECTORY "${WORK}/elsewhere")
  if(rc EQUAL 0)
    message(FATAL_ERROR "${venv} imports coscad after the refused install")
  endif()
  message(STATUS "refused as it should be")
  return()
endif()

if(NOT MODE STREQUAL "install")
  message(FATAL_ERROR "python_pip_install.cmake: MODE must be install or no_numpy, got '${MODE}'")
endif()
set(venv "${WORK}/venv")
run("${PYTHON}" -m venv --system-site-packages "${venv}")
run("${venv}/bin/python" -m pip install --no-build-isolation --no-index "${SOURCE}")
run("${COSCAD}" simulate --no-timing --json "${WORK}/cli.json")
run("${venv}/bin/python" "${CMAKE_CURRENT_LIST_DIR}/python_pip_check.py" "${WORK}/cli.json" "${venv}" "${SOURCE}")
message(STATUS "${out}")
