# SPDX-License-Identifier: Apache-2.0
# ir/: sources, diagnostics, the program (symbols, rules, attributes, statements) and its printers.
file(GLOB MPG_IR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mpg_add_library(ir
  SOURCES ${MPG_IR_SOURCES}
  DEPS mpg::util fmt::fmt
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
