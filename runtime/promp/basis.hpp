// SPDX-License-Identifier: Apache-2.0
// Phase-based basis functions of a ProMP (runtime/promp/, Sec. 3.2): normalised Gaussian RBFs
// for strokes, normalised von Mises functions for rhythmic movements, one block per DOF.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace mpg::promp {

/// Which family of basis functions spans one DOF's trajectory.
enum class BasisKind : std::uint8_t {
  Rbf,       ///< normalised Gaussians, centres evenly spaced on [0, 1] (strokes)
  VonMises,  ///< normalised von Mises, centres evenly spaced on the circle [0, 1) (rhythmic)
};

/// The per-DOF basis: n functions of the phase z in [0, 1] (z = t / duration).
/// The full feature matrix Phi_t is block diagonal, I_D (x) phi(z)^T, of size D x (D n).
struct Basis {
  BasisKind kind = BasisKind::Rbf;
  int n = 10;          ///< functions per DOF (>= 1)
  double width = 0.0;  ///< standard deviation of each bump, in phase units (> 0)

  friend bool operator==(const Basis&, const Basis&) = default;
};

/// A basis with the default width: the centre spacing (1/(n-1) for RBFs, 1/n for von Mises).
Basis make_basis(BasisKind kind, int n);

/// "rbf" or "von_mises".
std::string_view basis_kind_name(BasisKind kind);
/// Parses "rbf" / "von_mises"; nullopt for anything else.
std::optional<BasisKind> basis_kind_from_name(std::string_view name);

/// Describes what is wrong with a basis (n < 1, width not finite and positive); nullopt if valid.
std::optional<std::string> check_basis(const Basis& basis);

/// Centre of basis function i in phase units.
double basis_center(const Basis& basis, int i);

/// phi(z): the n normalised basis values at phase z (they sum to 1). `phi` must have size n.
void basis_values(const Basis& basis, double z, Eigen::Ref<Eigen::VectorXd> phi);

/// phi(z) and d phi / d z (per unit phase, so divide by the duration for d/dt).
/// Both outputs must have size n.
void basis_values_and_derivatives(const Basis& basis, double z, Eigen::Ref<Eigen::VectorXd> phi,
                                  Eigen::Ref<Eigen::VectorXd> dphi);

/// phi(z) and its phase derivatives up to `order` (0 to 3): column r of `out` (n x (order + 1))
/// is d^r phi / d z^r, per unit phase^r (divide by duration^r for d^r/dt^r). The paper's
/// Psi-dot is column 1 over the duration.
void basis_derivatives(const Basis& basis, double z, int order, Eigen::Ref<Eigen::MatrixXd> out);

/// The per-DOF design matrix: row k is phi(phases[k])^T, size phases.size() x n.
template <class Phases>
Eigen::MatrixXd basis_matrix(const Basis& basis, const Eigen::MatrixBase<Phases>& phases) {
  Eigen::MatrixXd out(phases.size(), basis.n);
  Eigen::VectorXd phi(basis.n);
  for (Eigen::Index k = 0; k < phases.size(); ++k) {
    basis_values(basis, static_cast<double>(phases(k)), phi);
    out.row(k) = phi.transpose();
  }
  return out;
}

}  // namespace mpg::promp
