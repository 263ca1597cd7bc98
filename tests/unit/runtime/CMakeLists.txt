# SPDX-License-Identifier: Apache-2.0
# tests/unit/runtime/: the attribute interpreter (mpg::runtime) on hand-written grammars, a^n b^n,
# tic-tac-toe and assembly with the example libraries. One binary.
if(TARGET mpg::runtime)
  add_mpg_test(runtime_test
    SOURCES interpreter_test.cpp sequencing_test.cpp library_relation_test.cpp safety_test.cpp
            threading_test.cpp search_test.cpp expressions_test.cpp trials_test.cpp
            trajectory_test.cpp replan_test.cpp batch_test.cpp
    DEPS mpg::runtime mpg::library_relation mpg::frontend mpg::stdlib nlohmann_json::nlohmann_json)
endif()
