# docs/model.md names the function that implements each equation, as
# `path: function` (or `path: a, b`). Every such reference must name a file
# of the repository that contains each function's name, so that renaming or
# moving code without updating the specification fails here. Also checks
# that the sections the sources cite as "docs/model.md section N" exist.
cmake_policy(VERSION 3.25)

# Problems with the `path: function` references of `text` into `out`, the
# number of file references into `count`.
function(check_references text out count)
  string(REPLACE "\n" " " flat "${text}")
  # List separators and brackets (which would group list elements) out of
  # the text; no file reference contains them.
  string(REPLACE ";" "," flat "${flat}")
  string(REPLACE "[" "(" flat "${flat}")
  string(REPLACE "]" ")" flat "${flat}")
  string(REPLACE "```" "" flat "${flat}")  # code fences would shift the pairs
  string(REGEX MATCHALL "`[^`]+`" spans "${flat}")
  set(problems "")
  set(checked 0)
  foreach(span IN LISTS spans)
    string(REGEX REPLACE "^`(.*)`$" "\\1" ref "${span}")
    string(REGEX REPLACE " +" " " ref "${ref}")
    if(NOT ref MATCHES "^([a-z_/]+\\.(h|cc|py|toml|csv|md))(: (.+))?$")
      continue()
    endif()
    set(path "${CMAKE_MATCH_1}")
    set(names "${CMAKE_MATCH_4}")
    if(NOT EXISTS "${SOURCE}/${path}")
      list(APPEND problems "${ref}: no file ${path}")
      continue()
    endif()
    math(EXPR checked "${checked} + 1")
    if(names)
      file(READ "${SOURCE}/${path}" body)
      string(REPLACE "," ";" name_list "${names}")
      foreach(name IN LISTS name_list)
        string(STRIP "${name}" name)
        string(REGEX REPLACE ".*::" "" last "${name}")  # Class::method: the method
        string(FIND "${body}" "${last}" at)
        if(at EQUAL -1)
          list(APPEND problems "${ref}: ${path} has no '${last}'")
        endif()
      endforeach()
    endif()
  endforeach()
  set(${out} "${problems}" PARENT_SCOPE)
  set(${count} "${checked}" PARENT_SCOPE)
endfunction()

# The check catches a renamed function and a moved file.
check_references("`reference/contact.h: preload`, `reference/contact.h:\n no_such_function`, `reference/gone.h`"
                 planted planted_count)
list(LENGTH planted n)
if(NOT n EQUAL 2)
  message(FATAL_ERROR "the check should find the 2 planted problems, found ${n}: ${planted}")
endif()

file(READ "${SOURCE}/docs/model.md" text)
check_references("${text}" problems checked)
if(checked LESS 40)
  message(FATAL_ERROR "found only ${checked} file references in docs/model.md: the parsing failed")
endif()

# Section numbers that the sources cite must exist as headings.
string(REGEX MATCHALL "\n##+ [0-9]+(\\.[0-9]+)?" headings "${text}")
set(sections "")
foreach(h IN LISTS headings)
  string(REGEX REPLACE "^\n#+ " "" n "${h}")
  list(APPEND sections "${n}")
endforeach()
# What the tracked files cite as "docs/model.md <what>": the cited <what>
# (the last word, "4.2" or "R10"), one per citation, into `out`; empty
# without a git checkout (a tarball: nothing to compare against).
find_program(GIT git)
function(cited_in_sources what_regex out)
  set(found "")
  if(GIT AND EXISTS "${SOURCE}/.git")
    execute_process(COMMAND "${GIT}" -C "${SOURCE}" grep -h -o -E "docs/model\\.md,? ${what_regex}"
      OUTPUT_VARIABLE cited ERROR_QUIET)
    string(REPLACE "\n" ";" cited "${cited}")
    foreach(c IN LISTS cited)
      if(NOT c STREQUAL "")
        string(REGEX REPLACE ".* " "" last "${c}")
        list(APPEND found "${last}")
      endif()
    endforeach()
  endif()
  set(${out} "${found}" PARENT_SCOPE)
endfunction()

cited_in_sources("sections? [0-9]+(\\.[0-9]+)?" cited_sections)
foreach(n IN LISTS cited_sections)
  list(FIND sections "${n}" at)
  if(at EQUAL -1)
    list(APPEND problems "a source cites docs/model.md section ${n}, which does not exist")
  endif()
endforeach()

# Readings cited as "docs/model.md R<n>" must exist as entries of section 14.
cited_in_sources("R[0-9]+" cited_readings)
foreach(r IN LISTS cited_readings)
  string(FIND "${text}" "- **${r}," at)
  if(at EQUAL -1)
    list(APPEND problems "a source cites docs/model.md ${r}, which section 14 does not have")
  endif()
endforeach()

if(problems)
  list(JOIN problems "\n  " out)
  message(FATAL_ERROR "docs/model.md and the code disagree:\n  ${out}")
endif()
message(STATUS "${checked} references of docs/model.md checked")
