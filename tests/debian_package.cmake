# The Debian package: build it with CPack, check its name and Depends
# (Debian 12 package names of the libraries the binaries load), unpack it
# into a temporary root with dpkg-deb -x (no installation) and run the
# unpacked coscad validate --suite analytic from an unrelated folder with no
# COSCAD_DATA_DIR: it must find its data under its own prefix.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/elsewhere")

include("${CMAKE_CURRENT_LIST_DIR}/run_from_elsewhere.cmake")

run(cpack --config "${BUILD}/CPackConfig.cmake" -G DEB -B "${WORK}/out")
run(dpkg --print-architecture)
string(STRIP "${out}" arch)
set(deb "${WORK}/out/coscad_${VERSION}_${arch}.deb")
if(NOT EXISTS "${deb}")
  file(GLOB made "${WORK}/out/*.deb")
  message(FATAL_ERROR "expected ${deb}, cpack made: ${made}")
endif()
run(dpkg-deb -f "${deb}" Depends)
set(depends "${out}")
foreach(p libc6 libstdc\\+\\+6 libsundials-cvode6 libfmt9 libtomlplusplus3)
  if(NOT depends MATCHES "(^|, )${p}( |,|$)")
    message(FATAL_ERROR "Depends of ${deb} lacks ${p}: ${depends}")
  endif()
endforeach()
run(dpkg-deb -x "${deb}" "${WORK}/root")
set(ENV{COSCAD_DATA_DIR} "")
run("${WORK}/root/usr/bin/coscad" validate --suite analytic)
if(NOT out MATCHES "\n[0-9]+ passed, 0 failed")
  message(FATAL_ERROR "unpacked coscad validate --suite analytic:\n${out}")
endif()
expect_python_package("${WORK}/root/usr/lib/python3/dist-packages" "${WORK}/root/usr/share/coscad")
message(STATUS "Depends: ${depends}")
