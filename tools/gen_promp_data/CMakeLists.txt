# SPDX-License-Identifier: Apache-2.0
# tools/gen_promp_data/: the seeded generator of the example segments, libraries, and its
# simulated robot (mpg::promp_sim), which the suite's synthetic libraries reuse (bench/suite/).
mpg_add_library(promp_sim SOURCES simulate.cpp DEPS mpg::promp INTERNAL)
add_executable(gen_promp_data main.cpp tasks.cpp)
target_include_directories(gen_promp_data PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(gen_promp_data PRIVATE mpg::promp_sim fmt::fmt)
mpg_target_options(gen_promp_data)
