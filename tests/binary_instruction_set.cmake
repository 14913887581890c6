# The shipped machine code against the instruction set it claims
# (cmake/instruction_set.cmake). cmake -DOBJDUMP=objdump -DEXPECT=baseline|x86-64-v3
#   -DFILES="bin;libs;module" -DWORK=dir -P binary_instruction_set.cmake
# FILES: what installs and the .deb carry: the coscad binary, the static
# libraries (linked into consumers' programs), the Python module. Their
# code is ours and what the compiler instantiated from headers (Eigen,
# CLI11, nlohmann/json, fmt's and toml++'s inline parts, libstdc++
# templates); libstdc++, libfmt, toml++, SUNDIALS and glibc are shared
# libraries (listed as NEEDED below), not in the files.
# EXPECT=baseline: no instruction beyond x86-64 (SSE2) outside functions
# dispatched at run time (GCC's multiversioning clones, allowed by symbol
# name: foo.avx2.0, foo.arch_x86_64_v3.1, ...): none of
#   AVX, AVX2, FMA, AVX-512: VEX/EVEX-encoded v* mnemonics (vmovsd,
#     vfmadd231sd, ...), ymm/zmm registers, AVX-512 mask instructions;
#   BMI1/BMI2, LZCNT, MOVBE (x86-64-v3's scalar additions);
#   SSE3, SSSE3, SSE4.1, SSE4.2, POPCNT (x86-64-v2).
# EXPECT=x86-64-v3: the same search must find AVX instructions (the
# opt-in build's code uses them), so the search itself is checked.
# objdump is binutils', which g++ depends on.
cmake_minimum_required(VERSION 3.25)
foreach(v OBJDUMP EXPECT FILES WORK)
  if(NOT DEFINED ${v} OR "${${v}}" STREQUAL "")
    message(FATAL_ERROR "binary_instruction_set: -D${v}=... is required")
  endif()
endforeach()
if(NOT EXPECT MATCHES "^(baseline|x86-64-v3)$")
  message(FATAL_ERROR "binary_instruction_set: EXPECT: expected baseline or x86-64-v3, got '${EXPECT}'")
endif()
file(MAKE_DIRECTORY "${WORK}")

# objdump -d --no-show-raw-insn lines: "  4a1b2c:\tvmovsd 0x8(%rax),%xmm0",
# the mnemonic after the tab (an optional {vex}/{evex} pseudo-prefix).
set(_tab "\t")
set(_avx "v[a-z0-9]+|k(mov|and|andn|or|xor|xnor|not|shiftl|shiftr|ortest|test|add|unpck)[bwdq]+")
set(_bmi "andn|bextr|blsi|blsmsk|blsr|bzhi|mulx|pdep|pext|rorx|sarx|shlx|shrx|lzcnt|movbe")
set(_v2 "popcnt|crc32[bwlq]?|round[sp][sd]|pshufb|ptest|pblendvb|pblendw|blendv?p[sd]|dpp[sd]|insertps|extractps")
string(APPEND _v2 "|pinsr[bdq]|pextr[bdq]|pmulld|pmuldq|pmin(sb|sd|uw|ud)|pmax(sb|sd|uw|ud)|pmov[sz]x[bwd][wdq]")
string(APPEND _v2 "|packusdw|pcmpeqq|pcmpgtq|pcmp[ei]str[im]|phminposuw|mpsadbw|movntdqa|pabs[bwd]|palignr")
string(APPEND _v2 "|ph(add|sub)(w|d|sw)|pmaddubsw|pmulhrsw|psign[bwd]|addsubp[sd]|h(add|sub)p[sd]|movddup")
string(APPEND _v2 "|movs[hl]dup|lddqu|fisttp[sl]?")
set(_mnemonic "(${_avx}|${_bmi}|${_v2})")
set(_insn ":${_tab}(\\{[a-z]+\\} )?${_mnemonic}( |$)|%[yz]mm[0-9]")
# Not extensions: the VMX/SVM system instructions spelled with a v.
set(_not_extension ":${_tab}(verr|verw|vm(call|launch|resume|ptrld|ptrst|read|write|xon|xoff|clear|func|run|load|save|mcall))( |$)")
# Multiversioning clones, by symbol name, with the parts GCC splits off
# them (foo.avx2.0.cold).
set(_dispatched "\\.(arch_x86_64_v[234]|avx[0-9a-z_]*|fma|bmi2?)(\\.[0-9]+)?(\\.(cold|part|isra|constprop)(\\.[0-9]+)?)*>:$")
set(_header "^[0-9a-f]+ <[^>]*>:$")

set(_total 0)
set(_report "")
foreach(f IN LISTS FILES)
  if(NOT EXISTS "${f}")
    message(FATAL_ERROR "binary_instruction_set: ${f} does not exist (build it first)")
  endif()
  get_filename_component(_name "${f}" NAME)
  set(_dump "${WORK}/${_name}.dis")
  execute_process(COMMAND ${OBJDUMP} -d --no-show-raw-insn "${f}" OUTPUT_FILE "${_dump}"
    ERROR_VARIABLE _err RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "binary_instruction_set: ${OBJDUMP} -d ${f} failed (${_rc}): ${_err}")
  endif()
  execute_process(COMMAND ${OBJDUMP} -p "${f}" OUTPUT_VARIABLE _headers ERROR_QUIET)
  string(REGEX MATCHALL "NEEDED +[^\n]+" _needed "${_headers}")
  string(REGEX REPLACE "NEEDED +" "" _needed "${_needed}")
  if(_needed STREQUAL "")
    set(_needed "none (an archive)")
  endif()
  # One pass: function headers ("0000000000401000 <name>:") and suspect lines.
  file(STRINGS "${_dump}" _lines REGEX "${_header}|${_insn}")
  list(FILTER _lines EXCLUDE REGEX "${_not_extension}")
  set(_functions ${_lines})
  list(FILTER _functions INCLUDE REGEX "${_header}")
  set(_clones ${_functions})
  list(FILTER _clones INCLUDE REGEX "${_dispatched}")
  set(_hits ${_lines})
  list(FILTER _hits EXCLUDE REGEX "${_header}")
  list(LENGTH _functions _function_count)
  list(LENGTH _clones _clone_count)
  list(LENGTH _hits _hit_count)
  # What the clones hold is allowed: disassemble each alone and count.
  set(_allowed_count 0)
  foreach(c IN LISTS _clones)
    string(REGEX REPLACE "^[0-9a-f]+ <(.*)>:$" "\\1" _symbol "${c}")
    execute_process(COMMAND ${OBJDUMP} -d --no-show-raw-insn "--disassemble=${_symbol}" "${f}"
      OUTPUT_FILE "${_dump}.clone" RESULT_VARIABLE _rc)
    file(STRINGS "${_dump}.clone" _in_clone REGEX "${_insn}")
    list(FILTER _in_clone EXCLUDE REGEX "${_not_extension}")
    list(LENGTH _in_clone _n)
    math(EXPR _allowed_count "${_allowed_count} + ${_n}")
  endforeach()
  math(EXPR _found "${_hit_count} - ${_allowed_count}")
  math(EXPR _total "${_total} + ${_found}")
  # Where: the first functions outside the clones that hold such code.
  set(_examples "")
  if(_found GREATER 0)
    set(_function "")
    set(_allowed FALSE)
    set(_seen "")
    foreach(line IN LISTS _lines)
      if(line MATCHES "^[0-9a-f]+ <([^>]*)>:$")
        set(_function "${CMAKE_MATCH_1}")
        set(_allowed FALSE)
        if(line MATCHES "${_dispatched}")
          set(_allowed TRUE)
        endif()
      elseif(NOT _allowed AND NOT _function IN_LIST _seen)
        list(APPEND _seen "${_function}")
        string(STRIP "${line}" _l)
        string(APPEND _examples "    ${_function}: ${_l}\n")
        list(LENGTH _seen _n)
        if(_n EQUAL 6)
          break()
        endif()
      endif()
    endforeach()
  endif()
  string(APPEND _report "${_name}: ${_function_count} functions, ${_clone_count} dispatched clones; "
    "${_found} instructions beyond x86-64 outside the clones, ${_allowed_count} in them; NEEDED: ${_needed}\n"
    "${_examples}")
  file(REMOVE "${_dump}" "${_dump}.clone")
endforeach()
message(STATUS "binary_instruction_set (EXPECT=${EXPECT}):\n${_report}")
if(EXPECT STREQUAL "baseline" AND _total GREATER 0)
  message(FATAL_ERROR "binary_instruction_set: ${_total} instructions beyond baseline x86-64 outside "
    "run-time dispatched functions: the binaries would stop with an illegal instruction on an "
    "older x86-64 processor (see above; cmake/instruction_set.cmake)")
endif()
if(EXPECT STREQUAL "x86-64-v3" AND _total EQUAL 0)
  message(FATAL_ERROR "binary_instruction_set: an x86-64-v3 build, but no AVX instruction found: "
    "the search is broken or the build is not what it says")
endif()
