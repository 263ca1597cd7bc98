// SPDX-License-Identifier: Apache-2.0
// The executed trajectory of a run (runtime/): the sequence's primitives laid end to end in
// time, sampled on one uniform global grid with positions, velocities and accelerations from
// the basis derivatives (not finite differences) and the joint-space band of each DOF.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "runtime/executable.hpp"
#include "runtime/promp/promp.hpp"
#include "runtime/state.hpp"

namespace mpg::runtime {

/// The plan as a function of time t in [0, duration()] seconds. Primitive k runs its executed
/// ProMP (runtime/transitions.hpp) from t_k = sum_{j<k} (1 - z0_j) T_j for (1 - z0_k) T_k
/// seconds at phase z = z0_k + (t - t_k) / T_k, where z0_k is 0 but for a re-planned current
/// primitive (its phase); the DOFs it does not drive are held at its start, at rest.
/// Not thread-safe (one scratch workspace); cheap to make.
class PlanSampler {
 public:
  PlanSampler(const Executable& exe, const TreeNode& tree);

  [[nodiscard]] double duration() const { return duration_; }
  [[nodiscard]] std::size_t segments() const { return segments_.size(); }
  /// Start time of primitive k, seconds.
  [[nodiscard]] double segment_start(std::size_t k) const { return segments_[k].t0; }
  /// The primitive running at time t: the last one starting at or before t (clamped).
  [[nodiscard]] std::size_t segment_at(double t) const;

  /// The state at time t on primitive k: derivatives 0 … order (at most 3) in the columns of
  /// `out` (D x (order + 1): units, units/s, units/s^2, units/s^3).
  void sample(std::size_t k, double t, int order, Eigen::Ref<Eigen::MatrixXd> out);
  /// The standard deviation of each DOF's position at time t on primitive k (Eq. 5: the
  /// marginal of the conditioned ProMP, Sigma_obs included), 0 on held DOFs. Units, size D.
  void band(std::size_t k, double t, Eigen::Ref<Eigen::VectorXd> sigma);

 private:
  struct Segment {
    const promp::ProMP* promp = nullptr;
    const std::vector<int>* dofs = nullptr;  ///< driven DOFs
    Eigen::VectorXd held;                    ///< positions of the held DOFs (the start)
    std::vector<bool> driven;                ///< per DOF
    double t0 = 0.0;                         ///< start time, s
    double z0 = 0.0;  ///< the phase it starts at (the current primitive's when re-planning)
  };
  std::vector<Segment> segments_;
  double duration_ = 0.0;
  int n_dofs_ = 0;
  Eigen::MatrixXd phi_;  ///< n x 4 scratch: the basis and its phase derivatives
  Eigen::VectorXd tmp_;  ///< n scratch
};

/// The times of the global grid: t_i = i dt for i = 0, 1, … while t_i <= duration (within
/// 1e-9 dt), then `duration` itself if it is not on the grid. Seconds.
std::vector<double> time_grid(double duration, double dt);

/// The trajectory of a produced sequence on the global grid of period dt.
struct Trajectory {
  std::vector<double> t;              ///< seconds from the start of the sequence
  std::vector<int> segment;           ///< index of the primitive in the sequence, per sample
  Eigen::MatrixXd mean;               ///< samples x D positions (the conditioned mean), units
  Eigen::MatrixXd velocity;           ///< samples x D, units/s
  Eigen::MatrixXd acceleration;       ///< samples x D, units/s^2
  Eigen::MatrixXd sigma;              ///< samples x D, standard deviation (band), units
  std::vector<double> segment_start;  ///< start time of each primitive, seconds
  std::vector<double> jumps;          ///< max-abs jump at each transition (k -> k+1)
  double duration = 0.0;              ///< seconds
};

/// Samples the plan on time_grid(duration, dt) (one grid for the whole sequence; a sample on a
/// transition belongs to the primitive that starts there). With `bands` false, `sigma` stays
/// empty (a controller needs no band; it is the costly part).
Trajectory build_trajectory(const Executable& exe, const TreeNode& tree, double dt,
                            bool bands = true);

}  // namespace mpg::runtime
