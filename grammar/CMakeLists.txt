# SPDX-License-Identifier: Apache-2.0
# grammar/: the PCFG engine on ir::Grammar (mpg::grammar), and in grammar/induce/ the inducer
# (mpg::induce). No dependency on runtime/.
file(GLOB MPG_GRAMMAR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mpg_add_library(grammar SOURCES ${MPG_GRAMMAR_SOURCES} DEPS mpg::ir TBB::tbb
                PRIVATE_DEPS Eigen3::Eigen nlohmann_json::nlohmann_json)
add_subdirectory(induce)
