# No file of the project may point outside it: a user of a plain clone (or
# of a tarball) has no folder beside the repository, so a path such as the
# development machine's shared notes folder means nothing to them. Sources
# are cited by title and table, definitions by docs/model.md section.
#
# Scans the tracked files (git ls-files in SOURCE) or, where there is no git
# checkout, every file under SOURCE except build trees and .git. The
# patterns are built from pieces so that this file does not match itself.
# Before the scan, the check is shown to catch a planted mention (a scan
# that cannot fail proves nothing).

cmake_policy(VERSION 3.25)  # new list and escape rules in script mode

set(dot "\\.")
set(sep "/")
set(name "sha")
string(APPEND name "red")
# "../<name>" relative, and the absolute folder of the development machine.
set(patterns "${dot}${dot}${sep}${name}" "${sep}work${sep}${name}")

# Files of SOURCE, relative paths, into the variable named by `out`.
function(project_files out)
  set(files "")
  find_program(GIT git)
  if(GIT AND EXISTS "${SOURCE}/.git")
    execute_process(COMMAND "${GIT}" -C "${SOURCE}" ls-files
      RESULT_VARIABLE rc OUTPUT_VARIABLE listing ERROR_QUIET)
    if(rc EQUAL 0)
      string(REPLACE "\n" ";" files "${listing}")
    endif()
  endif()
  if(NOT files)
    file(GLOB_RECURSE files LIST_DIRECTORIES false RELATIVE "${SOURCE}" "${SOURCE}/*")
    list(FILTER files EXCLUDE REGEX "^(build[^/]*|\\.git|\\.ccache)/")
  endif()
  list(FILTER files EXCLUDE REGEX "^$")
  set(${out} "${files}" PARENT_SCOPE)
endfunction()

# "file:line text" for every line of the files (relative to root) that
# matches one of the patterns, into the variable named by `out`.
function(find_mentions root files out)
  set(hits "")
  foreach(f IN LISTS files)
    if(NOT EXISTS "${root}/${f}" OR IS_DIRECTORY "${root}/${f}")
      continue()  # a deleted but still tracked file, or a submodule
    endif()
    foreach(p IN LISTS patterns)
      file(STRINGS "${root}/${f}" lines REGEX "${p}")
      foreach(l IN LISTS lines)
        list(APPEND hits "${f}: ${l}")
      endforeach()
    endforeach()
  endforeach()
  set(${out} "${hits}" PARENT_SCOPE)
endfunction()

# The check catches a planted mention, in either form.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(planted "# Source: ..")
string(APPEND planted "/${name}/seeds/thesis.txt\n")
file(WRITE "${WORK}/planted_relative.csv" "${planted}row,value\n")
file(WRITE "${WORK}/planted_absolute.md" "see /work/${name}/docs/notes.md\n")
file(WRITE "${WORK}/clean.md" "Source: the thesis, Table 6.3; docs/model.md section 12.\n")
find_mentions("${WORK}" "planted_relative.csv;planted_absolute.md;clean.md" planted_hits)
list(LENGTH planted_hits n)
if(NOT n EQUAL 2)
  message(FATAL_ERROR "the scan should find the 2 planted mentions, found ${n}: ${planted_hits}")
endif()

project_files(files)
list(LENGTH files count)
if(count LESS 50)
  message(FATAL_ERROR "found only ${count} project files under ${SOURCE}: the listing failed")
endif()
find_mentions("${SOURCE}" "${files}" hits)
if(hits)
  list(JOIN hits "\n  " text)
  message(FATAL_ERROR "files that point outside the repository (cite the thesis by title and "
                      "table, and docs/model.md by section, instead):\n  ${text}")
endif()
message(STATUS "${count} files, none pointing outside the repository")
