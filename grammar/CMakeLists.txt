# grammar/: the PCFG engine and the inducer, on ir::Program (no dependency on runtime/).
file(GLOB MPG_GRAMMAR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(MPG_GRAMMAR_SOURCES)
  mpg_add_library(grammar SOURCES ${MPG_GRAMMAR_SOURCES} DEPS mpg::ir TBB::tbb
                  PRIVATE_DEPS Eigen3::Eigen)
endif()
