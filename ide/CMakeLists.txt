# SPDX-License-Identifier: Apache-2.0
# ide/: the analysis library behind `mpgc lsp` (hover, navigation, completion, rename, formatting,
# outline, semantic tokens) over the front end's syntax trees and IR, with the ProMP library.
mpg_add_library(ide
  SOURCES analysis.cpp index.cpp hover.cpp navigation.cpp completion.cpp line_index.cpp
  DEPS mpg::frontend mpg::ir mpg::stdlib mpg::promp PRIVATE_DEPS fmt::fmt)
add_subdirectory(lsp)
