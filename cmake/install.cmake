# Install rules and the CMake package (find_package(coscad 0.2 CONFIG)):
#   PREFIX/bin/coscad                the command line
#   PREFIX/include/coscad/<folder>/  the public headers of the libraries
#   PREFIX/lib/libcoscad_*.a         the libraries, as coscad::reference,
#                                    coscad::solvers, coscad::engine,
#                                    coscad::validation, coscad::reports
#   PREFIX/lib/cmake/coscad/         the package files
#   PREFIX/share/coscad/             the data the CLI reads (validation specs,
#                                    thesis tables, benchmark kit, cases,
#                                    figure list) and reports/make_figures.py
# The installed CLI finds share/coscad relative to itself (engine/resources.h).
include(CMakePackageConfigHelpers)

set(_coscad_libraries reference solvers engine validation reports)
foreach(_name IN LISTS _coscad_libraries)
  set_target_properties(coscad_${_name} PROPERTIES EXPORT_NAME ${_name})
  add_library(coscad::${_name} ALIAS coscad_${_name})
endforeach()

# RK4 and RK45 are header templates compiled in the caller: with the flags
# the libraries were built with, a caller's integration agrees with the
# CLI's to the bit.
set(_coscad_isa_options -ffp-contract=off)
if(COSCAD_ISA_RESOLVED STREQUAL "x86-64-v3")
  list(APPEND _coscad_isa_options -march=x86-64-v3)
endif()
target_compile_options(coscad_solvers INTERFACE $<INSTALL_INTERFACE:${_coscad_isa_options}>)

install(TARGETS coscad RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS coscad_reference coscad_solvers coscad_engine coscad_validation coscad_reports
  EXPORT coscadTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# Headers: every .h of the library folders but the toml++ helper that only
# the validation's sources include (the installed headers need Eigen and the
# nlohmann forward declarations, nothing heavier).
foreach(_dir reference solvers engine validation reports)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/coscad/${_dir}
    FILES_MATCHING PATTERN "*.h" PATTERN "toml_strings.h" EXCLUDE)
endforeach()

install(FILES ${PROJECT_SOURCE_DIR}/coscad/coscad.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/coscad)  # the umbrella header
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/coscad)
install(FILES ${PROJECT_SOURCE_DIR}/reports/make_figures.py DESTINATION ${CMAKE_INSTALL_DATADIR}/coscad/reports)

set(COSCAD_PACKAGE_WITH_MPI ${COSCAD_WITH_MPI})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/coscadConfig.cmake.in
  ${PROJECT_BINARY_DIR}/coscadConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coscad)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/coscadConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/coscadConfig.cmake ${PROJECT_BINARY_DIR}/coscadConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coscad)
install(EXPORT coscadTargets NAMESPACE coscad:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coscad)

# The Debian package (cpack -G DEB in the build folder, or the `package`
# target): coscad_<version>_<arch>.deb installing under /usr. Depends is
# computed by dpkg-shlibdeps from the binaries (Debian 12: libfmt9,
# libsundials-cvode6, libtomlplusplus3, libstdc++6, ...); the headers'
# dependencies, needed only to build against the CMake package, and the
# report's plotting are recommended.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME coscad)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "coscad maintainers <coscad@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "cam-follower system dynamics (COSCAD reference implementation)")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
  "python3-matplotlib, libeigen3-dev, nlohmann-json3-dev, libtomlplusplus-dev, libsundials-dev")
if(COSCAD_PYTHON_DEPENDS)
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "${COSCAD_PYTHON_DEPENDS}")  # python/CMakeLists.txt
endif()
include(CPack)
