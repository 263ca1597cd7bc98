# SPDX-License-Identifier: Apache-2.0
add_mpg_test(ide_test SOURCES ide_test.cpp DEPS mpg::ide fmt::fmt nlohmann_json::nlohmann_json)
add_mpg_test(lsp_test SOURCES lsp_test.cpp DEPS mpg::lsp nlohmann_json::nlohmann_json)
