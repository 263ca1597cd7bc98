// SPDX-License-Identifier: Apache-2.0
// The induced grammars run (bench/suite/, mpg::suite_run; issue 23 item 5): every task of the
// suite gets a synthetic ProMP library, simulated by the example generator's robot
// (mpg::promp_sim) and learned as `mpgc promp learn` learns; its induced grammar becomes an mpg
// program with `use sequencing` and a keyword per primitive; held-out true sequences (some with
// repetitions longer than any demonstration) run for their primitives' ends as targets, and the
// produced sequence is parsed with the truth's grammar.
//
//   const promp::Library lib = suite::task_library(task);
//   const suite::TaskRun runner(task, suite::induce_task(task, demos, {}), lib);
//   for (const suite::HeldOut& h : suite::heldout_sequences(task, demos, 5, 5, 7))
//     const suite::RunCase c = runner.run(h.sequence);  // c.outcome == Outcome::InLanguage
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "bench/suite/task_suite.hpp"
#include "runtime/promp/library.hpp"
#include "runtime/value.hpp"

namespace mpg::suite {

/// How a task's synthetic library is simulated.
struct LibraryOptions {
  double reach = 1.0;      ///< goals lie in [-reach, reach] on every arm joint, rad
  double goal_sd = 0.005;  ///< spread of a primitive's end between demonstrations, rad
  double duration = 1.0;   ///< mean duration of a primitive, s
  std::uint64_t seed = 1;  ///< goals (grammar::Rng) and simulation (std::mt19937_64)
};

/// The designed goals of `task`'s primitives: row i is primitive alphabet[i]'s 7 arm joint
/// angles (rad). On every joint the goals are a random permutation of n evenly spaced values in
/// [-reach, reach] (n = alphabet size), so two primitives differ by at least 2 reach / (n − 1)
/// on every joint.
Eigen::MatrixXd task_goals(const Task& task, const LibraryOptions& options = {});

/// Where every run starts: all arm joints at 0 rad and the hand open (8 values). Every
/// primitive has one demonstration from here.
Eigen::VectorXd neutral_pose();

/// The synthetic library of `task`: one arm primitive per letter of its alphabet (7 arm joints
/// and the hand, the example categories), each learned from n + 1 simulated demonstrations that
/// start at the neutral pose and at every primitive's goal (its own included), so that its start
/// distribution covers every end: any primitive can follow any other. Learned with the example
/// libraries' options (gen::learn_options). Throws std::runtime_error when learning fails.
promp::Library task_library(const Task& task, const LibraryOptions& options = {});

/// The largest distance, in σ of the start distribution (phase 0, driven DOFs), from a
/// primitive's start mean to the end mean of any primitive or to the neutral pose: ≤ 2 means
/// that `reachable` accepts every transition (its radius is 2 σ).
double worst_transition_sigmas(const promp::Library& library);

/// A held-out true sequence; `longer` when its repetitions were forced beyond the demonstrated.
struct HeldOut {
  Sequence sequence;
  bool longer = false;
};

/// `plain` sequences drawn from the truth by grammar::sample with Rng(seed), then, for a task
/// with repetitions, `longer` draws of sample_forced with every repetition's count in
/// L_k + 1 .. 2 L_k (L_k: its longest run in `demos`), seeded with seed + 1.
std::vector<HeldOut> heldout_sequences(const Task& task, std::span<const Sequence> demos,
                                       std::size_t plain, std::size_t longer, std::uint64_t seed);

/// The targets of a sequence: key alphabet[t] ↦ the end means (phase 1) of its occurrences of
/// primitive t, in order.
runtime::Value sequence_targets(const Task& task, const promp::Library& library,
                                const Sequence& sequence);

/// What one run gave.
enum class Outcome : std::uint8_t {
  InLanguage,     ///< ok, and the truth parses the produced sequence
  Outside,        ///< ok, but outside the true language: the induced grammar over-generalises
  NotGenerated,   ///< unsatisfiable, and the induced grammar cannot parse the true sequence
  Unsatisfiable,  ///< unsatisfiable although the induced grammar parses the true sequence
  Budget,         ///< a budget (--max-depth, --max-steps, --max-open) stopped the run
  Error,          ///< any other run error
};
inline constexpr int kOutcomeCount = 6;
/// "in language", "outside", …
const char* outcome_name(Outcome outcome);

/// One run of an induced program for one held-out sequence.
struct RunCase {
  Outcome outcome = Outcome::Error;
  Sequence produced;  ///< the run's terminals (ok only)
  /// The induced grammar parses the true sequence (so a run for its targets has a derivation).
  bool truth_generated = false;
  std::string message;  ///< the run error's message (Budget, Error)
  /// The search proved the targets unsatisfiable (NotGenerated, Unsatisfiable) but its
  /// explanation pass stopped with this error, so runtime::run returned the error instead:
  /// measured by running again without the explanation (RunOptions::explain off).
  std::string explain_error;
  double seconds = 0.0;        ///< wall time of runtime::run
  std::uint64_t expanded = 0;  ///< partial derivations the search took from its queue
};

/// An induced grammar of a task as an mpg program (`use sequencing`, a keyword of its own name
/// on every primitive), compiled by the front end and lowered against the task's library.
class TaskRun {
 public:
  TaskRun(const Task& task, const Induced& induced, promp::Library library);
  ~TaskRun();
  TaskRun(const TaskRun&) = delete;
  TaskRun& operator=(const TaskRun&) = delete;

  /// The program text.
  [[nodiscard]] const std::string& source() const;
  /// The front end's or lowering's diagnostics when the program did not compile; else empty.
  [[nodiscard]] const std::string& error() const;
  /// Warnings of the front end (what `mpgc check` would print).
  [[nodiscard]] std::size_t warnings() const;
  /// Runs the program (runtime::run, seed 0, default options) from the neutral pose for the
  /// targets of `truth_sequence` and classifies the outcome; a run error is classified by a
  /// second run without the explanation (RunCase::explain_error). Needs error() empty.
  [[nodiscard]] RunCase run(const Sequence& truth_sequence) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mpg::suite
