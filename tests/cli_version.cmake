# coscad --version: "coscad VERSION (commit C)", C being what
# `git describe --always --dirty` says of the source tree the binary was
# built from; and cmake/commit_header.cmake, which writes C, on the three
# trees it meets: a git work tree (clean and edited), a folder without .git
# (a source tarball: "unknown", even when unpacked inside another
# repository, as WORK is inside this one), and a given COSCAD_COMMIT.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")

execute_process(COMMAND "${COSCAD}" --version RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "^coscad ([0-9.]+) \\(commit ([^)]+)\\)\n$")
  message(FATAL_ERROR "coscad --version: expected 'coscad ${VERSION} (commit C)', exit 0; got ${rc}: '${out}' '${err}'")
endif()
set(printed_version "${CMAKE_MATCH_1}")
set(printed_commit "${CMAKE_MATCH_2}")
if(NOT printed_version STREQUAL VERSION)
  message(FATAL_ERROR "coscad --version: version ${printed_version}, the project's is ${VERSION}")
endif()

# The build's commit against the tree's own, read now. The -dirty mark is
# left out of the comparison: editing a file after the build marks the tree
# and not the binary, and that is the binary's truth.
find_program(GIT git)
execute_process(COMMAND "${GIT}" -C "${SOURCE}" rev-parse --show-toplevel
  RESULT_VARIABLE rc OUTPUT_VARIABLE top ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
if(GIT AND rc EQUAL 0)
  execute_process(COMMAND "${GIT}" -C "${SOURCE}" describe --always
    RESULT_VARIABLE rc OUTPUT_VARIABLE described OUTPUT_STRIP_TRAILING_WHITESPACE)
  string(REGEX REPLACE "-dirty$" "" printed_clean "${printed_commit}")
  if(NOT printed_clean STREQUAL described)
    message(FATAL_ERROR "coscad --version names commit '${printed_commit}', the source tree is at '${described}' "
      "(rebuild after a commit: the header is written at build time)")
  endif()
else()
  if(NOT printed_commit STREQUAL "unknown")
    message(FATAL_ERROR "coscad --version: a source tree without git must say 'unknown', got '${printed_commit}'")
  endif()
endif()

# The header script by itself. `expect_commit(TREE EXPECTED [-DCOMMIT=...])`
# writes the header for TREE and checks the #define it holds.
function(expect_commit tree expected)
  set(header "${WORK}/commit.h")
  execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${tree} -DOUTPUT=${header} ${ARGN}
    -P "${SOURCE}/cmake/commit_header.cmake" RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "commit_header.cmake on ${tree} failed: ${err}")
  endif()
  file(READ "${header}" text)
  if(NOT text MATCHES "#define COSCAD_COMMIT \"([^\"]*)\"")
    message(FATAL_ERROR "commit_header.cmake on ${tree}: no COSCAD_COMMIT in:\n${text}")
  endif()
  if(NOT CMAKE_MATCH_1 MATCHES "${expected}")
    message(FATAL_ERROR "commit_header.cmake on ${tree} ${ARGN}: expected commit matching '${expected}', got '${CMAKE_MATCH_1}'")
  endif()
endfunction()

# A tarball's tree: no .git of its own.
file(MAKE_DIRECTORY "${WORK}/tarball")
file(WRITE "${WORK}/tarball/CMakeLists.txt" "project(x)\n")
expect_commit("${WORK}/tarball" "^unknown$")
expect_commit("${WORK}/tarball" "^0123abc$" -DCOMMIT=0123abc)

# A repository of its own, clean, then with a tracked file edited.
if(GIT)
  set(repo "${WORK}/repo")
  file(MAKE_DIRECTORY "${repo}")
  file(WRITE "${repo}/file.txt" "one\n")
  function(git)
    execute_process(COMMAND "${GIT}" -C "${repo}" -c user.name=coscad-test -c user.email=test@invalid
      -c commit.gpgsign=false ${ARGN} RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "git ${ARGN}: ${err}")
    endif()
  endfunction()
  git(init -q)
  git(add file.txt)
  git(commit -q -m one)
  execute_process(COMMAND "${GIT}" -C "${repo}" rev-parse --short HEAD OUTPUT_VARIABLE head
    OUTPUT_STRIP_TRAILING_WHITESPACE)
  expect_commit("${repo}" "^${head}$")
  file(WRITE "${repo}/file.txt" "two\n")
  expect_commit("${repo}" "^${head}-dirty$")
endif()
