// SPDX-License-Identifier: Apache-2.0
// Phase-based basis functions (runtime/promp/): evaluation of the normalised RBF / von Mises
// features phi(z) and their phase derivatives, used by Eq. 1-7.
#include "runtime/promp/basis.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace mpg::promp {

Basis make_basis(BasisKind kind, int n) {
  Basis b;
  b.kind = kind;
  b.n = n;
  if (kind == BasisKind::Rbf) {
    b.width = n > 1 ? 1.0 / (n - 1) : 1.0;
  } else {
    b.width = n > 0 ? 1.0 / n : 1.0;
  }
  return b;
}

std::string_view basis_kind_name(BasisKind kind) {
  return kind == BasisKind::Rbf ? "rbf" : "von_mises";
}

std::optional<BasisKind> basis_kind_from_name(std::string_view name) {
  if (name == "rbf") return BasisKind::Rbf;
  if (name == "von_mises") return BasisKind::VonMises;
  return std::nullopt;
}

std::optional<std::string> check_basis(const Basis& basis) {
  if (basis.n < 1) return fmt::format("basis needs at least 1 function per DOF, got {}", basis.n);
  if (basis.n > 10000) return fmt::format("basis has {} functions per DOF (limit 10000)", basis.n);
  if (!std::isfinite(basis.width) || basis.width <= 0.0) {
    return fmt::format("basis width must be finite and > 0, got {}", basis.width);
  }
  return std::nullopt;
}

double basis_center(const Basis& basis, int i) {
  if (basis.kind == BasisKind::Rbf) {
    return basis.n > 1 ? static_cast<double>(i) / (basis.n - 1) : 0.5;
  }
  return static_cast<double>(i) / basis.n;
}

namespace {

// Unnormalised log-bumps e_i (b_i = exp(e_i)) and, when g is given, the factors g_i of
// db_i/dz = g_i b_i. Writes into the caller's vectors: no allocation.
void log_bumps(const Basis& basis, double z, Eigen::Ref<Eigen::VectorXd> e,
               Eigen::Ref<Eigen::VectorXd>* g) {
  const double w2 = basis.width * basis.width;
  for (int i = 0; i < basis.n; ++i) {
    const double c = basis_center(basis, i);
    if (basis.kind == BasisKind::Rbf) {
      const double d = z - c;
      e(i) = -d * d / (2.0 * w2);
      if (g) (*g)(i) = -d / w2;
    } else {
      // von Mises with concentration kappa = 1 / (2 pi width)^2 on the angle 2 pi (z - c).
      const double two_pi = 2.0 * std::numbers::pi;
      const double kappa = 1.0 / (two_pi * two_pi * w2);
      const double a = two_pi * (z - c);
      e(i) = kappa * (std::cos(a) - 1.0);
      if (g) (*g)(i) = -kappa * two_pi * std::sin(a);
    }
  }
}

}  // namespace

void basis_values(const Basis& basis, double z, Eigen::Ref<Eigen::VectorXd> phi) {
  log_bumps(basis, z, phi, nullptr);
  // Shift by the maximum so that the sum never underflows (the normalisation cancels it).
  const double m = phi.maxCoeff();
  phi = (phi.array() - m).exp().matrix();
  phi /= phi.sum();
}

void basis_values_and_derivatives(const Basis& basis, double z, Eigen::Ref<Eigen::VectorXd> phi,
                                  Eigen::Ref<Eigen::VectorXd> dphi) {
  log_bumps(basis, z, phi, &dphi);  // dphi holds g_i for now
  const double m = phi.maxCoeff();
  phi = (phi.array() - m).exp().matrix();
  const double s = phi.sum();
  // b_i' = g_i b_i; phi_i' = (b_i' - phi_i S') / S with S' = sum_j b_j'.
  dphi = dphi.cwiseProduct(phi);
  const double ds = dphi.sum();
  phi /= s;
  dphi = (dphi - phi * ds) / s;
}

void basis_derivatives(const Basis& basis, double z, int order, Eigen::Ref<Eigen::MatrixXd> out) {
  // With b_i = exp(e_i), S = sum_i b_i and phi_i = b_i / S, the derivatives of b_i follow from
  // g_i = de_i/dz and its derivatives: b' = g b, b'' = (g' + g^2) b, b''' = (g'' + 3 g g' + g^3) b;
  // those of phi from differentiating phi S = b (Leibniz):
  // phi^(r) S = b^(r) - sum_{j<r} C(r, j) phi^(j) S^(r-j).
  const double w2 = basis.width * basis.width;
  const double two_pi = 2.0 * std::numbers::pi;
  const double kappa = 1.0 / (two_pi * two_pi * w2);
  double m = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < basis.n; ++i) {
    const double c = basis_center(basis, i);
    double e = 0.0, g = 0.0, g1 = 0.0, g2 = 0.0;
    if (basis.kind == BasisKind::Rbf) {
      const double d = z - c;
      e = -d * d / (2.0 * w2);
      g = -d / w2;
      g1 = -1.0 / w2;
    } else {
      const double a = two_pi * (z - c);
      e = kappa * (std::cos(a) - 1.0);
      g = -kappa * two_pi * std::sin(a);
      g1 = -kappa * two_pi * two_pi * std::cos(a);
      g2 = kappa * two_pi * two_pi * two_pi * std::sin(a);
    }
    out(i, 0) = e;
    if (order >= 1) out(i, 1) = g;
    if (order >= 2) out(i, 2) = g1 + g * g;
    if (order >= 3) out(i, 3) = g2 + 3.0 * g * g1 + g * g * g;
    m = std::max(m, e);
  }
  // b_i, shifted by the largest exponent (the normalisation cancels the shift), then b^(r).
  double S[4] = {0.0, 0.0, 0.0, 0.0};
  for (int i = 0; i < basis.n; ++i) {
    const double b = std::exp(out(i, 0) - m);
    out(i, 0) = b;
    for (int r = 1; r <= order; ++r) out(i, r) *= b;
    for (int r = 0; r <= order; ++r) S[r] += out(i, r);
  }
  constexpr double kBinomial[4][4] = {{1, 0, 0, 0}, {1, 1, 0, 0}, {1, 2, 1, 0}, {1, 3, 3, 1}};
  for (int i = 0; i < basis.n; ++i) {
    for (int r = 0; r <= order; ++r) {
      double v = out(i, r);
      for (int j = 0; j < r; ++j) v -= kBinomial[r][j] * out(i, j) * S[r - j];
      out(i, r) = v / S[0];
    }
  }
}

}  // namespace mpg::promp
