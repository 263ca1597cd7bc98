# bench/grammar.cmake: the PCFG engine benchmark (parsing throughput, inside-outside, long input).
if(TARGET mpg::grammar)
  add_executable(bench_grammar ${CMAKE_CURRENT_SOURCE_DIR}/grammar_bench.cpp)
  target_link_libraries(bench_grammar PRIVATE mpg::grammar TBB::tbb)
  mpg_target_options(bench_grammar)
endif()
