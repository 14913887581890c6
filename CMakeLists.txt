cmake_minimum_required(VERSION 3.25)
# The version, in this one place: the CLI, the JSON-writing verbs, the CMake
# package (coscadConfigVersion.cmake), the .deb and the Python module take it.
project(coscad VERSION 0.2.0 LANGUAGES CXX)

# coscad: reference implementation of the COSCAD cam-follower dynamics model.
# One library target per folder (house style); the CLI lands at build/bin.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
include(GNUInstallDirs)
# The static libraries also go into the Python module (a shared object).
# -fno-semantic-interposition keeps GCC inlining across functions as it does
# for an executable (-fPIE), so the CLI's code is what it was.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-fno-semantic-interposition)
endif()

option(COSCAD_BUILD_TESTS "Build the Catch2 test suite" ON)
option(COSCAD_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(COSCAD_WITH_MPI "Distribute Monte Carlo realisations over MPI ranks (OpenMPI)" OFF)
option(COSCAD_FUZZ "Build the libFuzzer targets of fuzz/ (Clang; fuzz/README.md)" OFF)
option(COSCAD_BUILD_PYTHON "Build the Python module (python/) when Python 3 and pybind11 are found" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(SUNDIALS 6 REQUIRED COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)

add_compile_options(-Wall -Wextra -Wpedantic)
include(cmake/instruction_set.cmake)
# GCC 12 reports false -Wrestrict positives inside libstdc++ string
# concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()

# reference/: the model (Eigen only).
add_library(coscad_reference
  reference/input_error.cc
  reference/motion/registry.cc
  reference/motion/parabolic.cc
  reference/motion/simple_harmonic.cc
  reference/motion/cycloidal.cc
  reference/motion/piecewise_harmonic.cc
  reference/motion/modified_trapezoidal.cc
  reference/motion/modified_sine.cc
  reference/motion/polynomial.cc
  reference/cam_program.cc
  reference/lift.cc
  reference/parameters.cc
  reference/kinematics.cc
  reference/cam_geometry.cc
  reference/contact.cc
  reference/return_spring.cc
  reference/cam_follower_system.cc
  reference/reduced_follower_system.cc
  reference/criteria.cc
  reference/theoretical_characteristics.cc
  reference/modal_analysis.cc
  reference/random_normal.cc
  reference/banded_ldlt.cc
  reference/smoothing_spline.cc
  reference/periodic_smoothing_spline.cc
  reference/rest_smoothing_spline.cc
  reference/lift_table.cc
  reference/table_breaks.cc
  reference/lift_error.cc
  reference/inspection_like_error.cc
  reference/rigid_kinematics.cc
)
# Installed headers keep their folder: #include "engine/run.h" from
# PREFIX/include/coscad; PREFIX/include serves <coscad/coscad.h>, which the
# source tree's root serves in the build tree.
set(COSCAD_INCLUDES $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/coscad> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(coscad_reference PUBLIC ${COSCAD_INCLUDES})
target_link_libraries(coscad_reference PUBLIC Eigen3::Eigen)

# solvers/: integrators over the system interface (RK4 and RK45 are header
# templates; CVODE is compiled here so SUNDIALS headers stay in one file).
add_library(coscad_solvers solvers/cvode_integrator.cc)
target_include_directories(coscad_solvers PUBLIC ${COSCAD_INCLUDES})
target_link_libraries(coscad_solvers PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial
  SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)

# engine/: cases (keys, TOML files), running a case, JSON and CSV views.
add_library(coscad_engine
  engine/case_keys.cc
  engine/case_values.cc
  engine/case_file.cc
  engine/case_tree.cc
  engine/setup.cc
  engine/run.cc
  engine/flights.cc
  engine/json_results.cc
  engine/output_file.cc
  engine/trace_csv.cc
  engine/csv_file.cc
  engine/inspection_file.cc
  engine/lift_table_file.cc
  engine/lift_error_csv.cc
  engine/montecarlo.cc
  engine/jump_speed.cc
  engine/distributed.cc
  engine/process_memory.cc
  engine/sweep.cc
  engine/sensitivity.cc
  engine/design.cc
  engine/morris.cc
  engine/resources.cc
  engine/api.cc
)
find_package(Threads REQUIRED)
target_compile_definitions(coscad_engine PRIVATE COSCAD_INSTRUCTION_SET="${COSCAD_ISA_RESOLVED}"
  COSCAD_VERSION_STRING="${PROJECT_VERSION}"
  COSCAD_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  COSCAD_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/coscad")
target_link_libraries(coscad_engine
  PUBLIC coscad_reference coscad_solvers nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE tomlplusplus::tomlplusplus ${CMAKE_DL_LIBS})
if(COSCAD_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(coscad_engine PUBLIC MPI::MPI_CXX)
  target_compile_definitions(coscad_engine PUBLIC COSCAD_WITH_MPI)
endif()

# validation/: checks as data (data/validation), run through the engine.
add_library(coscad_validation
  validation/check.cc
  validation/table_suite.cc
  validation/joint_suite.cc
  validation/inspection_estimate.cc
  validation/inspection_family.cc
  validation/studies.cc
  validation/benchmark_compare.cc
  validation/precision_study.cc
  validation/liftoff_study.cc
  validation/table_rounding_study.cc
  validation/manufactured_solution.cc
  validation/closed_forms.cc
  validation/summary.cc
)
target_link_libraries(coscad_validation PUBLIC coscad_engine PRIVATE tomlplusplus::tomlplusplus)

# reports/: turns results into tables, figures and pages (Markdown, HTML,
# CSV, SVG); reads results, never calls the model.
add_library(coscad_reports
  reports/report.cc
  reports/profile_writer.cc
  reports/run_plots.cc
  reports/figure_files.cc
  reports/figures_script.cc
  reports/benchmark_tables.cc
  reports/tornado_chart.cc
)
target_link_libraries(coscad_reports PUBLIC coscad_validation)

add_executable(coscad cli/main.cc cli/commands.cc cli/validate_command.cc cli/report_figures.cc
  cli/sensitivity_command.cc)
target_link_libraries(coscad PRIVATE coscad_engine coscad_validation coscad_reports
  CLI11::CLI11 fmt::fmt tomlplusplus::tomlplusplus)
target_compile_definitions(coscad PRIVATE COSCAD_VERSION="${PROJECT_VERSION}"
  COSCAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# `coscad --version` names the commit: a header written at every build
# (rewritten only when the commit changes, so it never goes stale and an
# unchanged tree recompiles nothing); COSCAD_COMMIT overrides git (a tarball
# has no .git: "unknown").
set(COSCAD_COMMIT "" CACHE STRING "source commit for coscad --version (empty: git describe of the source tree)")
set(_coscad_commit_header ${PROJECT_BINARY_DIR}/generated/cli/commit.h)
add_custom_target(coscad_commit_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${_coscad_commit_header}
    -DCOMMIT=${COSCAD_COMMIT} -P ${PROJECT_SOURCE_DIR}/cmake/commit_header.cmake
  BYPRODUCTS ${_coscad_commit_header}
  VERBATIM)
add_dependencies(coscad coscad_commit_header)
target_include_directories(coscad PRIVATE ${PROJECT_BINARY_DIR}/generated)

if(COSCAD_BUILD_PYTHON)
  add_subdirectory(python)
endif()
include(cmake/install.cmake)
include(cmake/api_reference.cmake)  # the `doc` target (Doxygen)

if(COSCAD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(COSCAD_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
# fuzz/: always the replay of the seed corpus and of the inputs that once
# crashed the readers (label regression); with COSCAD_FUZZ (Clang) also the
# libFuzzer programs (label fuzz).
if(COSCAD_BUILD_TESTS OR COSCAD_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
