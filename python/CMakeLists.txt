# python/: the Python module `coscad` (pybind11), built when Python 3 and
# pybind11 are found. The build tree's package is build/python/coscad
# (PYTHONPATH=build/python); install puts it in the Debian Python path
# (lib/python3/dist-packages). Not built with sanitizers (an ASan extension
# does not load into a plain interpreter) or with MPI.
# COSCAD_PYTHON_REQUIRED (set by setup.py for pip install) makes "off" an error.
option(COSCAD_PYTHON_REQUIRED "Stop when the Python module cannot be built" OFF)
set(_coscad_python_off STATUS)
if(COSCAD_PYTHON_REQUIRED)
  set(_coscad_python_off FATAL_ERROR)
endif()
if(CMAKE_CXX_FLAGS MATCHES "sanitize" OR COSCAD_WITH_MPI)
  message(${_coscad_python_off} "coscad Python module: off (sanitizer or MPI build)")
  return()
endif()
# Debian's interpreter first: the Debian packages (pybind11, NumPy, pytest,
# matplotlib) belong to it, whatever python3 comes first on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(${_coscad_python_off} "coscad Python module: off (Python 3 development files or pybind11 not found)")
  return()
endif()
message(STATUS "coscad Python module: on (Python ${Python3_VERSION}, pybind11 ${pybind11_VERSION})")

set(COSCAD_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/coscad)
# NO_EXTRAS: no link-time optimisation or stripping (a quick link; the
# engine's code is the static libraries' either way).
pybind11_add_module(coscad_python NO_EXTRAS coscad_module.cc)
set_target_properties(coscad_python PROPERTIES OUTPUT_NAME _coscad LIBRARY_OUTPUT_DIRECTORY ${COSCAD_PYTHON_DIR})
target_link_libraries(coscad_python PRIVATE coscad_engine coscad_validation coscad_reports)
configure_file(coscad/__init__.py ${COSCAD_PYTHON_DIR}/__init__.py COPYONLY)
# Type stubs and the PEP 561 marker, beside the module (python/tests/test_stubs.py checks them).
configure_file(coscad/__init__.pyi ${COSCAD_PYTHON_DIR}/__init__.pyi COPYONLY)
configure_file(coscad/py.typed ${COSCAD_PYTHON_DIR}/py.typed COPYONLY)

set(COSCAD_PYTHON_INSTALL_DIR lib/python3/dist-packages/coscad CACHE STRING
  "Where install puts the Python package, relative to the prefix (Debian's path)")
install(TARGETS coscad_python LIBRARY DESTINATION ${COSCAD_PYTHON_INSTALL_DIR} COMPONENT python)
install(FILES coscad/__init__.py DESTINATION ${COSCAD_PYTHON_INSTALL_DIR} COMPONENT python)
install(FILES coscad/__init__.pyi coscad/py.typed DESTINATION ${COSCAD_PYTHON_INSTALL_DIR} COMPONENT python)
set(COSCAD_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)  # tests/ install checks
# The .deb's Depends: the module is built for this Python minor version (its
# ABI tag) and returns NumPy arrays.
math(EXPR _coscad_python_next "${Python3_VERSION_MINOR} + 1")
set(COSCAD_PYTHON_DEPENDS "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}~), \
python3 (<< ${Python3_VERSION_MAJOR}.${_coscad_python_next}), python3-numpy" PARENT_SCOPE)

if(COSCAD_BUILD_TESTS)
  enable_testing()
  add_test(NAME python_module
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python_module PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;COSCAD=$<TARGET_FILE:coscad>;COSCAD_SOURCE=${PROJECT_SOURCE_DIR};COSCAD_WORK=${CMAKE_CURRENT_BINARY_DIR}/pytest_work;MPLBACKEND=Agg")
endif()
