# The `doc` target: the API reference of the public headers, by Doxygen
# (Debian package doxygen), in build/docs/api/html. Not part of `all`:
#   cmake --build build --target doc
# Without Doxygen there is no such target, and configuring says so.
find_package(Doxygen QUIET)
find_program(COSCAD_DOC_PYTHON python3)
if(NOT DOXYGEN_FOUND OR NOT COSCAD_DOC_PYTHON)
  message(STATUS "API reference: no `doc` target (needs doxygen and python3: apt-get install doxygen)")
  return()
endif()

# The public API: the umbrella header and what it names as public
# (coscad/coscad.h), the model's headers for the types the API takes and
# returns, and the guide as the main page.
set(_coscad_doc_headers
  coscad/coscad.h
  engine/api.h engine/case.h engine/case_file.h engine/case_keys.h engine/setup.h engine/run.h
  engine/montecarlo.h engine/sweep.h engine/jump_speed.h engine/json_results.h engine/flights.h
  engine/trace_csv.h engine/resources.h
  reference/input_error.h reference/cam_geometry.h reference/parameters.h reference/cam_program.h
  reference/lift_error.h reference/criteria.h reference/cam_follower_system.h
  reference/theoretical_characteristics.h solvers/ode_system.h solvers/cvode_method.h)
set(COSCAD_DOC_INPUT "")
foreach(_h IN LISTS _coscad_doc_headers)
  string(APPEND COSCAD_DOC_INPUT " \\\n  \"${PROJECT_SOURCE_DIR}/${_h}\"")
endforeach()
string(APPEND COSCAD_DOC_INPUT " \\\n  \"${PROJECT_SOURCE_DIR}/docs/api.md\"")
set(COSCAD_DOC_OUTPUT ${PROJECT_BINARY_DIR}/docs/api)
configure_file(${PROJECT_SOURCE_DIR}/docs/Doxyfile.in ${PROJECT_BINARY_DIR}/docs/Doxyfile @ONLY)

add_custom_target(doc
  COMMAND ${CMAKE_COMMAND} -E make_directory ${COSCAD_DOC_OUTPUT}
  COMMAND ${DOXYGEN_EXECUTABLE} ${PROJECT_BINARY_DIR}/docs/Doxyfile
  COMMAND ${CMAKE_COMMAND} -E echo "API reference: ${COSCAD_DOC_OUTPUT}/html/index.html (warnings: ${COSCAD_DOC_OUTPUT}/warnings.log)"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  COMMENT "Doxygen: the API reference of the public headers"
  VERBATIM)
set(COSCAD_DOC_HEADERS ${_coscad_doc_headers})  # the docs test checks each one renders
