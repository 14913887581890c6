# COSCAD_ISA: the instruction set the whole build targets.
#   auto      x86-64-v3 when the compiler targets x86-64 and the build machine
#             runs x86-64-v3 code (AVX2, FMA, BMI2: Intel Haswell 2013 and
#             later, AMD Zen and later), else baseline. The default.
#   x86-64-v3 -march=x86-64-v3. The RK45 stage sums then take a fused
#             multiply-add per term (solvers/rk45_integrator.h,
#             multiply_add): the basic RK45 case runs 7 % faster (measured on
#             this project's 2-core Zen 5 machine). The binary needs such a
#             processor.
#   baseline  the compiler's default target (x86-64: SSE2): runs on any x86-64.
# Either way -ffp-contract=off: the compiler never fuses a product and a sum
# on its own (GCC would by default, even in ISO C++ mode, and differently in
# different inlining contexts), so every rounding is the source's, and two
# code paths written to the same operations agree to the bit. A fused
# multiply-add rounds once where a product and a sum round twice, so RK45
# results differ between the two settings in their last bits (criteria by
# ~1e-12 relative), and so may what Eigen computes (its kernels vectorise
# and fuse per instruction set); within one build, runs and thread counts
# agree to the bit. JSON results name the setting (solver.instruction_set).
set(COSCAD_ISA "auto" CACHE STRING "Instruction set: auto, x86-64-v3 or baseline")
set_property(CACHE COSCAD_ISA PROPERTY STRINGS auto x86-64-v3 baseline)

set(_coscad_v3_flags -march=x86-64-v3)
add_compile_options(-ffp-contract=off)
if(COSCAD_ISA STREQUAL "auto")
  set(COSCAD_ISA_RESOLVED baseline)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND NOT CMAKE_CROSSCOMPILING)
    # Built with the flags and run: a processor without these instructions
    # fails the run (illegal instruction) or the feature test.
    set(_probe "${CMAKE_BINARY_DIR}/CMakeFiles/coscad_isa_probe.cc")
    file(WRITE "${_probe}" [=[
int main() {
  __builtin_cpu_init();
  return (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
          __builtin_cpu_supports("bmi2")) ? 0 : 1;
}
]=])
    try_run(_coscad_isa_run _coscad_isa_compiled "${CMAKE_BINARY_DIR}/CMakeFiles/coscad_isa_probe"
      "${_probe}" COMPILE_DEFINITIONS ${_coscad_v3_flags})
    if(_coscad_isa_compiled AND "${_coscad_isa_run}" STREQUAL "0")
      set(COSCAD_ISA_RESOLVED x86-64-v3)
    endif()
  endif()
elseif(COSCAD_ISA STREQUAL "x86-64-v3" OR COSCAD_ISA STREQUAL "baseline")
  set(COSCAD_ISA_RESOLVED ${COSCAD_ISA})
else()
  message(FATAL_ERROR "COSCAD_ISA: expected auto, x86-64-v3 or baseline, got '${COSCAD_ISA}'")
endif()

if(COSCAD_ISA_RESOLVED STREQUAL "x86-64-v3")
  add_compile_options(${_coscad_v3_flags})
endif()
message(STATUS "coscad instruction set: ${COSCAD_ISA_RESOLVED} (COSCAD_ISA=${COSCAD_ISA})")
