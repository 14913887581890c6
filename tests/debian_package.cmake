# The Debian packages (cmake/install.cmake, packaging/debian/): build them
# with CPack and check them as Debian would, then use them unpacked.
#  1. cpack makes coscad, libcoscad-dev and (with the Python module)
#     python3-coscad, named <package>_<version>-<revision>_<arch>.deb, the
#     version being the top entry of packaging/debian/changelog.
#  2. Each holds only its part (the CLI and data; headers, libraries and the
#     CMake package; the module), together exactly what `cmake --install`
#     installs, and its copyright and changelog.Debian.gz (the changelog
#     itself, gzip -9n).
#  3. Control fields: the maintainer, the sections, Depends: the Debian 12
#     libraries the binaries load (dpkg-shlibdeps); for libcoscad-dev exactly
#     the packages holding what coscadConfig.cmake find_dependency()s.
#  4. lintian: no error (E:) on any package; its warnings are printed.
#  5. Unpacked into a scratch root (dpkg-deb -x, no installation): the CLI
#     runs the analytic suite from an unrelated folder with no
#     COSCAD_DATA_DIR; the basic case's criteria equal the build CLI's
#     within 1e-12 relative; the Python module imports and finds its data;
#     examples/downstream builds against the unpacked libcoscad-dev, with no
#     instruction-set flag (-march ...) on its compile line.
# Arguments: BUILD (the build folder), VERSION, WORK, PYTHON (when the module
# is built).
cmake_minimum_required(VERSION 3.25)  # script mode: today's policies (IN_LIST)
get_filename_component(SOURCE "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/elsewhere")

include("${CMAKE_CURRENT_LIST_DIR}/run_from_elsewhere.cmake")

# --- 1. the packages and their names ----------------------------------------
run(dpkg-parsechangelog -l "${SOURCE}/packaging/debian/changelog" -S Version)
string(STRIP "${out}" debian_version)
if(NOT debian_version MATCHES "^${VERSION}-[0-9]")
  message(FATAL_ERROR "packaging/debian/changelog: top entry ${debian_version}, expected ${VERSION}-<revision>")
endif()
run(cpack --config "${BUILD}/CPackConfig.cmake" -G DEB -B "${WORK}/out")
run(dpkg --print-architecture)
string(STRIP "${out}" arch)

set(packages coscad libcoscad-dev)
if(PYTHON)
  list(APPEND packages python3-coscad)
endif()
file(GLOB made RELATIVE "${WORK}/out" "${WORK}/out/*.deb")
set(expected_debs)
foreach(p IN LISTS packages)
  list(APPEND expected_debs "${p}_${debian_version}_${arch}.deb")
  set(deb_${p} "${WORK}/out/${p}_${debian_version}_${arch}.deb")
endforeach()
list(SORT made)
list(SORT expected_debs)
if(NOT made STREQUAL expected_debs)
  message(FATAL_ERROR "cpack made [${made}], expected [${expected_debs}]")
endif()

# --- 2. contents ---------------------------------------------------------------
# contents(PACKAGE VAR): the regular files and links of the package, as
# usr/... paths.
function(contents package var)
  execute_process(COMMAND dpkg-deb -c "${deb_${package}}" OUTPUT_VARIABLE listing RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "dpkg-deb -c ${deb_${package}} failed")
  endif()
  string(REPLACE "\n" ";" lines "${listing}")
  set(files)
  foreach(line IN LISTS lines)
    if(line MATCHES "^[-lh][^ ]* .* \\./(usr/[^ ]+)( -> .*)?$")
      list(APPEND files "${CMAKE_MATCH_1}")
    elseif(line MATCHES "^d")
    elseif(line)
      message(FATAL_ERROR "${package}: unexpected entry ${line}")
    endif()
  endforeach()
  set(${var} "${files}" PARENT_SCOPE)
endfunction()

# expect(PACKAGE FILES REQUIRED... FORBID REGEX...): each REQUIRED path is in
# FILES, no path in FILES matches a REGEX.
function(expect package files)
  cmake_parse_arguments(E "" "" "REQUIRE;FORBID" ${ARGN})
  foreach(f IN LISTS E_REQUIRE)
    if(NOT f IN_LIST files)
      message(FATAL_ERROR "${package} lacks ${f}")
    endif()
  endforeach()
  foreach(f IN LISTS files)
    foreach(re IN LISTS E_FORBID)
      if(f MATCHES "${re}")
        message(FATAL_ERROR "${package} holds ${f}, which belongs to another package (${re})")
      endif()
    endforeach()
  endforeach()
endfunction()

set(all_files)
foreach(p IN LISTS packages)
  contents(${p} files_${p})
  list(APPEND all_files ${files_${p}})
  set(doc usr/share/doc/${p})
  expect(${p} "${files_${p}}" REQUIRE ${doc}/copyright ${doc}/changelog.Debian.gz)
endforeach()
expect(coscad "${files_coscad}"
  REQUIRE usr/bin/coscad usr/share/coscad/validation/table_6_2.toml usr/share/coscad/thesis/table_6_2.csv
          usr/share/coscad/cases/thesis_basic.toml usr/share/coscad/report/figures.toml
          usr/share/coscad/reports/make_figures.py usr/share/man/man1/coscad.1.gz
  FORBID "^usr/include/" "\\.a$" "^usr/lib/cmake/" "^usr/lib/python3")
expect(libcoscad-dev "${files_libcoscad-dev}"
  REQUIRE usr/include/coscad/engine/run.h usr/include/coscad/reference/cam_follower_system.h
          usr/lib/cmake/coscad/coscadConfig.cmake usr/lib/cmake/coscad/coscadConfigVersion.cmake
          usr/lib/cmake/coscad/coscadTargets.cmake
          usr/lib/libcoscad_reference.a usr/lib/libcoscad_solvers.a usr/lib/libcoscad_engine.a
          usr/lib/libcoscad_validation.a usr/lib/libcoscad_reports.a
  FORBID "^usr/bin/" "^usr/share/coscad/" "^usr/lib/python3" "toml_strings\\.h$")
if(PYTHON)
  expect(python3-coscad "${files_python3-coscad}"
    REQUIRE usr/lib/python3/dist-packages/coscad/__init__.py
    FORBID "^usr/bin/" "^usr/include/" "\\.a$" "^usr/lib/cmake/" "^usr/share/coscad/")
  set(module "${files_python3-coscad}")
  list(FILTER module INCLUDE REGEX "^usr/lib/python3/dist-packages/coscad/_coscad\\..*\\.so$")
  if(NOT module)
    message(FATAL_ERROR "python3-coscad lacks the extension module coscad/_coscad*.so: ${files_python3-coscad}")
  endif()
endif()

# Together the packages are the install: an install rule left without a
# component would be missing from every package.
run(${CMAKE_COMMAND} --install "${BUILD}" --prefix "${WORK}/install/usr")
file(GLOB_RECURSE installed LIST_DIRECTORIES false RELATIVE "${WORK}/install" "${WORK}/install/*")
list(SORT installed)
list(SORT all_files)
list(REMOVE_DUPLICATES all_files)
if(NOT installed STREQUAL all_files)
  set(only_installed ${installed})
  list(REMOVE_ITEM only_installed ${all_files})
  set(only_packaged ${all_files})
  list(REMOVE_ITEM only_packaged ${installed})
  message(FATAL_ERROR "the packages differ from cmake --install: installed but in no package "
    "(an install() without COMPONENT?): ${only_installed}; packaged but not installed: ${only_packaged}")
endif()

# --- 3. control fields -------------------------------------------------------
# field(PACKAGE NAME VAR)
function(field package name var)
  run(dpkg-deb -f "${deb_${package}}" ${name})
  string(STRIP "${out}" value)
  set(${var} "${value}" PARENT_SCOPE)
endfunction()

# has_depends(PACKAGE DEPENDS NAMES...): each NAME is a package of DEPENDS.
function(has_depends package depends)
  foreach(name IN LISTS ARGN)
    string(REPLACE "+" "\\+" re "${name}")
    if(NOT depends MATCHES "(^|, )${re}( |,|$)")
      message(FATAL_ERROR "Depends of ${package} lacks ${name}: ${depends}")
    endif()
  endforeach()
endfunction()

set(sections coscad=science libcoscad-dev=libdevel python3-coscad=python)
field(coscad Maintainer maintainer)
foreach(p IN LISTS packages)
  field(${p} Package name)
  field(${p} Version version)
  field(${p} Section section)
  field(${p} Maintainer m)
  field(${p} Description description)
  if(NOT name STREQUAL p OR NOT version STREQUAL debian_version)
    message(FATAL_ERROR "${deb_${p}} says it is ${name} ${version}")
  endif()
  if(NOT "${p}=${section}" IN_LIST sections)
    message(FATAL_ERROR "${p}: Section ${section}, expected one of ${sections}")
  endif()
  if(NOT m STREQUAL maintainer OR m MATCHES "localhost" OR NOT m MATCHES "^[^<>]+ <[^<>@ ]+@[^<>@ ]+>$")
    message(FATAL_ERROR "${p}: Maintainer \"${m}\" (coscad has \"${maintainer}\")")
  endif()
  if(NOT description MATCHES "^cam-follower system dynamics: [^\n]+\n .+\n \\.\n .+")
    message(FATAL_ERROR "${p}: expected a synopsis and a long description, got\n${description}")
  endif()
  # copyright: Debian's machine-readable format; changelog.Debian.gz: the
  # changelog, compressed.
  file(MAKE_DIRECTORY "${WORK}/single/${p}")
  run(dpkg-deb -x "${deb_${p}}" "${WORK}/single/${p}")
  file(STRINGS "${WORK}/single/${p}/usr/share/doc/${p}/copyright" first LIMIT_COUNT 1)
  if(NOT first STREQUAL "Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/")
    message(FATAL_ERROR "${p}: copyright is not in the machine-readable format: ${first}")
  endif()
  run(gzip -dc "${WORK}/single/${p}/usr/share/doc/${p}/changelog.Debian.gz")
  file(READ "${SOURCE}/packaging/debian/changelog" changelog)
  if(NOT out STREQUAL changelog)
    message(FATAL_ERROR "${p}: changelog.Debian.gz is not packaging/debian/changelog")
  endif()
endforeach()
message(STATUS "Maintainer: ${maintainer}")

field(coscad Depends depends)
has_depends(coscad "${depends}" libc6 libstdc++6 libsundials-cvode6 libfmt9 libtomlplusplus3)
message(STATUS "coscad Depends: ${depends}")
field(coscad Recommends recommends)
has_depends(coscad "${recommends}" python3-matplotlib)
if(PYTHON)
  field(python3-coscad Depends depends)
  has_depends(python3-coscad "${depends}" python3 python3-numpy coscad libc6 libstdc++6)
  if(NOT depends MATCHES "python3 \\(>= 3\\.[0-9]+~\\), python3 \\(<< 3\\.[0-9]+\\)")
    message(FATAL_ERROR "python3-coscad: Depends lacks the Python version range: ${depends}")
  endif()
  if(NOT depends MATCHES "coscad \\(= ${debian_version}\\)")
    message(FATAL_ERROR "python3-coscad: Depends lacks coscad (= ${debian_version}), its data: ${depends}")
  endif()
  message(STATUS "python3-coscad Depends: ${depends}")
endif()

# libcoscad-dev: Depends names exactly the Debian packages that hold the
# CMake packages coscadConfig.cmake find_dependency()s. A project records
# them (a CMakeFindDependencyMacro of its own, first on the module path,
# finds each and notes a file of it: its config file, or for MPI, found by
# CMake's FindMPI, mpi.h) and dpkg -S names the package of each file.
# Threads (FindThreads) is the C library's, which needs no Depends.
file(MAKE_DIRECTORY "${WORK}/root" "${WORK}/deps/record")
run(dpkg-deb -x "${deb_libcoscad-dev}" "${WORK}/root")
file(WRITE "${WORK}/deps/record/CMakeFindDependencyMacro.cmake" [=[
macro(find_dependency dep)
  find_package(${ARGV} REQUIRED)
  # Only coscad's own: a dependency's config file (SUNDIALS's finds OpenMP)
  # answers for its own Depends.
  if(NOT CMAKE_CURRENT_LIST_FILE MATCHES "/coscadConfig\\.cmake$")
  elseif("${dep}" STREQUAL "MPI")
    set_property(GLOBAL APPEND PROPERTY coscad_dependencies "MPI=${MPI_CXX_HEADER_DIR}/mpi.h")
  else()
    file(GLOB _file "${${dep}_DIR}/*[Cc]onfig.cmake")
    list(FILTER _file EXCLUDE REGEX "[Vv]ersion\\.cmake$")
    if(_file)
      list(GET _file 0 _file)
    endif()
    set_property(GLOBAL APPEND PROPERTY coscad_dependencies "${dep}=${_file}")
  endif()
endmacro()
]=])
file(WRITE "${WORK}/deps/CMakeLists.txt" [=[
cmake_minimum_required(VERSION 3.25)
project(record_dependencies LANGUAGES CXX)
list(PREPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/record)
find_package(coscad CONFIG REQUIRED)
get_property(deps GLOBAL PROPERTY coscad_dependencies)
file(WRITE ${CMAKE_BINARY_DIR}/dependencies.txt "${deps}")
]=])
run(${CMAKE_COMMAND} -S "${WORK}/deps" -B "${WORK}/deps/build" -G Ninja "-DCMAKE_PREFIX_PATH=${WORK}/root/usr")
file(READ "${WORK}/deps/build/dependencies.txt" recorded)
set(needed)
foreach(entry IN LISTS recorded)
  string(REGEX MATCH "^([^=]+)=(.*)$" _ "${entry}")
  set(dep "${CMAKE_MATCH_1}")
  set(config "${CMAKE_MATCH_2}")
  if(dep STREQUAL "Threads")
    continue()
  endif()
  if(NOT config OR NOT EXISTS "${config}")
    message(FATAL_ERROR "coscadConfig.cmake finds ${dep}: no file of it to ask dpkg about (${entry})")
  endif()
  file(REAL_PATH "${config}" config)
  run(dpkg -S "${config}")
  string(REGEX MATCH "^[^:]+" owner "${out}")
  list(APPEND needed "${owner}")
endforeach()
field(libcoscad-dev Depends depends)
string(REGEX REPLACE " \\([^)]*\\)" "" names "${depends}")
string(REPLACE ", " ";" names "${names}")
list(SORT names)
list(SORT needed)
list(REMOVE_DUPLICATES needed)
if(NOT names STREQUAL needed)
  message(FATAL_ERROR "libcoscad-dev: Depends ${depends}; coscadConfig.cmake needs [${needed}] (${recorded})")
endif()
message(STATUS "libcoscad-dev Depends: ${depends}")

# --- 4. lintian ------------------------------------------------------------
find_program(LINTIAN lintian)
if(LINTIAN)
  set(debs)
  foreach(p IN LISTS packages)
    list(APPEND debs "${deb_${p}}")
  endforeach()
  # One run for the three (lintian's start-up is most of its time); it
  # exits non-zero on an error tag, and on a failure of its own.
  execute_process(COMMAND "${LINTIAN}" --tag-display-limit 0 ${debs}
    OUTPUT_VARIABLE report ERROR_VARIABLE report_err RESULT_VARIABLE rc)
  if(report MATCHES "(^|\n)E: ")
    message(FATAL_ERROR "lintian reports errors:\n${report}")
  endif()
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "lintian failed (${rc}) without an error tag:\n${report}${report_err}")
  endif()
  string(STRIP "${report}" report)
  string(REPLACE ";" ", " names "${packages}")
  if(report)
    message(STATUS "lintian: no errors on ${names}; its other findings:\n${report}")
  else()
    message(STATUS "lintian: nothing to report on ${names}")
  endif()
else()
  message(STATUS "lintian not found: the packages' lintian check is SKIPPED (scripts/install-deps installs it)")
endif()

# --- 5. unpacked -----------------------------------------------------------
foreach(p IN LISTS packages)
  run(dpkg-deb -x "${deb_${p}}" "${WORK}/root")
endforeach()
set(ENV{COSCAD_DATA_DIR} "")
run("${WORK}/root/usr/bin/coscad" validate --suite analytic)
if(NOT out MATCHES "\n[0-9]+ passed, 0 failed")
  message(FATAL_ERROR "unpacked coscad validate --suite analytic:\n${out}")
endif()

# The manual page names every verb `coscad --help` lists.
run("${WORK}/root/usr/bin/coscad" --help)
string(REGEX REPLACE ".*\nSUBCOMMANDS:\n" "" verbs "${out}")
string(REGEX MATCHALL "(^|\n)  [a-z][-a-z]*" verbs "${verbs}")
run(gzip -dc "${WORK}/root/usr/share/man/man1/coscad.1.gz")
set(page "${out}")
list(LENGTH verbs n)
if(n LESS 5)
  message(FATAL_ERROR "coscad --help: expected its SUBCOMMANDS, read [${verbs}]")
endif()
foreach(verb IN LISTS verbs)
  string(STRIP "${verb}" verb)
  string(REPLACE "-" "\\\\-" man_verb "${verb}")
  if(NOT page MATCHES "\n\\.TP\n\\.B ${man_verb}\n")
    message(FATAL_ERROR "packaging/debian/coscad.1 does not describe the verb ${verb} (coscad --help lists it)")
  endif()
endforeach()
message(STATUS "manual page: all ${n} verbs of coscad --help")

# The basic case (the thesis's basic data, data/cases/thesis_basic.toml)
# from the package and from the build: every criterion the same within
# 1e-12 relative (the same code, stripped; the same case file, copied).
run("${WORK}/root/usr/bin/coscad" simulate "${WORK}/root/usr/share/coscad/cases/thesis_basic.toml"
  --no-timing --json "${WORK}/package.json")
run("${BUILD}/bin/coscad" simulate "${SOURCE}/data/cases/thesis_basic.toml" --no-timing --json "${WORK}/build.json")
run(python3 -c [=[
import json, math, sys
RTOL = 1e-12  # issue 23: the package gives the build's criteria to 1e-12 relative
package = json.load(open(sys.argv[1]))["criteria"]
build = json.load(open(sys.argv[2]))["criteria"]
compared = 0
def walk(a, b, path):
    global compared
    if isinstance(b, dict):
        if not isinstance(a, dict) or sorted(a) != sorted(b):
            sys.exit(f"criteria{path}: keys {sorted(a) if isinstance(a, dict) else a} from the package, {sorted(b)} from the build")
        for k in b:
            walk(a[k], b[k], f"{path}.{k}")
    elif isinstance(b, list):
        if not isinstance(a, list) or len(a) != len(b):
            sys.exit(f"criteria{path}: {a} from the package, {b} from the build")
        for i, (x, y) in enumerate(zip(a, b)):
            walk(x, y, f"{path}[{i}]")
    elif isinstance(b, float) and isinstance(a, (int, float)) and not isinstance(a, bool):
        if not (abs(a - b) <= RTOL * abs(b) or (math.isnan(a) and math.isnan(b))):
            sys.exit(f"criteria{path}: {a!r} from the package, {b!r} from the build")
        compared += 1
    elif a != b:
        sys.exit(f"criteria{path}: {a!r} from the package, {b!r} from the build")
    else:
        compared += 1
walk(package, build, "")
if compared < 10:
    sys.exit(f"only {compared} criteria compared: {build}")
print(f"{compared} criteria of the basic case equal within {RTOL:g} relative")
]=] "${WORK}/package.json" "${WORK}/build.json")
message(STATUS "${out}")

expect_python_package("${WORK}/root/usr/lib/python3/dist-packages" "${WORK}/root/usr/share/coscad")

# examples/downstream against the unpacked libcoscad-dev: it builds and
# runs, and nothing of the package puts an instruction-set flag on its
# compile line (a program built from the package runs where the package
# does). Last, so that the checks above hold even while this one fails.
run(${CMAKE_COMMAND} -S "${SOURCE}/examples/downstream" -B "${WORK}/example" -G Ninja
  -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${WORK}/root/usr" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)
run(${CMAKE_COMMAND} --build "${WORK}/example")
run("${WORK}/example/basic_rk45")
file(READ "${WORK}/example/compile_commands.json" commands)
string(REGEX MATCHALL "\"command\": \"[^\"]*" lines "${commands}")
if(NOT lines)
  message(FATAL_ERROR "examples/downstream: no compile command in ${WORK}/example/compile_commands.json")
endif()
foreach(line IN LISTS lines)
  if(line MATCHES " (-march=[^ ]*|-mtune=[^ ]*|-mavx[^ ]*|-mfma|-mbmi[^ ]*)")
    message(FATAL_ERROR "examples/downstream built against libcoscad-dev has ${CMAKE_MATCH_1} on its compile line:\n${line}")
  endif()
endforeach()
message(STATUS "examples/downstream: built and ran against the unpacked libcoscad-dev, no -march")
