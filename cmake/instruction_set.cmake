# COSCAD_ISA: the instruction set the whole build targets.
#   baseline  the default: the compiler's default target (on x86-64, SSE2:
#             any x86-64 processor). What installs and the .deb (amd64)
#             carry; tests/binary_instruction_set.cmake checks the binaries
#             hold no AVX, FMA or BMI instructions.
#   x86-64-v3 an opt-in for one's own machine: -march=x86-64-v3 (AVX2, FMA,
#             BMI2: Intel Haswell 2013 and later, AMD Zen and later). The
#             binaries stop with an illegal instruction on an older
#             processor, so never package them as amd64.
# Why v3 is an opt-in and not chosen at run time (function multiversioning):
# measured (docs/performance.md, "The instruction set"), v3 makes the
# right-hand side no faster and RK4 and RK45 about 3 % faster; RK45's and
# DOP853's stage sums then take one fused multiply-add per term
# (solvers/rk_stage_sums.h, multiply_add), and Eigen's kernels vectorise and
# fuse differently, so their results change in the last bits. A dispatched
# fast path would give different bits on different processors from one
# package for a few per cent; as a build option the bits follow the build,
# which JSON results name (solver.instruction_set).
# Either way -ffp-contract=off on our own targets (not exported: a consumer's
# flags are the consumer's): the compiler never fuses a product and a sum on
# its own (GCC would by default, even in ISO C++ mode, and differently in
# different inlining contexts), so every rounding is the source's, and two
# code paths written to the same operations agree to the bit. Between the two
# settings RK4, CVODE, the model and the closed forms agree to the bit; RK45
# and DOP853 results (and what derives from them) differ in their last bits,
# the eigensolver's modes by about 1e-16 relative.
# `auto`, the default before 0.2.0's portable package, chose v3 when the
# build machine ran it; it is read as baseline, with a warning.
set(COSCAD_ISA "baseline" CACHE STRING "Instruction set: baseline (portable, the default) or x86-64-v3 (opt-in)")
set_property(CACHE COSCAD_ISA PROPERTY STRINGS baseline x86-64-v3)

add_compile_options(-ffp-contract=off)
if(COSCAD_ISA STREQUAL "auto")
  message(WARNING "COSCAD_ISA=auto (the former default) no longer picks the build machine's "
    "instruction set: building for baseline, which runs on any x86-64. Pass "
    "-DCOSCAD_ISA=x86-64-v3 for the opt-in build (cmake/instruction_set.cmake).")
  set(COSCAD_ISA baseline CACHE STRING "Instruction set: baseline (portable, the default) or x86-64-v3 (opt-in)" FORCE)
endif()
set(_coscad_x86_64 FALSE)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(_coscad_x86_64 TRUE)
endif()

# COSCAD_ISA_RESOLVED: the name JSON results give the build's code
# (solver.instruction_set, engine/json_results.cc, from the compiler's
# predefined macros): x86-64, x86-64-v3, or the processor on other targets.
if(COSCAD_ISA STREQUAL "baseline")
  if(_coscad_x86_64)
    set(COSCAD_ISA_RESOLVED x86-64)
  else()
    set(COSCAD_ISA_RESOLVED ${CMAKE_SYSTEM_PROCESSOR})
  endif()
elseif(COSCAD_ISA STREQUAL "x86-64-v3")
  if(NOT _coscad_x86_64)
    message(FATAL_ERROR "COSCAD_ISA: x86-64-v3 needs an x86-64 target, got ${CMAKE_SYSTEM_PROCESSOR}")
  endif()
  set(COSCAD_ISA_RESOLVED x86-64-v3)
  add_compile_options(-march=x86-64-v3)
  if(NOT CMAKE_CROSSCOMPILING)
    # The tests and benchmarks run here: say so now if this processor cannot.
    set(_probe "${CMAKE_BINARY_DIR}/CMakeFiles/coscad_isa_probe.cc")
    file(WRITE "${_probe}" [=[
int main() {
  __builtin_cpu_init();
  return (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
          __builtin_cpu_supports("bmi2")) ? 0 : 1;
}
]=])
    try_run(_coscad_isa_run _coscad_isa_compiled "${CMAKE_BINARY_DIR}/CMakeFiles/coscad_isa_probe"
      "${_probe}")
    if(NOT _coscad_isa_compiled OR NOT "${_coscad_isa_run}" STREQUAL "0")
      message(WARNING "COSCAD_ISA=x86-64-v3, but this machine does not run x86-64-v3 code: "
        "the build's programs (tests, benchmarks) will stop with an illegal instruction here")
    endif()
  endif()
else()
  message(FATAL_ERROR "COSCAD_ISA: expected baseline or x86-64-v3, got '${COSCAD_ISA}'")
endif()
message(STATUS "coscad instruction set: ${COSCAD_ISA_RESOLVED} (COSCAD_ISA=${COSCAD_ISA})")
