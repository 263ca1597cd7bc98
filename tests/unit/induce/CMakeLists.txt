# Unit tests of the grammar inducer (grammar/induce*, operators, prior, connectivity_relation).
if(TARGET mpg::grammar)
  add_mpg_test(induce_test
    SOURCES operators_test.cpp prior_test.cpp mcmc_test.cpp report_test.cpp polish_test.cpp
    DEPS mpg::grammar)
endif()
