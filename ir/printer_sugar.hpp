// SPDX-License-Identifier: Apache-2.0
// The rules as written with repetition, options and groups (ir/): Program::sugar checked against
// the grammar, and the text of each written alternative, for the canonical printer.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "ir/program.hpp"

namespace mpg::ir {

/// 1 - p rounded to 15 significant digits, so that `a?[0.7]` leaves `a` out with 0.3 and not
/// 0.30000000000000004; the front end and this printer compute the left-out factor with it.
double complement_probability(double p);

/// ln ρ of one rule's productions rounded for people: every ρ becomes a multiple of 10^-d that
/// is ≥ 10^-d, and the multiples sum to exactly 10^d (floors, then the missing units to the
/// largest remainders), so each prints with at most d significant digits and the rule sums to 1
/// within the rounding of one division. d = `digits` (in 1..15), raised only when the rule has
/// more than 10^d productions.
std::vector<double> rounded_rule_log_probs(std::span<const double> log_probs, int digits);

/// Rounds every probability `program` prints to multiples of 10^-digits, each rule still
/// summing to 1: the plain rules by rounded_rule_log_probs; when the rules are printed as
/// written (SugarView), the written numbers instead (each rule's written ρ together, each `?`
/// and `*` probability on its own, within (0, 1)), and the expansions recomputed from them as
/// the front end computes them, so the sugar stays and prints the rounded numbers.
void round_probabilities(Program& program, int digits);

/// Records as `X+` every rule of the shape X_PLUS -> X X_PLUS (p) | X (1 - p) (no blocks, not
/// the start) where other rules use it, so the printer writes `X+[p]` there and leaves the rule
/// out (the inducer's repetitions). Puts the recursive production first. Leaves Program::sugar
/// empty when there is no such rule or the program already has sugar.
void sugar_repetitions(Program& program);

/// Program::sugar, when it still describes every rule of the grammar: the rules as the compiler
/// made them from the text, or re-estimated by `mpgc fit` as long as the sugar can express the
/// new probabilities. Otherwise (the inducer rebuilt the rules, or a fit gave two `?` of one
/// alternative probabilities that are no longer a product) it is inactive and the printer writes
/// the plain rules, generated ones included.
class SugarView {
 public:
  explicit SugarView(const Program& program);

  /// Whether the rules are printed as written.
  [[nodiscard]] bool active() const { return active_; }
  /// Whether rule `r` was generated: printed inside the alternatives that use it, not alone.
  [[nodiscard]] bool hidden(std::size_t r) const;

  /// One written alternative: its first production (whose block and range it prints) and its
  /// right-hand side with the probability, such as `a+[0.5] b (1.0)`.
  struct Line {
    std::uint32_t production = 0;
    std::string text;
  };
  /// The written alternatives of rule `r`.
  [[nodiscard]] std::vector<Line> lines(std::size_t r) const;

  /// ln ρ and the probability of each `?`/`*` item of one written alternative.
  struct Resolved {
    double log_rho = 0.0;
    std::vector<double> present;
  };
  /// The written alternatives of rule `r` with the probabilities the rules hold (when active).
  [[nodiscard]] const std::vector<Resolved>& resolved(std::size_t r) const { return resolved_[r]; }

 private:
  bool match(std::size_t r);
  bool match_alternative(const Rule& rule, const SugarAlternative& a, Resolved& out) const;
  bool match_repeat(const SugarItem& item, double present) const;
  [[nodiscard]] std::string items(std::size_t r, std::size_t a) const;

  const Program& p_;
  std::vector<const SugarRule*> sugar_;          // per grammar rule
  std::vector<std::size_t> rule_of_;             // symbol ↦ its rule, or SIZE_MAX
  std::vector<std::vector<Resolved>> resolved_;  // per rule, per written alternative
  bool active_ = false;
};

}  // namespace mpg::ir
