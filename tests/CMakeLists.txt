# Catch2 unit and numeric tests, one file per unit (house style). Every
# test file links the same Catch2 main object.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(coscad_catch_main OBJECT catch_main.cc)
target_link_libraries(coscad_catch_main PUBLIC Catch2::Catch2)

function(coscad_add_test name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:coscad_catch_main>)
  target_link_libraries(${name} PRIVATE coscad_engine coscad_validation Catch2::Catch2)
  target_compile_definitions(${name} PRIVATE COSCAD_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  # --warn NoTests: a test whose name does not round-trip through the
  # filter (a comma or semicolon in it) runs nothing and must fail, not pass.
  catch_discover_tests(${name} EXTRA_ARGS --warn NoTests)
endfunction()

coscad_add_test(test_motion_laws test_motion_laws.cc)
coscad_add_test(test_cam_program test_cam_program.cc)
coscad_add_test(test_kinematics test_kinematics.cc)
coscad_add_test(test_contact test_contact.cc)
coscad_add_test(test_rk4 test_rk4.cc)
coscad_add_test(test_rk4_multiprecision test_rk4_multiprecision.cc)
coscad_add_test(test_rk45 test_rk45.cc)
coscad_add_test(test_cvode test_cvode.cc)
coscad_add_test(test_cam_follower_system test_cam_follower_system.cc)
coscad_add_test(test_case_input test_case_input.cc)
coscad_add_test(test_validation_suites test_validation_suites.cc)
coscad_add_test(test_smoothing_spline test_smoothing_spline.cc)
coscad_add_test(test_lift_error test_lift_error.cc)
coscad_add_test(test_inspection_file test_inspection_file.cc)
coscad_add_test(test_flights test_flights.cc)
coscad_add_test(test_cam_geometry test_cam_geometry.cc)

# The command line as a user meets it: exit codes, messages, no output file
# on bad input.
add_test(NAME cli_bad_input COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work
  -DDATA=${PROJECT_SOURCE_DIR}/tests/data
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.cmake)
add_test(NAME cli_simulate_outputs COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_outputs
  -DCASES=${PROJECT_SOURCE_DIR}/data/cases -DISA=${COSCAD_ISA_RESOLVED}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_simulate_outputs.cmake)
add_test(NAME cli_cam_geometry COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_cam_geometry
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_cam_geometry.cmake)
add_test(NAME cli_plot COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_plot -DSOURCE=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_plot.cmake)
add_test(NAME cli_compare COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_compare
  -DSOURCE=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_compare.cmake)
add_test(NAME cli_determinism COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_determinism
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_determinism.cmake)
if(COSCAD_WITH_MPI)
  add_test(NAME cli_mpi_montecarlo COMMAND ${CMAKE_COMMAND}
    -DCOSCAD=$<TARGET_FILE:coscad> -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_mpi
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_mpi.cmake)
  set_tests_properties(cli_mpi_montecarlo PROPERTIES LABELS "mpi")
endif()
add_test(NAME report_browser COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/report_browser
  -DSOURCE=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/report_browser.cmake)
