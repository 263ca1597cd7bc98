# SPDX-License-Identifier: Apache-2.0
# cmake -DMPGC=… -DHELP2MAN=… -DGZIP=… -DOUT=… -DVERSION=… -P MpgMan.cmake: mpgc.1.gz, and one
# page per subcommand listed under "Subcommands:" in `mpgc [SUB] --help` (two levels:
# mpgc-promp-learn.1.gz). Compressed as Debian wants them: gzip -9n (no name or time stamp, so
# the same help text gives the same bytes).
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})

# The subcommand names of the "Subcommands:" block of `PROG --help` (PROG may be "mpgc promp").
function(mpg_subcommands out)
  execute_process(COMMAND ${ARGN} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
  set(names "")
  string(REPLACE ";" "," help "${help}")  # a CMake list separator
  string(FIND "${help}" "Subcommands:" at)
  if(rc EQUAL 0 AND at GREATER -1)
    string(SUBSTRING "${help}" ${at} -1 block)
    string(REGEX MATCHALL "\n  [a-z][a-z0-9-]* +[^\n]*" lines "${block}")
    foreach(l IN LISTS lines)
      string(REGEX REPLACE "^\n  ([a-z0-9-]+) +(.*)$" "\\1" n "${l}")
      string(REGEX REPLACE "^\n  ([a-z0-9-]+) +(.*)$" "\\2" d "${l}")
      list(APPEND names ${n})
      set(description_${n} "${d}" PARENT_SCOPE)
    endforeach()
  endif()
  set(${out} ${names} PARENT_SCOPE)
endfunction()

# One page: help2man on "MPGC WORDS…" written as OUT/NAME.1.gz, `summary` its NAME line.
function(mpg_man name summary)
  string(REPLACE ";" " " command "${ARGN}")
  execute_process(
    COMMAND ${HELP2MAN} --no-info --version-string=${VERSION}
            "--name=${summary}" --output=${OUT}/${name}.1 "${command}"
    RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "help2man failed for '${command}'")
  endif()
  # help2man names the page after the command line ("mpgc run \- …"); whatis (man -k, lexgrog)
  # wants the page's own name: "mpgc-run \- …", and the title MPGC-RUN.
  file(READ ${OUT}/${name}.1 page)
  string(TOUPPER ${name} title)
  string(REGEX REPLACE "\n\\.TH [^ ]+ " "\n.TH ${title} " page "${page}")
  string(REGEX REPLACE "\n\\.SH NAME\n[^\n]*\\\\- " "\n.SH NAME\n${name} \\\\- " page "${page}")
  file(WRITE ${OUT}/${name}.1 "${page}")
  execute_process(COMMAND ${GZIP} -9nf ${OUT}/${name}.1 RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "gzip failed for ${OUT}/${name}.1")
  endif()
endfunction()

mpg_subcommands(top ${MPGC})
foreach(sub IN LISTS top)
  mpg_man(mpgc-${sub} "${description_${sub}}" ${MPGC} ${sub})
  mpg_subcommands(inner ${MPGC} ${sub})
  foreach(s2 IN LISTS inner)
    mpg_man(mpgc-${sub}-${s2} "${description_${s2}}" ${MPGC} ${sub} ${s2})
  endforeach()
endforeach()
mpg_man(mpgc "compile, analyse, learn and run movement primitive grammars" ${MPGC})
