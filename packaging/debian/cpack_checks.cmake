# Read by cpack before it packages (CPACK_PROJECT_CONFIG_FILE, set in
# cmake/install.cmake): refuses to make packages whose version the
# changelog does not record, so each package's changelog.Debian.gz has an
# entry for the version it carries.
if(NOT CPACK_COSCAD_CHANGELOG_UPSTREAM_VERSION STREQUAL CPACK_PACKAGE_VERSION)
  message(FATAL_ERROR "packaging/debian/changelog: its top entry is for version "
    "${CPACK_COSCAD_CHANGELOG_UPSTREAM_VERSION}, the project is ${CPACK_PACKAGE_VERSION} "
    "(CMakeLists.txt project(VERSION)); add an entry for ${CPACK_PACKAGE_VERSION}-1 on top")
endif()

# A package labelled amd64 must run on every amd64 machine: an opt-in
# x86-64-v3 build (COSCAD_ISA, cmake/instruction_set.cmake) is not packaged.
if(CPACK_COSCAD_ISA STREQUAL "x86-64-v3")
  message(FATAL_ERROR "COSCAD_ISA = x86-64-v3: this build's code needs AVX2 and FMA, which an amd64 package "
    "cannot require; package a baseline build (cmake --preset release, COSCAD_ISA=baseline)")
endif()
