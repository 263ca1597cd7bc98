# SPDX-License-Identifier: Apache-2.0
# tests/cli/: whole-command properties through mpgc: byte-identical outputs on 1 and 2 threads
# and crash-safe outputs under kill -9 (issue 16); exit codes, --json fields and --from of
# `mpgc induce` and `mpgc score` (issue 10); `mpgc report` (exit codes, sections, numbers) and
# the HTML report in headless Chromium (issue 14); induced grammars check whatever the words
# (induce_words); cairo and Graphviz loaded only for a figure (plot_libraries, issue 12); output
# files through links, FIFOs, devices and `-`, and misspelt demonstration words (output_files,
# issue 27); `mpgc segment` bad recordings and its outputs through induce, check, run, and
# `mpgc report --recordings` (issue 28); every number flag refuses what CLI11 would wrap,
# saturate, read as octal or take as NaN (number_flags).
if(TARGET mpgc)
  # induce_words draws 40 trials, 12 under the sanitizers (each trial is three mpgc runs).
  set(induce_words_args 40)
  if(MPG_SANITIZE)
    set(induce_words_args 12)
  endif()
  foreach(script determinism crash_safety induce_words)
    add_test(NAME cli_${script}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script}.sh $<TARGET_FILE:mpgc>
                     ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${script} ${${script}_args})
    set_tests_properties(cli_${script} PROPERTIES TIMEOUT 300)
  endforeach()
  add_test(NAME cli_induce COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/induce_cli.sh $<TARGET_FILE:mpgc>
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_induce PROPERTIES TIMEOUT 600)
  add_test(NAME cli_report COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_cli.sh $<TARGET_FILE:mpgc>
                                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_report PROPERTIES TIMEOUT 300)
  add_test(NAME cli_plot_libraries
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plot_libraries.sh $<TARGET_FILE:mpgc>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_plot_libraries PROPERTIES TIMEOUT 120)
  add_test(NAME cli_output_files
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/output_files.sh $<TARGET_FILE:mpgc>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_output_files PROPERTIES TIMEOUT 120)
  add_test(NAME cli_segment
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/segment_cli.sh $<TARGET_FILE:mpgc>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_segment PROPERTIES TIMEOUT 120)
  add_test(NAME cli_number_flags
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/number_flags.sh $<TARGET_FILE:mpgc>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_number_flags PROPERTIES TIMEOUT 120)
  add_test(NAME cli_report_recordings
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_recordings.sh $<TARGET_FILE:mpgc>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_report_recordings PROPERTIES TIMEOUT 120)
  add_test(NAME cli_report_browser
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_browser.sh $<TARGET_FILE:mpgc>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report_browser)
  set_tests_properties(cli_report_browser PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
endif()
