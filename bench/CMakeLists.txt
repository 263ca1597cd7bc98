# SPDX-License-Identifier: Apache-2.0
# bench/: benchmarks, one executable each, run by hand (scripts/bench.sh); numbers go in notes.
if(TARGET mpg::frontend)
add_executable(bench_frontend frontend_bench.cpp)
target_link_libraries(bench_frontend PRIVATE mpg::frontend mpg::stdlib fmt::fmt)
mpg_target_options(bench_frontend)
endif()
foreach(area promp grammar induce runtime lsp segment)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
  endif()
endforeach()
