# runtime/promp/: the ProMP library (mpg::promp): basis, model, learning, categories,
# connectivity, reachability, library JSON and CSV segments. Depends on Eigen and fmt, and on
# grammar/ for the demonstrations file reader.
mpg_add_library(promp
  SOURCES basis.cpp promp.cpp learn.cpp categories.cpp connectivity.cpp library.cpp
          segments.cpp demos.cpp reachability.cpp
  DEPS Eigen3::Eigen fmt::fmt mpg::grammar
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
