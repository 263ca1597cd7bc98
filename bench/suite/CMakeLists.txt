# SPDX-License-Identifier: Apache-2.0
# bench/suite/: the inducer's generated task suite (mpg::task_suite, issue 10): ground-truth task
# grammars, their demonstrations and the metrics; used by bench_induce --suite and the suite test.
# mpg::suite_run (issue 23): the induced grammars run against synthetic libraries simulated by
# the example generator's robot (mpg::promp_sim); used by bench_suite_run and suite_run_test.
# Test fixtures: not installed (INTERNAL).
if(TARGET mpg::induce)
  mpg_add_library(task_suite SOURCES task_suite.cpp suite_metrics.cpp alergia.cpp
                  DEPS mpg::induce mpg::ir INTERNAL)
  if(TARGET mpg::runtime AND TARGET mpg::frontend)
    if(NOT TARGET gen_promp_data)
      add_subdirectory(${PROJECT_SOURCE_DIR}/tools/gen_promp_data
                       ${PROJECT_BINARY_DIR}/tools/gen_promp_data)
    endif()
    mpg_add_library(suite_run SOURCES suite_run.cpp
                    DEPS mpg::task_suite mpg::promp_sim mpg::runtime mpg::frontend mpg::stdlib INTERNAL)
  endif()
endif()
