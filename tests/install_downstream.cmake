# The library as another project meets it: install this build into a fresh
# prefix, build examples/downstream against it with find_package(coscad),
# run it, and compare its preload and rise maximum contact force with the
# installed CLI's JSON for the same run (RK45, one cycle): the same numbers
# to the bit. The installed CLI is also run from an unrelated folder with no
# COSCAD_DATA_DIR, so it must find its data under its own prefix.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/elsewhere")
set(prefix "${WORK}/prefix")

include("${CMAKE_CURRENT_LIST_DIR}/run_from_elsewhere.cmake")

run(${CMAKE_COMMAND} --install "${BUILD}" --prefix "${prefix}")
foreach(f bin/coscad include/coscad/engine/run.h include/coscad/reference/cam_follower_system.h
          lib/cmake/coscad/coscadConfig.cmake lib/cmake/coscad/coscadConfigVersion.cmake
          share/coscad/validation/table_6_2.toml share/coscad/thesis/table_6_2.csv
          share/coscad/benchmark/README.md share/coscad/report/figures.toml share/coscad/reports/make_figures.py
          share/man/man1/coscad.1.gz share/doc/coscad/copyright share/doc/coscad/changelog.Debian.gz
          share/doc/libcoscad-dev/copyright)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "install: ${prefix}/${f} is missing")
  endif()
endforeach()
if(EXISTS "${prefix}/include/coscad/validation/toml_strings.h")
  message(FATAL_ERROR "install: the toml++ helper header must stay private")
endif()

run(${CMAKE_COMMAND} -S "${SOURCE}/examples/downstream" -B "${WORK}/example" -G Ninja
  -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}")
run(${CMAKE_COMMAND} --build "${WORK}/example")
# The package passes no instruction-set or floating-point flags to its
# users (cmake/install.cmake): none on the example's compile lines.
file(READ "${WORK}/example/build.ninja" ninja)
if(ninja MATCHES "(-march=[^ ]*|-mfma|-mavx[^ ]*|-ffp-contract=[^ ]*|-ffast-math)")
  message(FATAL_ERROR "install: the CMake package put ${CMAKE_MATCH_1} on a consumer's compile line")
endif()
run("${WORK}/example/basic_rk45")
set(example "${out}")

set(ENV{COSCAD_DATA_DIR} "")
run("${prefix}/bin/coscad" simulate --set solver.method=rk45 --set cycles=1 --no-timing --json "${WORK}/cli.json")
run("${prefix}/bin/coscad" validate --suite analytic)
if(NOT out MATCHES "\n[0-9]+ passed, 0 failed")
  message(FATAL_ERROR "installed coscad validate --suite analytic:\n${out}")
endif()

# The comparison parses both numbers (shortest round-trip text in the
# example, JSON in the CLI's output) and asks for equality.
file(WRITE "${WORK}/example.txt" "${example}")
run(python3 -c [=[
import json, sys
cli = json.load(open(sys.argv[1]))
got = dict(line.split() for line in open(sys.argv[2]) if line.strip())
want = {"preload_N": cli["derived"]["preload_N"],
        "contact_force_N.rise_max": cli["criteria"]["contact_force_N"]["rise_max"]}
for name, value in want.items():
    if float(got[name]) != value:
        sys.exit(f"{name}: example printed {got[name]}, the CLI wrote {value!r}")
print("same numbers:", got)
]=] "${WORK}/cli.json" "${WORK}/example.txt")
message(STATUS "${out}")
expect_python_package("${prefix}/lib/python3/dist-packages" "${prefix}/share/coscad")
