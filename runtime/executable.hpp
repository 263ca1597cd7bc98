// SPDX-License-Identifier: Apache-2.0
// The lowered, immutable form of an ir::Program (runtime/): enum-tagged expression nodes and
// statements with resolved slots, builtins bound to function pointers, terminals bound to ProMP
// library primitives. Built once by runtime::lower(); runs read it through runtime::State.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ir/diagnostics.hpp"
#include "ir/program.hpp"
#include "runtime/promp/library.hpp"
#include "runtime/value.hpp"

namespace mpg::runtime {

class CallContext;
/// A builtin: reads its arguments from the context, returns its value (None for void).
using BuiltinFn = Value (*)(CallContext& ctx);

/// Expression opcodes. Arithmetic and comparisons mirror ir::BinaryOp; Const holds a prebuilt
/// Value, so literals (and constant lists and maps) are never rebuilt at run time.
enum class Op : std::uint8_t {
  Const,
  Attr,
  Var,
  Param,
  Symbol,
  Call,
  List,
  Map,
  Index,
  Neg,
  Not,
  Add,
  Sub,
  Mul,
  Div,
  Mod,
  Eq,
  Ne,
  Lt,
  Le,
  Gt,
  Ge,
  And,
  Or,
  In,
  NotIn,
  Cond,
};

/// One expression node. `a` is the frame slot (Attr), local slot (Var), parameter index (Param),
/// occurrence (Symbol) or builtin index (Call).
struct Node {
  Op op = Op::Const;
  std::uint32_t a = 0;
  std::vector<std::uint32_t> args;  ///< node ids
  Value constant;                   ///< Const
  SourceRange range;
};

enum class InstrOp : std::uint8_t { Assign, Let, Assert, For, Eval, Expr };

/// One statement. `target`/`value` are node ids; `index` is the local (Let, For) or occurrence
/// (Eval).
struct Instr {
  InstrOp op = InstrOp::Expr;
  std::uint32_t target = UINT32_MAX;
  std::uint32_t value = UINT32_MAX;
  std::uint32_t index = 0;
  std::vector<std::uint32_t> body;  ///< For: instruction ids
  SourceRange range;
};

/// One production (or the start block) ready to run: its occurrences, their first slots, and
/// its top-level instructions (Eval points appear only at the top level).
struct Code {
  ir::SymbolId lhs = ir::kNoSymbol;       ///< kNoSymbol for the start block
  int alternative = 0;                    ///< index among the productions of lhs
  double probability = 1.0;               ///< rho
  double log_prob = 0.0;                  ///< ln rho, nats
  std::vector<ir::SymbolId> occurrences;  ///< [lhs, rhs_1, …]; [kNoSymbol, S] for the start
  std::vector<std::uint32_t> offset;      ///< first slot of each occurrence
  std::uint32_t slot_count = 0;
  std::uint32_t local_count = 0;
  std::vector<std::uint32_t> top;  ///< instruction ids in order
  SourceRange range;
  std::string label;  ///< "MOVE -> pick_far TO", for trees and explanations
  /// Search bounds (runtime/bounds.hpp): entry i is the sum over the non-terminal Eval points
  /// at top index >= i of ln Z (inside mass) or ln V (Viterbi probability) of their symbol,
  /// nats; size top.size() + 1.
  std::vector<double> rest_inside, rest_viterbi;
};

/// A bound builtin.
struct Builtin {
  std::string name;
  BuiltinFn fn = nullptr;
  std::vector<bool> inout;     ///< per parameter: the argument is an l-value
  std::vector<bool> symbolic;  ///< per parameter: the argument is a symbol occurrence
};

/// What the runtime knows about one symbol.
struct SymbolInfo {
  std::string name;
  bool terminal = false;
  std::vector<std::uint32_t> productions;  ///< Code ids, in source order
  std::vector<Value> initial;              ///< initial slot values (defaults, terminal values)
  std::vector<ir::AttrKind> kinds;         ///< per attribute slot
  int keywords_slot = -1;                  ///< attribute index of `keywords`, for trees
  int targets_slot = -1;     ///< attribute index of the threaded `targets` (non-terminals)
  int transition_slot = -1;  ///< attribute index of the threaded `transition` (non-terminals)
  int endpoint_slot = -1;    ///< attribute index of the extern `endpoint`
  const promp::ProMP* primitive = nullptr;  ///< bound library primitive (terminals)
  /// DOFs the primitive drives: the union of its categories' DOFs (all DOFs when it has none).
  std::vector<int> dofs;
  std::vector<std::string> categories;  ///< names of its categories
};

/// How many terminals with each target key one derivation can contain, for the search's
/// pruning of partial derivations that can no longer hand over exactly the targets left
/// (docs/runtime.md, "Search"). Empty `keys` when the program does not make targets a contract
/// (it uses no `sequencing`, or its start block asserts no `empty_all`).
struct TargetBounds {
  static constexpr std::int64_t kUnbounded = INT64_MAX / 4;
  std::vector<std::string> keys;  ///< sorted
  /// [key][symbol]: the fewest and the most terminals with that keyword in one derivation of
  /// the symbol (kUnbounded: a recursion repeats them). One entry more than `keys`: the last
  /// counts the keywords of all terminals (the targets of all keys together).
  std::vector<std::vector<std::int64_t>> min, max;
  /// [key][code][i]: the same, summed over the occurrences Eval'd at top index >= i.
  std::vector<std::vector<std::vector<std::int64_t>>> rest_min, rest_max;
};

/// The immutable program of the runtime. Holds pointers to the ir::Program and the library it
/// was lowered from; both must outlive it.
struct Executable {
  const ir::Program* program = nullptr;
  const promp::Library* library = nullptr;  ///< may be null (non-ProMP grammars)
  std::vector<SymbolInfo> symbols;          ///< by SymbolId
  std::vector<Code> codes;                  ///< productions, then the start block (last)
  std::uint32_t start_code = 0;
  ir::SymbolId start_symbol = ir::kNoSymbol;
  std::vector<Node> nodes;
  std::vector<Instr> instrs;
  std::vector<Builtin> builtins;  ///< by ir::FunctionId
  std::vector<std::string> param_names;
  std::vector<ir::TypeId> param_types;
  std::vector<std::optional<Value>> param_defaults;  ///< nullopt: no default
  int n_dofs = 0;                                    ///< D of the library (0 without one)
  /// Per symbol: ln Z, the total probability of its finite derivations (the least fixed point
  /// of Z_A = sum_p rho_p prod_B Z_B), and ln V, the probability of its most probable derivation;
  /// 0 for terminals, -inf for a symbol with no finite derivation. Nats.
  std::vector<double> log_inside, log_viterbi;
  TargetBounds target_bounds;
  std::vector<std::string> dof_names;

  /// The index of start parameter `name`, or -1.
  [[nodiscard]] int param_index(std::string_view name) const;
};

/// Lowers `program` (checked, with Eval points) and binds it to `library` (may be null).
/// Reports, with positions: an unknown extern builtin or extern attribute, a terminal without a
/// library primitive (at its declaration), a point literal whose size is not the library's DOF
/// count, and a cycle of non-terminals that evaluate each other before anything can fail (left
/// recursion: a run never terminates), as an error or, with `endless_is_error` false (`mpgc
/// check`: the grammar may be meant for parsing only), as a warning. Returns nullopt when any
/// error was reported.
std::optional<Executable> lower(const ir::Program& program, const promp::Library* library,
                                Diagnostics& diagnostics, bool endless_is_error = true);

}  // namespace mpg::runtime
