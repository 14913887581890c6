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
coscad_add_test(test_dop853 test_dop853.cc)
coscad_add_test(test_cvode test_cvode.cc)
coscad_add_test(test_cam_follower_system test_cam_follower_system.cc)
coscad_add_test(test_case_input test_case_input.cc)
coscad_add_test(test_validation_suites test_validation_suites.cc)
coscad_add_test(test_joint_suite test_joint_suite.cc)
coscad_add_test(test_smoothing_spline test_smoothing_spline.cc)
coscad_add_test(test_lift_error test_lift_error.cc)
coscad_add_test(test_inspection_like test_inspection_like.cc)
coscad_add_test(test_run_cache test_run_cache.cc)
coscad_add_test(test_manufactured_solution test_manufactured_solution.cc)
coscad_add_test(test_closed_forms test_closed_forms.cc)
coscad_add_test(test_random_cases test_random_cases.cc)
# The hidden [.long] draws of the property test: label long, outside the default run.
add_test(NAME random_cases_long COMMAND test_random_cases "[.long]")
set_tests_properties(random_cases_long PROPERTIES LABELS "long")
coscad_add_test(test_inspection_file test_inspection_file.cc)
coscad_add_test(test_benchmark_kit test_benchmark_kit.cc)
target_link_libraries(test_benchmark_kit PRIVATE tomlplusplus::tomlplusplus)
coscad_add_test(test_flights test_flights.cc)
coscad_add_test(test_cam_geometry test_cam_geometry.cc)
coscad_add_test(test_setup test_setup.cc)
coscad_add_test(test_table_segments test_table_segments.cc)
coscad_add_test(test_table_rounding test_table_rounding.cc)
coscad_add_test(test_designer_numbers test_designer_numbers.cc)
coscad_add_test(test_sensitivity test_sensitivity.cc)
coscad_add_test(test_design test_design.cc)
coscad_add_test(test_reduced_models test_reduced_models.cc)

# The command line as a user meets it: exit codes, messages, no output file
# on bad input.
add_test(NAME cli_solver_failure COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_solver_failure_work
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_solver_failure.cmake)
add_test(NAME cli_bad_input COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work
  -DDATA=${PROJECT_SOURCE_DIR}/tests/data
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.cmake)
add_test(NAME cli_simulate_outputs COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_outputs
  -DCASES=${PROJECT_SOURCE_DIR}/data/cases -DISA=${COSCAD_ISA_RESOLVED}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_simulate_outputs.cmake)
add_test(NAME cli_table_verbs COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_table_verbs
  -DCASES=${PROJECT_SOURCE_DIR}/data/cases
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_table_verbs.cmake)
add_test(NAME cli_cam_geometry COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_cam_geometry
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_cam_geometry.cmake)
add_test(NAME cli_plot COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_plot -DSOURCE=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_plot.cmake)
# reports/make_figures.py on synthetic traces: each kind drawn twice to the
# same bytes, what it shows (the contact-force axis from 0, the spring
# margin's gaps, breaks and segments) and its refusals of bad input.
add_test(NAME make_figures_self_test COMMAND python3 ${PROJECT_SOURCE_DIR}/reports/make_figures.py
  --self-test ${CMAKE_CURRENT_BINARY_DIR}/make_figures_self_test)
add_test(NAME cli_compare COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_compare
  -DSOURCE=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_compare.cmake)
# The compiled-peer benchmark (bench/peer_compiled.cc) runs and prints its
# result line; a smoke run of a few seconds, nothing timed is asserted.
if(COSCAD_BUILD_BENCHMARKS)
  add_test(NAME bench_peer_compiled_smoke COMMAND ${CMAKE_COMMAND}
    -DPEER=$<TARGET_FILE:peer_compiled> -P ${CMAKE_CURRENT_SOURCE_DIR}/bench_peer_compiled.cmake)
endif()
add_test(NAME cli_peer_submission COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_peer -DSOURCE=${PROJECT_SOURCE_DIR}
  -DCASES=basic_cycloidal -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_peer_submission.cmake)
# Every case the peer covers (about a minute of Python).
add_test(NAME cli_peer_submission_all COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_peer_all -DSOURCE=${PROJECT_SOURCE_DIR}
  -DCASES= -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_peer_submission.cmake)
set_tests_properties(cli_peer_submission_all PROPERTIES LABELS "long")
# The kinematic tier scores a program that is not coscad: the independent
# sympy submission passes every kinematic case, and with its acceleration
# scaled by 1.001 fails, naming the case and the quantity.
add_test(NAME cli_kinematic_submission COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_kinematic -DSOURCE=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_kinematic_submission.cmake)
# compare's table per tier on a made-up kit with a hand-made one-mass reference.
add_test(NAME cli_compare_tiers COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_compare_tiers -DSOURCE=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_compare_tiers.cmake)
# The neutral format: JSON twins equal to the TOML cases and valid against
# the published schema; the results writer's output valid against its tier's.
add_test(NAME benchmark_schema COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/benchmark_schema_check.py
  --coscad $<TARGET_FILE:coscad> ${PROJECT_SOURCE_DIR}/data/benchmark)
# Siconos (python3-siconos) scored on the one-mass tier: its rigid one-mass
# model against the rigid closed forms and coscad's full model toward the
# one-mass limit (tests/cli_siconos_submission.cmake). SICONOS_KIT: fixture_compare
# (tests/data/siconos_fixture) until the kit has one_mass cases, then benchmark.
set(SICONOS_KIT fixture_compare)
add_test(NAME cli_siconos_submission COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_siconos -DSOURCE=${PROJECT_SOURCE_DIR}
  -DKIT=${SICONOS_KIT} -DFULL_LIMIT=ON "-DARGS=--step-deg 0.01 --sep-step-deg 0.05 --resolution 0.1"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_siconos_submission.cmake)
# The same at the submission's default resolution, with coscad's jump-speed
# toward the limit (a few minutes).
add_test(NAME cli_siconos_submission_long COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_siconos_long -DSOURCE=${PROJECT_SOURCE_DIR}
  -DKIT=${SICONOS_KIT} -DFULL_LIMIT=ON -DJUMP_SPEED=ON -DARGS=
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_siconos_submission.cmake)
set_tests_properties(cli_siconos_submission_long PROPERTIES LABELS "long")
# The references' stated uncertainty, derived again for one case.
add_test(NAME cli_benchmark_uncertainty COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/make-benchmark-reference
  --coscad $<TARGET_FILE:coscad> --check basic_cycloidal)
add_test(NAME cli_dop853 COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_dop853_work
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_dop853.cmake)
add_test(NAME cli_determinism COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_determinism
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_determinism.cmake)
if(COSCAD_WITH_MPI)
  add_test(NAME cli_mpi_montecarlo COMMAND ${CMAKE_COMMAND}
    -DCOSCAD=$<TARGET_FILE:coscad> -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_mpi
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_mpi.cmake)
  set_tests_properties(cli_mpi_montecarlo PROPERTIES LABELS "mpi")
endif()
# No tracked file names a path outside the repository.
add_test(NAME cli_no_outside_paths COMMAND ${CMAKE_COMMAND}
  -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_no_outside_paths
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_no_outside_paths.cmake)
# docs/model.md names functions and sections that exist.
add_test(NAME cli_model_references COMMAND ${CMAKE_COMMAND}
  -DSOURCE=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_model_references.cmake)
add_test(NAME cli_joint_suite COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_joint -DSAMPLES=4
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_joint_suite.cmake)
# The joint suite at the families' 200 realisations (about 60 s of CPU).
add_test(NAME cli_joint_suite_full COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_joint_full
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_joint_suite.cmake)
set_tests_properties(cli_joint_suite_full PROPERTIES LABELS "long")
add_test(NAME report_browser COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/report_browser
  -DSOURCE=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/report_browser.cmake)
add_test(NAME sensitivity_browser COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/sensitivity_browser
  -DSOURCE=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/sensitivity_browser.cmake)
add_test(NAME cli_sensitivity COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_sensitivity
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_sensitivity.cmake)
coscad_add_test(test_lift_table test_lift_table.cc)
coscad_add_test(test_table_inputs test_table_inputs.cc)
add_test(NAME cli_keys_readme COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DSOURCE=${PROJECT_SOURCE_DIR}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_keys_readme.cmake)

# Install, then build and run examples/downstream against the installed
# package (a few seconds: one cycle, one small program to compile). Not in
# sanitizer builds: a program built outside them cannot link their objects.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME install_downstream COMMAND ${CMAKE_COMMAND}
    -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_downstream
    -DPYTHON=${COSCAD_PYTHON_EXECUTABLE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_downstream.cmake)
endif()

# The .deb: build with CPack, unpack with dpkg-deb -x, run the validation's
# analytic suite from the unpacked tree.
find_program(COSCAD_DPKG_DEB dpkg-deb)
if(COSCAD_DPKG_DEB AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME debian_package COMMAND ${CMAKE_COMMAND}
    -DBUILD=${PROJECT_BINARY_DIR} -DVERSION=${PROJECT_VERSION} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/debian_package
    -DPYTHON=${COSCAD_PYTHON_EXECUTABLE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/debian_package.cmake)
endif()
coscad_add_test(test_table_breaks test_table_breaks.cc)

# The shipped machine code against the instruction set (cmake/instruction_set.cmake):
# in the default build, no AVX, FMA, BMI or SSE4 instruction outside
# run-time dispatched functions in the CLI, the static libraries and the
# Python module; in the opt-in x86-64-v3 build the same search must find them.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_OBJDUMP)
  set(_coscad_shipped_code $<TARGET_FILE:coscad>)
  foreach(_name reference solvers engine validation reports)
    list(APPEND _coscad_shipped_code $<TARGET_FILE:coscad_${_name}>)
  endforeach()
  if(TARGET coscad_python)
    list(APPEND _coscad_shipped_code $<TARGET_FILE:coscad_python>)
  endif()
  add_test(NAME binary_instruction_set COMMAND ${CMAKE_COMMAND}
    -DOBJDUMP=${CMAKE_OBJDUMP} -DEXPECT=${COSCAD_ISA} "-DFILES=${_coscad_shipped_code}"
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/binary_instruction_set
    -P ${CMAKE_CURRENT_SOURCE_DIR}/binary_instruction_set.cmake)
endif()

# pip install . (pyproject.toml, setup.py) offline into a fresh virtual
# environment: the module imports from another folder, finds its packaged
# data and gives the CLI's criteria; a Python without NumPy is refused.
# Label packaging: the install test builds the module again (its own CMake
# folder under build/pip; quick with a warm ccache). Not in sanitizer builds.
if(COSCAD_PYTHON_EXECUTABLE AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  foreach(_mode install no_numpy)
    add_test(NAME python_pip_${_mode} COMMAND ${CMAKE_COMMAND}
      -DMODE=${_mode} -DPYTHON=${COSCAD_PYTHON_EXECUTABLE} -DCOSCAD=$<TARGET_FILE:coscad>
      -DSOURCE=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/python_pip_${_mode}
      -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/python_pip_install.cmake)
    set_tests_properties(python_pip_${_mode} PROPERTIES LABELS "packaging")
  endforeach()
endif()

# coscad --version names the version and the commit (git describe of the
# source tree at build time; "unknown" for a tree without git).
add_test(NAME cli_version COMMAND ${CMAKE_COMMAND}
  -DCOSCAD=$<TARGET_FILE:coscad> -DSOURCE=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
  -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_version
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_version.cmake)
# The C++ API's one naming scheme for criteria (engine/montecarlo.h),
# through the umbrella header <coscad/coscad.h>.
coscad_add_test(test_api_names test_api_names.cc)

# docs/api.md's code compiled and run (tests/docs_api.py): its CMake project
# finds this build tree as a package (the installed package's
# coscadConfig.cmake over the build tree's targets, written here), every
# ```cpp block builds as a program against the build's libraries and exits
# 0, and the numbers a program prints equal the CLI's.
set(_coscad_build_package ${CMAKE_CURRENT_BINARY_DIR}/docs_api_package)
export(TARGETS coscad_reference coscad_solvers coscad_engine coscad_validation coscad_reports
  NAMESPACE coscad:: FILE ${_coscad_build_package}/coscadTargets.cmake)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/coscadConfig.cmake.in
  ${_coscad_build_package}/coscadConfig.cmake INSTALL_DESTINATION ${_coscad_build_package}
  INSTALL_PREFIX ${_coscad_build_package})
write_basic_package_version_file(${_coscad_build_package}/coscadConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
add_test(NAME docs_api COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_api.py
  --doc ${PROJECT_SOURCE_DIR}/docs/api.md --work ${CMAKE_CURRENT_BINARY_DIR}/docs_api
  --package ${_coscad_build_package} --coscad $<TARGET_FILE:coscad> --cmake ${CMAKE_COMMAND}
  --cxx ${CMAKE_CXX_COMPILER} --generator ${CMAKE_GENERATOR} --build-type ${CMAKE_BUILD_TYPE}
  "--cxx-flags=${CMAKE_CXX_FLAGS}" "--linker-flags=${CMAKE_EXE_LINKER_FLAGS}"
  "--launcher=${CMAKE_CXX_COMPILER_LAUNCHER}")

# The API reference: Doxygen on the public headers without a warning, every
# header's comments on its page (tests/docs_doxygen.py; about 15 s of CPU).
if(TARGET doc)
  add_test(NAME docs_doxygen COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs_doxygen.py
    --doxygen ${DOXYGEN_EXECUTABLE} --doxyfile ${PROJECT_BINARY_DIR}/docs/Doxyfile
    --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/docs_doxygen ${COSCAD_DOC_HEADERS})
  set_tests_properties(docs_doxygen PROPERTIES LABELS "docs;long")
endif()
