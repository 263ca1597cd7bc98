// SPDX-License-Identifier: Apache-2.0
// Phase-based basis functions (runtime/promp/): evaluation of the normalised RBF / von Mises
// features phi(z) and their phase derivatives, used by Eq. 1-7.
#include "runtime/promp/basis.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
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

}  // namespace mpg::promp
