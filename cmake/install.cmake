# Install rules and the CMake package (find_package(coscad 0.2 CONFIG)), each
# rule in the component of the Debian package that ships it:
#   cli     (coscad)         PREFIX/bin/coscad, the command line, and its
#                            manual page (PREFIX/share/man/man1/coscad.1.gz)
#                            PREFIX/share/coscad/, the data the CLI reads
#                            (validation specs, thesis tables, benchmark kit,
#                            cases, figure list) and reports/make_figures.py
#   dev     (libcoscad-dev)  PREFIX/include/coscad/<folder>/, the public
#                            headers of the libraries
#                            PREFIX/lib/libcoscad_*.a, the libraries, as
#                            coscad::reference, coscad::solvers,
#                            coscad::engine, coscad::validation, coscad::reports
#                            PREFIX/lib/cmake/coscad/, the package files
#   python  (python3-coscad) PREFIX/lib/python3/dist-packages/coscad
#                            (python/CMakeLists.txt)
# and in each, PREFIX/share/doc/<package>/ copyright and changelog.Debian.gz.
# The installed CLI finds share/coscad relative to itself (engine/resources.h).
include(CMakePackageConfigHelpers)

set(_coscad_libraries reference solvers engine validation reports)
foreach(_name IN LISTS _coscad_libraries)
  set_target_properties(coscad_${_name} PROPERTIES EXPORT_NAME ${_name})
  add_library(coscad::${_name} ALIAS coscad_${_name})
endforeach()

# No compile options are exported (no -march, no floating-point flags):
# a consumer's flags stay the consumer's. The libraries, and so
# simulate()/simulate_case(), compute with the flags they were built with
# whatever the consumer's. RK4, RK45 and DOP853 are header templates
# compiled in the caller, with the caller's flags: with a compiler's default
# x86-64 target (no FMA instruction to fuse with) they give the CLI's bits;
# -march=x86-64-v3 or native makes RK45's stage sums fused multiply-adds,
# and wherever FMA exists (aarch64 too) GCC fuses other products and sums
# unless the caller adds -ffp-contract=off (README, "Use from C++").
install(TARGETS coscad RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT cli)
install(TARGETS coscad_reference coscad_solvers coscad_engine coscad_validation coscad_reports
  EXPORT coscadTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)

# Headers: every .h of the library folders but the toml++ helper that only
# the validation's sources include (the installed headers need Eigen and the
# nlohmann forward declarations, nothing heavier).
foreach(_dir reference solvers engine validation reports)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/coscad/${_dir}
    COMPONENT dev FILES_MATCHING PATTERN "*.h" PATTERN "toml_strings.h" EXCLUDE)
endforeach()

install(FILES ${PROJECT_SOURCE_DIR}/coscad/coscad.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/coscad COMPONENT dev)  # the umbrella header
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/coscad COMPONENT cli)
install(FILES ${PROJECT_SOURCE_DIR}/reports/make_figures.py ${PROJECT_SOURCE_DIR}/reports/tornado_charts.py DESTINATION ${CMAKE_INSTALL_DATADIR}/coscad/reports
  COMPONENT cli)

set(COSCAD_PACKAGE_WITH_MPI ${COSCAD_WITH_MPI})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/coscadConfig.cmake.in
  ${PROJECT_BINARY_DIR}/coscadConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coscad)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/coscadConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/coscadConfig.cmake ${PROJECT_BINARY_DIR}/coscadConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coscad COMPONENT dev)
install(EXPORT coscadTargets NAMESPACE coscad:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coscad
  COMPONENT dev)

# The Debian packages (cpack -G DEB in the build folder, or the `package`
# target), one per component, as Debian splits a library project:
#   coscad_<version>-<revision>_<arch>.deb          the CLI and its data
#   libcoscad-dev_<version>-<revision>_<arch>.deb   headers, static libraries,
#                                                   CMake package
#   python3-coscad_<version>-<revision>_<arch>.deb  the Python module
# installing under /usr. The Debian revision comes from the top entry of
# packaging/debian/changelog, which cpack refuses to package when its upstream
# version is not the project's (packaging/debian/cpack_checks.cmake).
set(COSCAD_PACKAGE_MAINTAINER "coscad developers <coscad-developers@users.noreply.github.com>"
  CACHE STRING "The Debian packages' Maintainer field: a name and a mail address, \"Name <user@host>\"")
if(NOT COSCAD_PACKAGE_MAINTAINER MATCHES "^[^<>@]*[^<>@ ] <[^<>@ ]+@[^<>@ ]+\\.[^<>@ ]+>$"
   OR COSCAD_PACKAGE_MAINTAINER MATCHES "@localhost")
  message(FATAL_ERROR "COSCAD_PACKAGE_MAINTAINER: expected \"Name <user@domain>\" with a mail "
    "address off localhost (Debian policy 5.6.2), got \"${COSCAD_PACKAGE_MAINTAINER}\"")
endif()

set(_coscad_debian ${PROJECT_SOURCE_DIR}/packaging/debian)
file(STRINGS ${_coscad_debian}/changelog _coscad_changelog_top LIMIT_COUNT 1)
if(NOT _coscad_changelog_top MATCHES "^coscad \\(([^()-]+)-([0-9][^() ]*)\\) ")
  message(FATAL_ERROR "packaging/debian/changelog: expected a first line "
    "\"coscad (<version>-<revision>) <distribution>; urgency=...\", got \"${_coscad_changelog_top}\"")
endif()
set(CPACK_COSCAD_CHANGELOG_UPSTREAM_VERSION ${CMAKE_MATCH_1})  # for cpack_checks.cmake
set(CPACK_COSCAD_ISA ${COSCAD_ISA})  # for cpack_checks.cmake: amd64 packages are baseline x86-64
set(CPACK_DEBIAN_PACKAGE_RELEASE ${CMAKE_MATCH_2})
# changelog.Debian.gz and the manual page as Debian makes them: gzip -9n (no
# name, no time stamp, so the same bytes every build).
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/packaging)
foreach(_pair changelog=changelog.Debian.gz coscad.1=coscad.1.gz)
  string(REPLACE "=" ";" _pair ${_pair})
  list(GET _pair 0 _from)
  list(GET _pair 1 _to)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_coscad_debian}/${_from})
  execute_process(COMMAND gzip -9n -c ${_coscad_debian}/${_from}
    OUTPUT_FILE ${PROJECT_BINARY_DIR}/packaging/${_to} RESULT_VARIABLE _coscad_gzip)
  if(NOT _coscad_gzip EQUAL 0)
    message(FATAL_ERROR "gzip -9n packaging/debian/${_from} failed: ${_coscad_gzip}")
  endif()
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/packaging/coscad.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT cli)

# Component -> package name, section and descriptions. A Debian description
# is a synopsis line (no package name, under 80 characters) and paragraphs;
# CPack indents the lines and turns an empty line into " .".
set(_coscad_about "coscad is a reference implementation of the COSCAD cam-follower dynamics
model: motion laws, the cam program, contact, the return spring and the
seven-degree-of-freedom equations of motion, integrated with RK4, RK45 or
SUNDIALS CVODE, with the thesis's performance criteria and validation.
")
set(CPACK_DEBIAN_CLI_PACKAGE_NAME coscad)
set(CPACK_DEBIAN_CLI_PACKAGE_SECTION science)
set(CPACK_DEBIAN_CLI_DESCRIPTION "cam-follower system dynamics: command-line program
${_coscad_about}
This package holds the program coscad (simulate a case, run the
validation and its report, Monte Carlo studies, sweeps, jump speeds) and
the data it reads under /usr/share/coscad: validation specifications,
thesis tables, the benchmark kit, sample cases and the report's figure
script, which needs python3-matplotlib.")
set(CPACK_DEBIAN_CLI_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_CLI_PACKAGE_RECOMMENDS "python3-matplotlib")

set(CPACK_DEBIAN_DEV_PACKAGE_NAME libcoscad-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_DESCRIPTION "cam-follower system dynamics: C++ development files
${_coscad_about}
This package holds the C++20 headers under /usr/include/coscad, the static
libraries and the CMake package: find_package(coscad 0.2 CONFIG) gives
coscad::reference, coscad::solvers, coscad::engine, coscad::validation and
coscad::reports.")
# What coscadConfig.cmake find_dependency()s, with its version floors (the
# installed headers need Eigen and nlohmann/json; the static libraries link
# SUNDIALS and toml++). The data is read at run time by a program using
# coscad::engine or coscad::validation.
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
  "libeigen3-dev (>= 3.4), nlohmann-json3-dev (>= 3), libtomlplusplus-dev, libsundials-dev (>= 6)")
if(COSCAD_WITH_MPI)
  string(APPEND CPACK_DEBIAN_DEV_PACKAGE_DEPENDS ", libopenmpi-dev")
endif()
set(_coscad_debian_version ${PROJECT_VERSION}-${CPACK_DEBIAN_PACKAGE_RELEASE})
set(CPACK_DEBIAN_DEV_PACKAGE_RECOMMENDS "coscad (= ${_coscad_debian_version})")

set(CPACK_COMPONENTS_ALL cli dev)
if(TARGET coscad_python)
  list(APPEND CPACK_COMPONENTS_ALL python)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-coscad)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
  set(CPACK_DEBIAN_PYTHON_DESCRIPTION "cam-follower system dynamics: Python 3 module
${_coscad_about}
This package holds the Python 3 module coscad: simulate a case, run Monte
Carlo studies, sweeps, jump speeds and the validation, with traces and
samples as NumPy arrays.")
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SHLIBDEPS ON)
  # The module's Python range and NumPy (python/CMakeLists.txt); its data
  # (coscad.data_dir(), the validation) is the coscad package's.
  set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS
    "${COSCAD_PYTHON_DEPENDS}, coscad (= ${_coscad_debian_version})")
endif()

foreach(_component IN LISTS CPACK_COMPONENTS_ALL)
  string(TOUPPER ${_component} _upper)
  install(FILES ${_coscad_debian}/copyright ${PROJECT_BINARY_DIR}/packaging/changelog.Debian.gz
    DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/${CPACK_DEBIAN_${_upper}_PACKAGE_NAME}
    COMPONENT ${_component})
endforeach()

set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_PACKAGE_NAME coscad)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_DEBIAN_PACKAGE_SOURCE coscad)
set(CPACK_PACKAGE_CONTACT "${COSCAD_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${COSCAD_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# Debian policy: binaries stripped, files 0644 or 0755, directories 0755,
# control files with dpkg's permissions, whatever the umask of the build.
set(CPACK_STRIP_FILES ON)
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS
  OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_PROJECT_CONFIG_FILE ${_coscad_debian}/cpack_checks.cmake)
include(CPack)
