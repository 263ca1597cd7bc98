# tests/unit/promp/: unit tests of the ProMP library (mpg::promp), one binary.
add_mpg_test(promp_test
  SOURCES basis_test.cpp promp_test.cpp
  DEPS mpg::promp)
