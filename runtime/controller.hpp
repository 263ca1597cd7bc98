// SPDX-License-Identifier: Apache-2.0
// What a robot controller gets from a run (runtime/): joint names mapped from the library's
// DOFs, a JointTrajectory-shaped JSON on the global time grid, per-joint limits (position,
// velocity, acceleration, jerk) checked on the executed plan, and the slow-down by phase time
// scaling that fits a plan into them. Formats: docs/runtime.md ("A controller's trajectory").
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ir/expected.hpp"
#include "runtime/builtins.hpp"
#include "runtime/executable.hpp"
#include "runtime/state.hpp"
#include "runtime/trajectory.hpp"

namespace mpg::runtime {

/// Which DOFs a controller gets, in which order, under which joint names.
struct JointMap {
  std::vector<std::string> names;  ///< joint names, in output order
  std::vector<int> dofs;           ///< the library DOF of each joint
};

/// Every DOF of the library under its own name.
JointMap default_joint_map(const Executable& exe);

/// Reads a joint-name file: one `DOF JOINT` pair per line (a library DOF name, then the
/// controller's joint name), `#` to the end of a line is a comment. Only the listed DOFs are
/// output, in the file's order. Errors: `path:line:col: message` (an unknown or repeated DOF, a
/// repeated joint, a missing name or extra text).
Expected<JointMap> parse_joint_map(std::string_view text, const std::string& path,
                                   const Executable& exe);

/// The limits of one joint: position range (units), and bounds on |velocity| (units/s),
/// |acceleration| (units/s^2) and, optionally, |jerk| (units/s^3).
struct JointLimit {
  double position_lo = -std::numeric_limits<double>::infinity();
  double position_hi = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();
  double acceleration = std::numeric_limits<double>::infinity();
  double jerk = std::numeric_limits<double>::infinity();
};

/// Per library DOF (nullopt: unlimited).
struct JointLimits {
  std::vector<std::optional<JointLimit>> dofs;
};

/// Reads a limits file: one joint per line, `NAME position LO HI velocity V acceleration A
/// [jerk J]` (keywords in any order; position, velocity and acceleration are required). NAME is
/// a library DOF or a joint name of `map`. `#` starts a comment. Errors: `path:line:col: …`.
Expected<JointLimits> parse_limits(std::string_view text, const std::string& path,
                                   const Executable& exe, const JointMap& map);

/// The first sample where the plan leaves its limits.
struct LimitViolation {
  int dof = 0;
  std::string joint;      ///< joint name (from the map, else the DOF name)
  std::string quantity;   ///< "position", "velocity", "acceleration" or "jerk"
  double time = 0.0;      ///< s from the start of the plan
  std::size_t index = 0;  ///< primitive index in the sequence
  std::string primitive;
  double value = 0.0;  ///< the sampled value (units/s^r)
  double limit = 0.0;  ///< the bound it exceeds
};

/// "joint panda_joint4 exceeds its acceleration limit: 21.3 > 15 rad/s^2 at t = 4.318 s in
/// give_screw (primitive 7)".
std::string format_violation(const LimitViolation& v);

/// Checks the executed plan of `tree` on the global grid of period dt (seconds; peaks between
/// samples are not seen) against `limits`: positions, velocities and accelerations from the
/// basis derivatives, jerk from the third derivative. The earliest violation, or nullopt.
std::optional<LimitViolation> check_limits(const Executable& exe, const TreeNode& tree,
                                           const JointLimits& limits, const JointMap& map,
                                           double dt);

/// The result of fitting a plan into its limits by phase time scaling.
struct LimitFit {
  double factor = 1.0;  ///< the speed factor applied (<= 1): every duration divided by it
  TreePtr tree;         ///< the slowed plan (the same path)
};

/// Slows the executed plan of `tree` uniformly until it respects `limits` on the grid: with
/// every duration divided by s, velocities scale by s, accelerations by s^2 and jerks by s^3
/// and the path stays (runtime/transitions.hpp conditions in phase units), so s is the least of
/// 1, V / |v|max, sqrt(A / |a|max) and cbrt(J / |j|max) over the joints (then checked, and
/// lowered by 0.1% steps while a sample still exceeds a bound). A position outside its range
/// cannot be fixed by time: an error names it.
Expected<LimitFit> fit_limits(const Executable& exe, const TreePtr& tree, const JointLimits& limits,
                              const JointMap& map, double dt);

/// JointTrajectory-shaped JSON (ROS 2 trajectory_msgs/JointTrajectory): `joint_names` and
/// `points`, each with `positions`, `velocities`, `accelerations` (the map's joints, units,
/// units/s, units/s^2) and `time_from_start` as {"sec", "nanosec"}. One line and a newline.
std::string joint_trajectory_json(const Trajectory& traj, const JointMap& map);

/// Reads a `--speed` value into `speed` and `speeds` (RunSettings): `F` multiplies every
/// primitive's phase rate, `PRIMITIVE=F` one primitive's (F finite and > 0; PRIMITIVE a
/// terminal bound to a library primitive).
Expected<void> parse_speed(std::string_view text, const Executable& exe, double& speed,
                           std::vector<std::pair<std::string, double>>& speeds);

/// What a controller asks of a run's plan (`mpgc run --joints --limits --fit-limits
/// --joint-trajectory`, Program.run's `joints`, `limits`, `fit_limits`).
struct ControllerRequest {
  std::string joints;             ///< joint-name file (empty: every DOF under its own name)
  std::string limits;             ///< limits file (empty: none)
  bool fit_limits = false;        ///< slow the plan down until it respects the limits
  double dt = 0.01;               ///< the global grid, s
  bool joint_trajectory = false;  ///< make the JointTrajectory JSON
};

/// The plan as the controller gets it.
struct ControllerPlan {
  TreePtr tree;         ///< the executed plan, slowed by `factor`
  double factor = 1.0;  ///< the speed factor --fit-limits applied (1: none)
  JointMap joints;      ///< the joints of the output
  std::string json;     ///< the JointTrajectory JSON (when asked for)
};

/// Reads the files of `request`, checks the plan of `tree` against the limits (an error names
/// the joint, the time and the primitive of the first violation) or fits it into them, and
/// writes the JointTrajectory JSON. Errors name the file and position, or the violation.
Expected<ControllerPlan> controller_plan(const Executable& exe, const TreePtr& tree,
                                         const ControllerRequest& request);

}  // namespace mpg::runtime
