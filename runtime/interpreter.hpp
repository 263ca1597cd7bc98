// SPDX-License-Identifier: Apache-2.0
// The statement machine of the runtime (internal to runtime/): frames, statements, expressions
// and builtin calls of one production, shared by the best-first derivation search (search.cpp)
// and by the explanation of an unsatisfiable run, which evaluates every production of a
// non-terminal recursively to say why each one failed (interpreter.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "runtime/builtins.hpp"
#include "runtime/runtime.hpp"

namespace mpg::runtime {

/// splitmix64-derived position of occurrence `occ` in the use of production `code` at
/// position `pos` (the explanation's memo key).
std::uint64_t child_position(std::uint64_t pos, std::uint32_t code, std::uint32_t occ);

/// The repeating cycle at the innermost end of a trace of evaluation points (outermost first),
/// for budget errors: " (the cycle POURS -> POURS repeats 199 times; …)", or "" when the
/// trace does not repeat.
std::string cycle_text(const std::vector<std::pair<SourceRange, std::string>>& trace);

/// Runs the statements of productions in frames. One per run; not thread-safe.
class Interpreter {
 public:
  Interpreter(const Executable& exe, State& st, const RunOptions& opts)
      : exe_(exe), st_(st), opts_(opts) {}

  /// Binds the start parameters (given, else default); false and `error` set when one has
  /// neither.
  bool bind_params(std::string& error);

  /// A fresh frame for production `c`: the left-hand side's inherited and threaded slots from
  /// `incoming` (null: defaults), every other slot at its initial value.
  [[nodiscard]] Frame make_frame(const Code& c, const Value* incoming) const;
  /// Copies result set `rs` of occurrence `occ` into `f`: its synthesized and threaded values
  /// and its subtree.
  void apply(const Code& c, Frame& f, std::uint32_t occ, const ResultSet& rs) const;
  /// The result set of a production that ran to its end in `f`.
  [[nodiscard]] ResultSet result_of(std::uint32_t cid, const Frame& f) const;
  /// Executes one statement that is not the Eval of a non-terminal; false when an assert
  /// failed (recorded in `failures` when given).
  bool exec(const Code& c, std::uint32_t cid, const Instr& in, Frame& f,
            std::vector<Failure>* failures);
  /// exec, where a value error of the alternative (EvalError::fails_alternative) fails the
  /// statement like a false assert, recorded in `failures` (unless the run is strict).
  bool exec_or_fail(const Code& c, std::uint32_t cid, const Instr& in, Frame& f,
                    std::vector<Failure>* failures);
  /// Counts one step against the step budget; throws EvalError past it.
  void step(SourceRange r);
  /// Appends one JSON line to the --log sink (when set).
  void log_event(const char* event, const std::string& symbol, const Code& c, int depth,
                 const Frame* f);

  /// Explanation mode: every producible production of `sym` from `incoming`, each with its
  /// first successful combination, in the seeded weighted order; failures go to `why`.
  std::vector<ResultSet> evaluate(ir::SymbolId sym, const Value* incoming, std::uint64_t pos,
                                  int depth, Explanation* why);
  /// Explanation mode: runs one production with chronological backtracking over its Eval
  /// points.
  bool run_code(const Code& c, std::uint32_t cid, Frame& f, std::uint64_t pos, int depth,
                std::vector<Failure>* failures);

  /// The stack of evaluation points (innermost last), for run errors.
  std::vector<std::pair<SourceRange, std::string>> trace_;
  std::uintptr_t stack_base_ = 0;
  std::size_t stack_budget_ = 0;
  std::size_t leftover_ = SIZE_MAX;  ///< fewest targets left by an empty_all/none_left attempt

 private:
  Value* lvalue(const Code& c, std::uint32_t id, Frame& f);
  Value eval(const Code& c, std::uint32_t id, Frame& f);
  Value eval_binary(const Node& n, Value a, Value b);
  Value call(const Code& c, const Node& n, Frame& f);
  [[nodiscard]] std::string position(SourceRange r) const;

  const Executable& exe_;
  State& st_;
  const RunOptions& opts_;
  std::vector<Value> params_;
  std::string detail_;
};

}  // namespace mpg::runtime
