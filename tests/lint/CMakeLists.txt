# SPDX-License-Identifier: Apache-2.0
# tests/lint/: scripts/lint.sh fails on a misformatted file and on a naming violation (fixtures
# *.cpp.in), and passes a clean one.
find_program(MPG_CLANG_FORMAT clang-format)
find_program(MPG_CLANG_TIDY clang-tidy)
if(MPG_CLANG_FORMAT AND MPG_CLANG_TIDY)
  add_test(NAME lint_selftest COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/selftest.sh
                                      ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
  set_tests_properties(lint_selftest PROPERTIES TIMEOUT 120)
endif()
