// SPDX-License-Identifier: Apache-2.0
// ir::Program: the checked, typed program that every later stage consumes. The grammar structure
// (ir/grammar.hpp) sits beside attribute declarations, builtins and one statement block per
// production whose attribute references are resolved to frame slots ahead of time.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ir/grammar.hpp"
#include "ir/source.hpp"
#include "ir/types.hpp"

namespace mpg::ir {

using ExprId = std::uint32_t;
using StmtId = std::uint32_t;
using AttrId = std::uint32_t;
using FunctionId = std::uint32_t;
/// Which file a declaration came from: 0 is the main file, k > 0 is Program::modules[k - 1].
using ModuleId = std::uint32_t;
inline constexpr ExprId kNoExpr = UINT32_MAX;
inline constexpr ModuleId kMainModule = 0;

/// inherited: set by the parent before the symbol is evaluated; synthesized: computed by the
/// symbol's own production and read by the parent afterwards; threaded: both (the paper's
/// transition, viapoints and targets flow down and come back up).
enum class AttrKind : std::uint8_t { Inherited, Synthesized, Threaded };

/// One attribute declaration.
struct AttrDecl {
  std::string name;
  AttrKind kind = AttrKind::Inherited;
  TypeId type = kErrorType;
  bool host = false;               ///< `extern`: computed by the runtime, read-only in statements
  ExprId default_value = kNoExpr;  ///< initial value (else the type's zero)
  SourceRange range;
  ModuleId origin = kMainModule;
};

/// Which symbols an `attributes` block applies to.
enum class AttrScope : std::uint8_t { AllTerminals, AllNonTerminals, Symbols };

/// An `attributes … { … }` block as written.
struct AttrGroup {
  AttrScope scope = AttrScope::Symbols;
  std::vector<SymbolId> symbols;  ///< for AttrScope::Symbols
  std::vector<AttrId> attributes;
  SourceRange range;
  ModuleId origin = kMainModule;
};

/// `terminal a, b { attr = value … }`: terminals and per-terminal constant attribute values.
struct TerminalDecl {
  std::vector<SymbolId> symbols;
  std::vector<std::pair<AttrId, ExprId>> values;
  SourceRange range;
  ModuleId origin = kMainModule;
};

/// A parameter of a builtin, a start symbol or a start scheme.
struct Param {
  std::string name;
  TypeId type = kErrorType;
  bool inout = false;  ///< builtins only: the argument is an l-value the builtin may change
  ExprId default_value = kNoExpr;
  SourceRange range;
};

/// A builtin function: intrinsic (producible, empty, len, point, min, max, range, append,
/// remove) or `extern` from a module.
struct Function {
  std::string name;
  std::vector<Param> params;
  TypeId result = kVoidType;
  bool intrinsic = false;
  SourceRange range;
  ModuleId origin = kMainModule;
};

enum class ExprKind : std::uint8_t {
  Number,  ///< number literal
  Int,     ///< int literal
  Bool,    ///< true / false
  String,  ///< string literal
  List,    ///< [args…]
  Map,     ///< {k: v, …}: args are key, value, key, value…
  Attr,    ///< occurrence.attr
  Var,     ///< local variable (for-loop variable or `let`)
  Param,   ///< start parameter
  Symbol,  ///< a symbol occurrence used as a value (builtin arguments)
  Call,    ///< builtin call
  Unary,   ///< op args[0]
  Binary,  ///< args[0] op args[1]
  Index,   ///< args[0][args[1]]
  Cond,    ///< if args[0] then args[1] else args[2]
};

enum class UnaryOp : std::uint8_t { Neg, Not };
enum class BinaryOp : std::uint8_t {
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
  NotIn
};

/// An expression node. Attribute references carry their frame slot, so evaluation never looks a
/// name up.
struct Expr {
  ExprKind kind = ExprKind::Int;
  std::uint8_t op = 0;  ///< UnaryOp or BinaryOp
  TypeId type = kErrorType;
  SourceRange range;
  /// Attr, Symbol: occurrence index in the frame (0 = left-hand side, i = i-th right-hand symbol;
  /// in a scheme template 0 is the left-hand side and 1 the symbol the scheme applies to).
  /// Var: local slot. Param: parameter index. Call: FunctionId.
  std::uint32_t index = 0;
  AttrId attr = 0;         ///< Attr: the attribute
  std::uint32_t slot = 0;  ///< Attr: the resolved frame slot
  double number = 0.0;
  std::int64_t integer = 0;  ///< Int literal; Bool literal (0/1)
  std::string text;          ///< String literal; Var/Param name (for printing)
  std::vector<ExprId> args;
};

enum class StmtKind : std::uint8_t {
  Assign,  ///< target = value
  Let,     ///< let name = value (a new local)
  Assert,  ///< assert value
  For,     ///< for name in value { body }
  Eval,    ///< evaluate occurrence `index` here (inserted by the checker, never printed)
  Expr,    ///< value evaluated for its effect (a builtin call)
};

struct Stmt {
  StmtKind kind = StmtKind::Expr;
  SourceRange range;
  ExprId target = kNoExpr;
  ExprId value = kNoExpr;
  std::uint32_t index = 0;  ///< For/Let: local slot; Eval: occurrence
  std::string name;         ///< For/Let: variable name
  std::vector<StmtId> body;
};

/// Where each occurrence's attributes live in a production's frame of attribute slots.
struct FrameLayout {
  std::vector<SymbolId> occurrences;       ///< [lhs, rhs₁, …, rhsₙ]
  std::vector<std::uint32_t> attr_offset;  ///< first slot of each occurrence
  std::uint32_t slot_count = 0;            ///< attribute slots in all
  std::uint32_t local_count = 0;           ///< local variable slots
};

/// The statements of one production (or of the start block).
struct Block {
  std::vector<StmtId> written;   ///< as the user wrote them, for the printer
  std::vector<StmtId> executed;  ///< schemes applied and Eval points inserted, for the runtime
  FrameLayout layout;
};

enum class SchemeKind : std::uint8_t { Terminal, NonTerminal, Start };

/// `scheme terminal a in A { … }`, `scheme nonterminal B in A { … }`, `scheme start S(…) { … }`.
struct Scheme {
  SchemeKind kind = SchemeKind::Terminal;
  std::string symbol_var;     ///< `a` / `B` / `S`
  std::string lhs_var;        ///< `A` (empty for start schemes)
  std::vector<Param> params;  ///< start schemes only
  std::vector<StmtId> body;   ///< statements as written (Attr nodes unresolved: slot = 0)
  SourceRange range;
  ModuleId origin = kMainModule;
};

/// A `use NAME` line.
struct ModuleUse {
  std::string name;
  SourceRange range;
};

/// A comment kept for the printer (text includes the `//` or `/* */`).
struct Comment {
  SourceRange range;
  std::string text;
  bool own_line = true;  ///< nothing but white space before it on its line
};

/// The postfix operator of a right-hand item as written.
enum class RepeatOp : std::uint8_t { None, Optional, Plus, Star };

/// One item of a right-hand side as written (docs/language.md, "Repetition, options and
/// groups"), for the printer.
struct SugarItem {
  SymbolId symbol = kNoSymbol;  ///< the symbol; for a group, its generated non-terminal
  bool group = false;
  RepeatOp op = RepeatOp::None;
  SymbolId repeat = kNoSymbol;  ///< `+` and `*`: the generated repetition (X_PLUS)
  double probability = 0.5;     ///< `?` and `*`: of the item being there, as compiled
};

/// A written alternative: productions first … first + count - 1 of its rule are its expansions;
/// expansion k leaves out the `?` and `*` items whose bit (in item order) is set in k.
struct SugarAlternative {
  std::vector<SugarItem> items;
  std::uint32_t first = 0;
  std::uint32_t count = 1;
  double log_probability = 0.0;  ///< ln ρ as compiled (nats)
};

/// How one rule was written. A generated rule (a group's or a repetition's) is printed inside the
/// alternatives that use it; ir/printer_sugar.cpp checks that the rules still match.
struct SugarRule {
  SymbolId lhs = kNoSymbol;
  bool generated = false;
  std::vector<SugarAlternative> alternatives;
};

/// The whole checked program.
struct Program {
  std::string name;  ///< `grammar NAME`, or `module NAME` when is_module
  SourceRange name_range;
  /// A module checked on its own (frontend::CompileOptions::accept_module): attributes,
  /// externs, schemes and uses, with no rules, start symbol or library.
  bool is_module = false;
  std::vector<ModuleUse> uses;
  std::vector<std::string> modules;  ///< names of the loaded modules (ModuleId k ↦ modules[k-1])
  std::optional<std::string> library;  ///< `library "…"`, as written
  SourceRange library_range;

  SymbolTable symbols;
  Grammar grammar;
  TypeTable types;

  std::vector<AttrDecl> attributes;
  std::vector<AttrGroup> attr_groups;
  std::vector<TerminalDecl> terminal_decls;
  /// For each symbol, its attributes in frame order (the all-terminal or all-non-terminal ones
  /// first, then its own).
  std::vector<std::vector<AttrId>> symbol_attributes;

  std::vector<Function> functions;
  std::vector<Param> start_params;  ///< user's start parameters, then the start scheme's
  std::uint32_t user_start_param_count = 0;
  SourceRange start_range;
  BlockId start_block = kNoBlock;  ///< top-level statements around START's evaluation
  bool start_has_written_block = false;

  std::vector<Scheme> schemes;
  std::vector<Block> blocks;
  std::vector<Expr> exprs;
  std::vector<Stmt> stmts;
  std::vector<Comment> comments;
  /// The rules as written, when the file uses repetition, options or groups; else empty.
  std::vector<SugarRule> sugar;

  /// The position of `attr` among `symbol`'s attributes, or -1.
  [[nodiscard]] int attribute_index(SymbolId symbol, AttrId attr) const;
  /// Finds a builtin by name.
  [[nodiscard]] std::optional<FunctionId> find_function(std::string_view function_name) const;
  ExprId add(Expr e);
  StmtId add(Stmt s);
};

}  // namespace mpg::ir
