# Unit tests of the PCFG engine (grammar/): exact probabilities, EM, sampling, demos, parallelism.
if(TARGET mpg::grammar)
  add_mpg_test(grammar_test
    SOURCES earley_test.cpp inside_outside_test.cpp sampler_test.cpp demos_test.cpp
            corpus_test.cpp
    DEPS mpg::grammar)
endif()
