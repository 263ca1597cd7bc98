// SPDX-License-Identifier: Apache-2.0
// The simulated robot of the example data generator (tools/gen_promp_data/, mpg::promp_sim): a
// 7-DOF arm with a 1-DOF hand that moves by minimum jerk from where it is to a primitive's goal,
// and the learning settings of the example libraries. Shared by gen_promp_data and the suite's
// synthetic libraries (bench/suite/suite_run.hpp).
#pragma once

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "runtime/promp/learn.hpp"
#include "runtime/promp/segments.hpp"

namespace mpg::gen {

/// How one primitive moves the simulated robot: the arm (DOFs 0..6) or the hand (DOF 7).
struct PrimitiveSpec {
  bool arm = true;        ///< moves the arm (else the hand)
  Eigen::VectorXd goal;   ///< arm: 7 joint angles (rad); hand: 1 closure in [0, 1]
  double goal_sd = 0.0;   ///< per-demonstration spread of the goal (rad or closure)
  double duration = 2.0;  ///< mean duration, s
  Eigen::VectorXd bump;   ///< arm only: mid-course offset amplitude per joint (rad)
};

inline constexpr int kDofs = 8;          ///< 7 arm joints and the hand
inline constexpr double kRate = 25.0;    ///< sampling rate of the segments, Hz
inline constexpr double kNoise = 0.002;  ///< observation noise sd, rad / closure
inline constexpr int kBasis = 8;         ///< RBFs per DOF in the example libraries
inline constexpr int kArmCategory = 0;   ///< index of "arm" in categories()
inline constexpr int kHandCategory = 1;  ///< index of "hand" in categories()

/// "arm_1" … "arm_7", "hand".
const std::vector<std::string>& dof_names();

/// The categories of the example libraries: arm (DOFs 0..6, threshold 0.5 rad/s) and hand
/// (DOF 7, threshold 0.3 closure/s), as examples/*/categories.json define them.
std::vector<promp::Category> categories();

/// What the example libraries are learned with (`mpgc promp learn --basis rbf:8`).
promp::LearnOptions learn_options();

/// Minimum-jerk profile s ↦ 10 s³ − 15 s⁴ + 6 s⁵ on [0, 1].
double min_jerk(double s);

/// Simulates primitive `name` from `state` (kDofs values): its goal drawn around spec.goal, its
/// duration around spec.duration (±8 %, clamped to ±20 %), a mid-course bump and observation
/// noise. Returns the segment (time from `clock`, s) and advances `state` to the goal and `clock`
/// by the duration. An arm primitive holds the hand, a hand primitive holds the arm.
promp::Segment simulate(const std::string& name, const PrimitiveSpec& spec, Eigen::VectorXd& state,
                        double& clock, std::mt19937_64& rng);

}  // namespace mpg::gen
