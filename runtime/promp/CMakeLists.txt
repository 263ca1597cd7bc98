# SPDX-License-Identifier: Apache-2.0
# runtime/promp/: the ProMP library (mpg::promp): basis, model, learning, categories,
# connectivity, reachability, library JSON and CSV segments. Depends on Eigen, fmt and ir/ (the
# demonstrations file reader), not on the PCFG engine.
mpg_add_library(promp
  SOURCES basis.cpp promp.cpp learn.cpp categories.cpp connectivity.cpp library.cpp
          segments.cpp demos.cpp reachability.cpp segmentation.cpp segmentation_em.cpp
          segmentation_model.cpp segmentation_dof.cpp segmentation_output.cpp segmentation_read.cpp synthesize.cpp
          connectivity_output.cpp
  DEPS Eigen3::Eigen fmt::fmt mpg::ir
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
