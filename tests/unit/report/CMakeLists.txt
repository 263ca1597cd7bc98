# SPDX-License-Identifier: Apache-2.0
# Unit tests of the report layer (report/: mpg::report): figures read back from their SVG, and
# the loading of the plotting libraries (shared_library_test).
if(TARGET mpg::report)
  add_mpg_test(report_test SOURCES figures_test.cpp run_figure_test.cpp graph_test.cpp html_test.cpp
    shared_library_test.cpp recordings_test.cpp
    DEPS mpg::report mpg::frontend mpg::stdlib nlohmann_json::nlohmann_json)
endif()
