# SPDX-License-Identifier: Apache-2.0
# bench/segment.cmake: bench_segment, the probabilistic segmentation on recordings synthesised
# from the task suite's grammars and libraries (issue 28), and its ctest slice.
if(TARGET mpg::suite_run)
  add_executable(bench_segment ${CMAKE_CURRENT_LIST_DIR}/segment_bench.cpp)
  target_link_libraries(bench_segment PRIVATE mpg::suite_run mpg::promp fmt::fmt)
  mpg_target_options(bench_segment)
  # The slice: two tasks of the suite (an exclusive choice and a factorial one) at the default
  # noise, without the end-to-end inductions; fails when their mean boundary F1 is below the
  # issue's 0.95.
  if(MPG_BUILD_TESTS)
    add_test(NAME bench_segment_slice
             COMMAND bench_segment --tasks 2 --noise 0.002 --min-f1 0.95 --no-induce)
    set_tests_properties(bench_segment_slice PROPERTIES TIMEOUT 300)
  endif()
endif()
