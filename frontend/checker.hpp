// SPDX-License-Identifier: Apache-2.0
// Stage 2 of the front end (frontend/): semantic analysis of the parsed files and lowering into
// ir::Program. Internal to frontend/; callers use frontend.hpp.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "frontend/ast.hpp"
#include "frontend/frontend.hpp"
#include "ir/diagnostics.hpp"
#include "ir/names.hpp"
#include "ir/program.hpp"

namespace mpg::frontend {

/// The main file and the modules it uses, in the order their declarations apply.
struct ParsedProgram {
  ast::File main;
  std::vector<ast::File> modules;  ///< module k is ModuleId k + 1
  bool sugar = false;              ///< desugar() found repetitions, options or groups
};

/// Checks everything and lowers it. Reports every semantic error of the run; returns the program
/// only when there were none.
std::optional<ir::Program> check(const ParsedProgram& parsed, const CompileOptions& options,
                                 Diagnostics& diagnostics);

/// Definite assignment (docs/language.md, "Definite assignment"): every read of a synthesized
/// attribute without a default must follow its assignment on every path; a read of a child's
/// needs every production of the child to assign it. Errors at the read, notes at the
/// declaration and at a production that leaves it unassigned.
void check_definite_assignment(const ir::Program& program, Diagnostics& diagnostics);

/// A production that names an undefined symbol (kept with its defined symbols only): its rule
/// and index there, the did-you-mean candidates of its undefined symbols, and the index of the
/// first undefined symbol's error among the stored diagnostics (or npos).
struct BrokenProduction {
  std::size_t rule;
  std::size_t production;
  std::vector<ir::SymbolId> guesses;
  std::size_t diagnostic;
};

/// Warns about rules unreachable from the start symbol and reports unproductive rules
/// (`written`: per rule, written by the user rather than generated from sugar). The undefined
/// symbols are the root cause: a rule that is unreachable only because an undefined symbol is
/// not its did-you-mean candidate, or unproductive only because a `broken` production does not
/// count, is not reported; the first stored undefined-symbol error gets a note naming them.
void check_reachable_productive(const ir::Program& program, const std::vector<bool>& written,
                                const std::vector<BrokenProduction>& broken,
                                Diagnostics& diagnostics);

/// One access of a statement to an attribute or symbol of an occurrence, for scheduling.
struct Access {
  enum Kind : std::uint8_t { ReadResult, WriteInput, Producible } kind;
  std::uint32_t occurrence;
  std::uint32_t statement;  ///< index of the top-level statement it belongs to
  SourceRange range;
  ir::AttrId attr = 0;  ///< the attribute, for ReadResult and WriteInput
};

/// What the statements of one scope (production, start block or scheme instance) may refer to.
struct Scope {
  std::vector<ir::SymbolId> occurrences;  ///< [lhs or none, rhs…]
  std::vector<std::uint32_t> attr_offset;
  /// Scheme instance: the two variable names and the occurrence `symbol_var` stands for.
  const ast::Scheme* scheme = nullptr;
  std::uint32_t scheme_target = 0;
  bool start_block = false;
  const std::vector<ir::Param>* params = nullptr;
  /// Template mode: lower without types or slots (a scheme body kept for the printer).
  bool template_mode = false;

  struct Local {
    std::string name;
    ir::TypeId type;
    std::uint32_t slot;
  };
  std::vector<Local> locals;
  std::uint32_t local_count = 0;
  /// The top-level lets of the block (statement index, name, where), for "read before its let".
  struct LetAt {
    std::uint32_t statement;
    std::string name;
    SourceRange range;
  };
  std::vector<LetAt> lets;
  std::vector<Access> accesses;
  std::uint32_t statement = 0;
};

/// Types and lowers expressions and statements of one scope into the program's arenas.
class StatementLowering {
 public:
  StatementLowering(ir::Program& program, Diagnostics& diagnostics)
      : program_(program), diagnostics_(diagnostics) {}

  /// Lowers a top-level statement list; scope.statement is advanced per statement.
  std::vector<ir::StmtId> lower_block(const std::vector<ast::Stmt>& stmts, Scope& scope);
  /// Lowers a constant expression (defaults, terminal values) against an expected type.
  ir::ExprId lower_constant(const ast::Expr& e, ir::TypeId expected);
  /// Resolves an ast type; reports unknown names. `symbols_ok` allows terminal/nonterminal.
  ir::TypeId resolve_type(const ast::Type& t, bool symbols_ok);

 private:
  ir::StmtId lower_stmt(const ast::Stmt& s, Scope& scope, int depth);
  ir::ExprId lower_expr(const ast::Expr& e, Scope& scope, bool as_argument = false);
  ir::ExprId lower_call(const ast::Expr& e, Scope& scope);
  ir::ExprId lower_name(const ast::Expr& e, Scope& scope, bool as_argument);
  ir::ExprId lower_member(const ast::Expr& e, Scope& scope);
  /// List and map literals, `not` and unary minus (frontend/lower_forms.cpp).
  ir::ExprId lower_collection(const ast::Expr& e, Scope& scope);
  ir::ExprId lower_unary(const ast::Expr& e, Scope& scope);
  ir::ExprId lower_binary(const ast::Expr& e, Scope& scope);
  /// `if C then A else B` (frontend/lower_forms.cpp).
  ir::ExprId lower_cond(const ast::Expr& e, Scope& scope);
  /// The result type of a call of min, max, range, append or remove (frontend/lower_forms.cpp),
  /// or kErrorType after reporting why the arguments do not fit.
  ir::TypeId pure_builtin_type(const ast::Expr& e, const std::vector<ir::ExprId>& args,
                               const Scope& scope);
  ir::ExprId lower_attr(const ast::Expr& e, std::uint32_t occurrence, Scope& scope);
  /// Lowers the left of `=` or an inout argument: its root attribute is written, not read.
  ir::ExprId lower_target(const ast::Expr& e, Scope& scope);
  ir::ExprId index_of(const ast::Expr& e, ir::ExprId object, ir::ExprId index);
  /// The occurrence an expression names (`A`, `A[2]`, a scheme variable), or nullopt.
  std::optional<std::uint32_t> occurrence_of(const ast::Expr& e, Scope& scope, bool report);
  bool is_lvalue(ir::ExprId e) const;
  /// Reports `e`, a name unknown here, when it is a start parameter read outside the start block.
  bool report_start_param(const ast::Expr& e, const Scope& scope);
  void note_write(ir::ExprId target, Scope& scope);
  ir::ExprId error_expr(SourceRange r);
  ir::ExprId make(ir::ExprKind kind, ir::TypeId type, SourceRange r);

 public:
  /// `A`, `A[2]` or the scheme variable naming an occurrence, for messages and printing.
  std::string occurrence_name(std::uint32_t occurrence, const Scope& scope) const;

 private:
  ir::Program& program_;
  Diagnostics& diagnostics_;
  bool writing_target_ = false;
};

/// Whether `name` is one of the pure builtins min, max, range, append and remove.
bool is_pure_builtin(std::string_view name);

/// The suggestion for a misspelt name (ir/names.hpp, shared with the demonstrations reader).
using ir::closest_name;

/// Calls `visit(x)` for every attribute read (an ExprKind::Attr node `x`) in expression `id`,
/// children before their siblings' subtrees are done, with an explicit stack (no recursion).
template <class Visit>
void for_each_attr_read(const ir::Program& program, ir::ExprId id, Visit&& visit) {
  std::vector<ir::ExprId> work{id};
  while (!work.empty()) {
    const ir::ExprId e = work.back();
    work.pop_back();
    if (e == ir::kNoExpr) continue;
    const ir::Expr& x = program.exprs[e];
    for (ir::ExprId a : x.args) work.push_back(a);
    if (x.kind == ir::ExprKind::Attr) visit(x);
  }
}

}  // namespace mpg::frontend

namespace mpg::frontend {

/// Everything needed to build the statement block of one production or of the start block.
struct BlockInput {
  std::vector<ir::SymbolId> occurrences;       ///< [lhs (kNoSymbol for start), rhs…]
  std::vector<SourceRange> occurrence_ranges;  ///< where each occurrence is written
  const std::vector<ast::Stmt>* written = nullptr;
  bool start_block = false;
  const std::vector<ir::Param>* params = nullptr;
};

/// The implied copy rules of a production's threaded attributes (frontend/threading.cpp), per
/// occurrence: the copies into it, placed right before its Eval, and the copy of its result
/// back into the left-hand side, placed right after its Eval.
struct ImpliedCopies {
  std::vector<std::vector<ir::StmtId>> before_eval;
  std::vector<std::vector<ir::StmtId>> after_eval;
};

/// Builds the implied copies of one production whose written and scheme statements are
/// `explicit_stmts`: an assignment `X.t = …` among them replaces the implied copy into X.t.
ImpliedCopies implied_copies(ir::Program& program, const BlockInput& input,
                             const ir::FrameLayout& layout,
                             const std::vector<const std::vector<ir::StmtId>*>& explicit_stmts);

/// Where a statement of Block::executed comes from, for the flow checks.
struct StmtOrigin {
  enum Kind : std::uint8_t { Written, Scheme, Implied, Eval } kind = Written;
  const ast::Scheme* scheme = nullptr;  ///< for Scheme
  std::uint32_t occurrence = 0;         ///< the occurrence a scheme part, copy or Eval is for
};

/// `nonterminal B in A`, `terminal a in A` or `start S`: how messages name a scheme.
std::string scheme_label(const ast::Scheme& scheme);

/// Warns about dead assignments in one production's executed statements (`origins` parallel to
/// them): a whole-attribute assignment that a later one overwrites, at the top level, before a
/// read or the symbol's evaluation (warning dead-assignment), and, when the later one is a
/// scheme's, the scheme overwriting the grammar's or another scheme's value (warning
/// scheme-overwrite). `reported` keeps each pair of statements to one warning.
void check_dead_assignments(const ir::Program& program, const BlockInput& input,
                            const ir::Block& block, const std::vector<StmtOrigin>& origins,
                            Diagnostics& diagnostics, std::set<std::string>& reported);

/// Definite assignment of threaded attributes without a default (docs/language.md, "Definite
/// assignment"): the value that flows through the implied copies, the schemes and the written
/// statements must come from an assignment (or a start parameter) on every path before it is
/// read; otherwise an error at the read, with notes at the declaration and where it is lost.
void check_threaded_flow(const ir::Program& program, Diagnostics& diagnostics);

/// Applies schemes and orders evaluation for whole blocks, reporting each scheme error once.
class BlockBuilder {
 public:
  BlockBuilder(ir::Program& program, Diagnostics& diagnostics,
               std::vector<const ast::Scheme*> schemes)
      : program_(program), diagnostics_(diagnostics), schemes_(std::move(schemes)) {}

  /// Lowers the written statements, instantiates the schemes for every occurrence and inserts
  /// the Eval points (Sec. 8.1's ordering convention, see docs/language.md).
  ir::Block build(const BlockInput& input);

 private:
  /// The statements of every scheme that applies to one occurrence, one part per scheme in
  /// declaration order; part k is stmts[begin[k], end[k]) and evaluates the occurrence at
  /// eval[k] (its first statement that needs it evaluated, or end[k]).
  struct Instance {
    std::vector<ir::StmtId> stmts;
    std::vector<Access> accesses;
    std::vector<std::uint32_t> begin, end, eval;
    std::vector<const ast::Scheme*> scheme;
  };
  Instance instantiate(const BlockInput& input, std::uint32_t occurrence, Scope& base);
  /// Places each occurrence's scheme instance, implied copies and Eval at its point `point[i]`
  /// (an index into the written statements) into `block.executed`.
  void assemble(const BlockInput& input, Scope& scope, const std::vector<std::uint32_t>& point,
                ir::Block& block);
  /// Reports a scheme statement that assigns an input of the occurrence after the scheme's
  /// evaluation point, once per statement, with notes at the occurrence and the point.
  void check_instance(const BlockInput& input, std::uint32_t occurrence, const Instance& inst);

  ir::Program& program_;
  Diagnostics& diagnostics_;
  std::vector<const ast::Scheme*> schemes_;
  std::set<std::string> reported_;  // scheme errors already reported
};

}  // namespace mpg::frontend
