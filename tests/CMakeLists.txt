# SPDX-License-Identifier: Apache-2.0
# tests/: Catch2 unit tests (unit/), golden tests (golden/), the lint self-test (lint/). Each area
# registers its own binaries.
add_library(mpg_catch_main STATIC catch_main.cpp)
target_link_libraries(mpg_catch_main PUBLIC Catch2::Catch2)
add_subdirectory(unit)
add_subdirectory(golden)
add_subdirectory(cli)
add_subdirectory(lsp)
add_subdirectory(docs)
add_subdirectory(lint)
# The install test (tests/install/run.sh): install, the three .deb packages installed and run,
# find_package consumer, import mpg, lintian.
if(TARGET mpgc)
  add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh
           ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} $<IF:$<BOOL:${MPG_SANITIZE}>,sanitize,release>)
  # About 50 s of CPU (the consumer compiles each public header on its own, cpack, lintian), run
  # on both cores: 130 s alone on the shared machine at load 13, more beside other tests.
  set_tests_properties(install PROPERTIES TIMEOUT 600 PROCESSORS 2)
endif()
