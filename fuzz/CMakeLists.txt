# fuzz/: libFuzzer targets for the case-file reader and the inspection CSV
# reader, their seed corpora, and replay tests for the
# inputs that once crashed them (fuzz/regressions/<target>/). See README.md
# beside this file for the configure command.
#
# Two parts:
# - always: coscad_fuzz_replay, a plain program (no libFuzzer) that runs the
#   seed corpus and the regressions through the same entry points; tests
#   fuzz_replay_<target>, label "regression". Works with GCC or Clang.
# - with COSCAD_FUZZ=ON (Clang only): the libFuzzer programs fuzz_case_file
#   and fuzz_inspection_file; tests fuzz_<target> (a bounded fuzzing run,
#   label "fuzz") and fuzz_<target>_regressions (the libFuzzer program
#   replaying fuzz/regressions/<target>/ without fuzzing, labels "fuzz" and
#   "regression").
#
# The project's libraries must be instrumented too (coverage for libFuzzer,
# ASan and UBSan for findings): configure the whole tree with
# CMAKE_CXX_FLAGS="-fsanitize=address,undefined,fuzzer-no-link
# -fno-sanitize-recover=undefined". This file does not change the flags of
# targets it does not own.

set(COSCAD_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})
get_filename_component(COSCAD_FUZZ_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
set(COSCAD_FUZZ_TARGETS case_file inspection_file)

# ---- Replay program: every configuration --------------------------------
add_executable(coscad_fuzz_replay regression_test.cc fuzz_case_file.cc fuzz_inspection_file.cc)
target_compile_definitions(coscad_fuzz_replay PRIVATE COSCAD_FUZZ_REPLAY)
target_include_directories(coscad_fuzz_replay PRIVATE ${COSCAD_FUZZ_ROOT})
target_link_libraries(coscad_fuzz_replay PRIVATE coscad_engine)
target_compile_features(coscad_fuzz_replay PRIVATE cxx_std_20)

# Sanitizer runtime options for every test below (harmless without them).
set(COSCAD_FUZZ_TEST_ENV
  "ASAN_OPTIONS=abort_on_error=0:detect_leaks=1"
  "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")

foreach(t IN LISTS COSCAD_FUZZ_TARGETS)
  add_test(NAME fuzz_replay_${t}
    COMMAND coscad_fuzz_replay ${t} ${COSCAD_FUZZ_DIR}/corpus/${t} ${COSCAD_FUZZ_DIR}/regressions/${t})
  set_tests_properties(fuzz_replay_${t} PROPERTIES
    LABELS "regression" TIMEOUT 300 ENVIRONMENT "${COSCAD_FUZZ_TEST_ENV}")
endforeach()

if(NOT COSCAD_FUZZ)
  return()
endif()

# ---- libFuzzer programs: COSCAD_FUZZ=ON, Clang --------------------------
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "COSCAD_FUZZ=ON needs Clang with libFuzzer (Debian: clang-14 and "
                      "libclang-rt-14-dev); configure with CXX=clang++-14, see fuzz/README.md. "
                      "The compiler is ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}.")
endif()
if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link|-fsanitize=[^ ]*fuzzer")
  message(WARNING "COSCAD_FUZZ=ON but CMAKE_CXX_FLAGS has no -fsanitize=...,fuzzer-no-link: "
                  "the project's libraries are not instrumented, so libFuzzer sees no coverage "
                  "inside them and ASan/UBSan check only the fuzz programs. Configure with "
                  "-DCMAKE_CXX_FLAGS=\"-fsanitize=address,undefined,fuzzer-no-link "
                  "-fno-sanitize-recover=undefined\" (fuzz/README.md).")
endif()

# Debian's toml++ is a GCC-built shared library (TOML_HEADER_ONLY=0), which
# libFuzzer cannot see into and ASan does not check. With this option on,
# the case fuzzer compiles its own copy of engine/case_file.cc with toml++
# in header-only mode, so the TOML parser is instrumented as well; the copy
# in the fuzz program is linked before coscad_engine, whose case_file.o is
# then never pulled from the archive.
option(COSCAD_FUZZ_TOML_HEADER_ONLY "Fuzz toml++ compiled from its headers (instrumented)" ON)
# toml++ 3.3.0 (Debian 12) has known bugs that every run hits in seconds
# (README.md, Findings). OFF: its header-only copy is compiled as Debian
# compiles the library (assertions off, no __builtin_assume; see
# toml_fuzz_config.h) and UBSan skips its known __builtin_unreachable
# (toml_ubsan_ignorelist.txt), so fuzzing reaches coscad's own code. ON:
# toml++'s assertions and all UBSan checks are live, to fuzz toml++ itself.
option(COSCAD_FUZZ_TOML_STRICT "Keep toml++'s assertions and UBSan checks (stops on its known bugs)" OFF)

# Sanitizer reports name functions and lines only with llvm-symbolizer; the
# runtime looks for it beside its own Clang (llvm-N package), so point it at
# whichever one is installed.
get_filename_component(_clang_real ${CMAKE_CXX_COMPILER} REALPATH)
get_filename_component(_clang_bin ${_clang_real} DIRECTORY)
string(REGEX MATCH "^[0-9]+" _clang_major "${CMAKE_CXX_COMPILER_VERSION}")
find_program(COSCAD_FUZZ_SYMBOLIZER NAMES llvm-symbolizer llvm-symbolizer-${_clang_major}
  HINTS ${_clang_bin})
if(COSCAD_FUZZ_SYMBOLIZER)
  list(APPEND COSCAD_FUZZ_TEST_ENV "ASAN_SYMBOLIZER_PATH=${COSCAD_FUZZ_SYMBOLIZER}"
       "UBSAN_SYMBOLIZER_PATH=${COSCAD_FUZZ_SYMBOLIZER}")
  foreach(t IN LISTS COSCAD_FUZZ_TARGETS)
    set_tests_properties(fuzz_replay_${t} PROPERTIES ENVIRONMENT "${COSCAD_FUZZ_TEST_ENV}")
  endforeach()
else()
  message(STATUS "fuzz: no llvm-symbolizer found; sanitizer reports will show addresses only")
endif()

set(COSCAD_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer)

foreach(t IN LISTS COSCAD_FUZZ_TARGETS)
  add_executable(fuzz_${t} fuzz_${t}.cc)
  target_include_directories(fuzz_${t} PRIVATE ${COSCAD_FUZZ_ROOT})
  target_compile_options(fuzz_${t} PRIVATE ${COSCAD_FUZZ_FLAGS})
  target_link_options(fuzz_${t} PRIVATE ${COSCAD_FUZZ_FLAGS})
  target_link_libraries(fuzz_${t} PRIVATE coscad_engine coscad_reference)
  target_compile_features(fuzz_${t} PRIVATE cxx_std_20)
endforeach()

if(COSCAD_FUZZ_TOML_HEADER_ONLY)
  find_path(COSCAD_FUZZ_TOML_INCLUDE_DIR toml++/toml.h REQUIRED)
  target_sources(fuzz_case_file PRIVATE ${COSCAD_FUZZ_ROOT}/engine/case_file.cc)
  target_compile_definitions(fuzz_case_file PRIVATE TOML_HEADER_ONLY=1)
  # Source properties are per directory: this touches only the copy
  # compiled here, not coscad_engine's.
  set(_toml_options -include ${COSCAD_FUZZ_DIR}/toml_fuzz_config.h)
  if(COSCAD_FUZZ_TOML_STRICT)
    target_compile_definitions(fuzz_case_file PRIVATE COSCAD_FUZZ_TOML_ASSERTS)
  else()
    list(APPEND _toml_options -fsanitize-ignorelist=${COSCAD_FUZZ_DIR}/toml_ubsan_ignorelist.txt)
  endif()
  set_source_files_properties(${COSCAD_FUZZ_ROOT}/engine/case_file.cc PROPERTIES
    COMPILE_OPTIONS "${_toml_options}"
    OBJECT_DEPENDS "${COSCAD_FUZZ_DIR}/toml_fuzz_config.h;${COSCAD_FUZZ_DIR}/toml_ubsan_ignorelist.txt")
  target_include_directories(fuzz_case_file PRIVATE ${COSCAD_FUZZ_TOML_INCLUDE_DIR})
endif()

# Bounded fuzzing run: libFuzzer writes new inputs only to the first corpus
# folder, a fresh one under the build tree; the seed corpus in the repo is
# read, never written. A crash fails the test and leaves the input in
# <build>/fuzz/<target>/artifacts/.
set(COSCAD_FUZZ_SECONDS 30 CACHE STRING "Duration of each bounded fuzzing test, seconds")
foreach(t IN LISTS COSCAD_FUZZ_TARGETS)
  add_test(NAME fuzz_${t}
    COMMAND ${CMAKE_COMMAND}
      -DMODE=fuzz
      -DFUZZER=$<TARGET_FILE:fuzz_${t}>
      -DTARGET=${t}
      -DCORPUS=${COSCAD_FUZZ_DIR}/corpus/${t}
      -DDICT=${COSCAD_FUZZ_DIR}/${t}.dict
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${t}
      -DSECONDS=${COSCAD_FUZZ_SECONDS}
      -P ${COSCAD_FUZZ_DIR}/run_fuzzer.cmake)
  math(EXPR _timeout "${COSCAD_FUZZ_SECONDS} + 120")
  set_tests_properties(fuzz_${t} PROPERTIES
    LABELS "fuzz" TIMEOUT ${_timeout} ENVIRONMENT "${COSCAD_FUZZ_TEST_ENV}")

  add_test(NAME fuzz_${t}_regressions
    COMMAND ${CMAKE_COMMAND}
      -DMODE=replay
      -DFUZZER=$<TARGET_FILE:fuzz_${t}>
      -DTARGET=${t}
      -DREGRESSIONS=${COSCAD_FUZZ_DIR}/regressions/${t}
      -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${t}_regressions
      -P ${COSCAD_FUZZ_DIR}/run_fuzzer.cmake)
  set_tests_properties(fuzz_${t}_regressions PROPERTIES
    LABELS "fuzz;regression" TIMEOUT 300 ENVIRONMENT "${COSCAD_FUZZ_TEST_ENV}")
endforeach()
