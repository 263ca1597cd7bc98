# SPDX-License-Identifier: Apache-2.0
# runtime/: the ProMP library (runtime/promp/), the attribute interpreter bound to it, and the
# adapter from a ProMP library to the inducer's connectivity relation.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/promp/CMakeLists.txt)
  add_subdirectory(promp)
endif()
# runtime/*.cpp but the adapter: the attribute interpreter (mpg::runtime): lowering, values,
# builtins, runs, output (tree, JSON, trajectory). It does not link the inducer.
file(GLOB MPG_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM MPG_RUNTIME_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/library_relation.cpp)
if(MPG_RUNTIME_SOURCES AND TARGET mpg::promp)
  mpg_add_library(runtime SOURCES ${MPG_RUNTIME_SOURCES}
    DEPS mpg::ir mpg::promp TBB::tbb fmt::fmt PRIVATE_DEPS nlohmann_json::nlohmann_json)
  # The library-to-inducer adapter (mpg::library_relation): what `mpgc induce --library` and
  # Python's induce(library=...) use; above both runtime/promp and grammar/induce.
  mpg_add_library(library_relation SOURCES library_relation.cpp
    DEPS mpg::promp mpg::induce mpg::ir PRIVATE_DEPS fmt::fmt)
endif()
