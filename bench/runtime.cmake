# SPDX-License-Identifier: Apache-2.0
# bench/runtime.cmake: the runtime benchmark (tic-tac-toe end to end, batch throughput).
if(TARGET mpg::runtime AND TARGET mpg::frontend)
  add_executable(bench_runtime ${CMAKE_CURRENT_LIST_DIR}/runtime_bench.cpp)
  target_link_libraries(bench_runtime PRIVATE mpg::runtime mpg::frontend mpg::stdlib fmt::fmt)
  target_compile_definitions(bench_runtime PRIVATE MPG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  mpg_target_options(bench_runtime)
endif()
# bench_suite_run: the induced grammars of the task suite run for held-out targets (issue 23).
if(TARGET mpg::suite_run)
  add_executable(bench_suite_run ${CMAKE_CURRENT_LIST_DIR}/suite_run_bench.cpp)
  target_link_libraries(bench_suite_run PRIVATE mpg::suite_run)
  mpg_target_options(bench_suite_run)
endif()
# bench_trajectory: what a 500 Hz controller gets, before and after the smooth transitions
# (issue 29), and the cost of sampling per point.
if(TARGET mpg::runtime AND TARGET mpg::frontend)
  add_executable(bench_trajectory ${CMAKE_CURRENT_LIST_DIR}/trajectory_bench.cpp)
  target_link_libraries(bench_trajectory PRIVATE mpg::runtime mpg::frontend mpg::stdlib fmt::fmt)
  target_compile_definitions(bench_trajectory PRIVATE MPG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  mpg_target_options(bench_trajectory)
endif()
