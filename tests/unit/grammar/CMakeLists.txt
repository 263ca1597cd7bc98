# SPDX-License-Identifier: Apache-2.0
# Unit tests of the PCFG engine (grammar/): exact probabilities, EM, sampling, demos, parallelism.
if(TARGET mpg::grammar)
  add_mpg_test(grammar_test
    SOURCES earley_test.cpp inside_outside_test.cpp sampler_test.cpp demos_test.cpp
            corpus_test.cpp closure_test.cpp leo_test.cpp parse_output_test.cpp
            forest_test.cpp
    DEPS mpg::grammar)
endif()
# End to end through mpgc (needs the mpgc target built).
if(TARGET mpgc)
  add_test(NAME mpgc_pcfg_cli
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:mpgc>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_test)
endif()
