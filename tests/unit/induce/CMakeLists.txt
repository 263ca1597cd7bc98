# SPDX-License-Identifier: Apache-2.0
# Unit tests of the grammar inducer (grammar/induce/: mpg::induce) and of its task suite
# (bench/suite/: mpg::task_suite).
if(TARGET mpg::induce)
  add_mpg_test(induce_test
    SOURCES operators_test.cpp prior_test.cpp mcmc_test.cpp report_test.cpp polish_test.cpp
            closed_form_test.cpp extend_test.cpp
            names_test.cpp coffee_test.cpp
            generalise_test.cpp state_merging_test.cpp readable_test.cpp cache_test.cpp
            chunk_table_test.cpp run_folding_test.cpp schedule_test.cpp
            recursion_support_test.cpp
    DEPS mpg::induce)
endif()
if(TARGET mpg::task_suite)
  add_mpg_test(suite_test SOURCES suite_test.cpp names_rules_test.cpp outliers_test.cpp
               alergia_test.cpp nested_rows_test.cpp DEPS mpg::task_suite)
endif()
if(TARGET mpg::suite_run)
  add_mpg_test(suite_run_test SOURCES suite_run_test.cpp DEPS mpg::suite_run)
endif()
