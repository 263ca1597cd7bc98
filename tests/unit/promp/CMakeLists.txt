# SPDX-License-Identifier: Apache-2.0
# tests/unit/promp/: unit tests of the ProMP library (mpg::promp), one binary.
add_mpg_test(promp_test
  SOURCES basis_test.cpp promp_test.cpp library_test.cpp segments_test.cpp connectivity_test.cpp examples_test.cpp
          segmentation_test.cpp segmentation_criterion_test.cpp
  DEPS mpg::promp nlohmann_json::nlohmann_json)
