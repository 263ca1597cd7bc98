// SPDX-License-Identifier: Apache-2.0
// Unit tests of the phase basis (runtime/promp/basis.hpp): normalisation and the analytic
// phase derivative against central finite differences.
#include <catch2/catch.hpp>

#include "runtime/promp/basis.hpp"

using namespace mpg::promp;

TEST_CASE("basis values are normalised and non-negative", "[promp][basis]") {
  for (BasisKind kind : {BasisKind::Rbf, BasisKind::VonMises}) {
    const Basis b = make_basis(kind, 12);
    Eigen::VectorXd phi(b.n);
    for (double z : {0.0, 0.13, 0.5, 0.77, 1.0}) {
      basis_values(b, z, phi);
      CHECK(phi.sum() == Approx(1.0).margin(1e-12));
      CHECK(phi.minCoeff() >= 0.0);
    }
  }
}

TEST_CASE("basis derivative matches finite differences", "[promp][basis]") {
  for (BasisKind kind : {BasisKind::Rbf, BasisKind::VonMises}) {
    Basis b = make_basis(kind, 9);
    b.width *= 0.7;
    Eigen::VectorXd phi(b.n), dphi(b.n), up(b.n), down(b.n);
    const double h = 1e-6;
    for (double z : {0.05, 0.31, 0.5, 0.92}) {
      basis_values_and_derivatives(b, z, phi, dphi);
      basis_values(b, z + h, up);
      basis_values(b, z - h, down);
      const Eigen::VectorXd fd = (up - down) / (2 * h);
      CHECK((fd - dphi).cwiseAbs().maxCoeff() < 1e-6 * std::max(1.0, dphi.cwiseAbs().maxCoeff()));
      CHECK(dphi.sum() == Approx(0.0).margin(1e-9));  // derivative of a partition of unity
    }
  }
}

TEST_CASE("very narrow RBFs do not underflow to NaN", "[promp][basis]") {
  Basis b = make_basis(BasisKind::Rbf, 5);
  b.width = 1e-4;
  Eigen::VectorXd phi(b.n);
  basis_values(b, 0.37, phi);
  CHECK(phi.allFinite());
  CHECK(phi.sum() == Approx(1.0));
}

TEST_CASE("von Mises basis is periodic in the phase", "[promp][basis]") {
  const Basis b = make_basis(BasisKind::VonMises, 7);
  Eigen::VectorXd a(b.n), c(b.n);
  basis_values(b, 0.0, a);
  basis_values(b, 1.0, c);
  CHECK((a - c).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("check_basis rejects bad bases", "[promp][basis]") {
  CHECK_FALSE(check_basis(make_basis(BasisKind::Rbf, 10)).has_value());
  Basis b = make_basis(BasisKind::Rbf, 0);
  CHECK(check_basis(b).has_value());
  b = make_basis(BasisKind::Rbf, 3);
  b.width = -1;
  CHECK(check_basis(b).has_value());
  b.width = std::numeric_limits<double>::quiet_NaN();
  CHECK(check_basis(b).has_value());
}

TEST_CASE("basis derivatives up to jerk match finite differences of the order below",
          "[promp][basis]") {
  for (BasisKind kind : {BasisKind::Rbf, BasisKind::VonMises}) {
    Basis b = make_basis(kind, 8);
    Eigen::MatrixXd d(b.n, 4), up(b.n, 4), down(b.n, 4);
    Eigen::VectorXd phi(b.n), dphi(b.n);
    const double h = 1e-5;
    for (double z : {0.0, 0.07, 0.31, 0.5, 0.93, 1.0}) {
      basis_derivatives(b, z, 3, d);
      basis_values_and_derivatives(b, z, phi, dphi);  // the older, independent path
      CHECK((d.col(0) - phi).cwiseAbs().maxCoeff() < 1e-14);
      CHECK((d.col(1) - dphi).cwiseAbs().maxCoeff() < 1e-10 * std::max(1.0, dphi.norm()));
      basis_derivatives(b, z + h, 3, up);
      basis_derivatives(b, z - h, 3, down);
      for (int r = 1; r <= 3; ++r) {
        const Eigen::VectorXd fd = (up.col(r - 1) - down.col(r - 1)) / (2 * h);
        const double scale = std::max(1.0, d.col(r).cwiseAbs().maxCoeff());
        INFO("kind " << basis_kind_name(kind) << " z " << z << " order " << r);
        CHECK((fd - d.col(r)).cwiseAbs().maxCoeff() < 1e-5 * scale);
        CHECK(d.col(r).sum() == Approx(0.0).margin(1e-9 * scale));  // a partition of unity
      }
    }
  }
}
