// SPDX-License-Identifier: Apache-2.0
// The owned syntax tree of one .mpg file (frontend/). The PEGTL parser builds it directly; the
// checker reads it and lowers it into ir::Program. No PEGTL type appears here.
#pragma once

#include <cstdint>
#include <memory>
#include <memory_resource>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ir/program.hpp"
#include "ir/source.hpp"

namespace mpg::frontend::ast {

/// An identifier with where it was written.
struct Name {
  std::string text;
  SourceRange range;
};

/// `number`, `list<point>`, `map<list<point>>`, `terminal`, …
struct Type {
  std::string name;  ///< "number", "int", "bool", "string", "point", "list", "map", …
  std::unique_ptr<Type> elem;
  SourceRange range;
};

enum class ExprKind : std::uint8_t {
  Number,
  Int,
  Bool,
  String,
  List,
  Map,
  Name,
  Member,
  Index,
  Call,
  Unary,
  Binary,
  Cond
};

/// An expression node. Nodes and their child arrays live in their File's pool (a monotonic
/// arena): parsing allocates them by bumping a pointer and the whole tree goes at once, which
/// keeps the front end fast. Trivially destructible, so the pool never runs a destructor.
struct Expr {
  ExprKind kind = ExprKind::Int;
  std::uint8_t op = 0;  ///< ir::UnaryOp / ir::BinaryOp
  SourceRange range;
  SourceRange text_range;  ///< where `text` is written (Member: the attribute name)
  double number = 0.0;
  std::int64_t integer = 0;  ///< Int literal; Bool literal
  std::string_view text;     ///< Name, Member, Call, String literal (in the pool)
  /// Member: [object]; Index: [object, index]; Call: args; Unary: [operand];
  /// Binary: [lhs, rhs]; Cond: [condition, then, else]; List: elements; Map: key, value, key,
  /// value… (an array in the pool)
  std::span<Expr* const> args;
};

enum class StmtKind : std::uint8_t { Assign, Let, Assert, For, Expr };

struct Stmt {
  StmtKind kind = StmtKind::Expr;
  SourceRange range;
  Expr* target = nullptr;  ///< Assign
  Expr* value = nullptr;   ///< Assign, Let, Assert, For (the list), Expr
  Name name;               ///< Let, For
  std::vector<Stmt> body;  ///< For
};

struct Param {
  Name name;
  Type type;
  bool inout = false;
  Expr* default_value = nullptr;
  SourceRange range;
};

struct AttrDecl {
  Name name;
  ir::AttrKind kind = ir::AttrKind::Inherited;
  bool host = false;
  Type type;
  Expr* default_value = nullptr;
  SourceRange range;
};

struct Attributes {
  ir::AttrScope scope = ir::AttrScope::Symbols;
  std::vector<Name> symbols;
  std::vector<AttrDecl> attrs;
  SourceRange range;
};

struct TerminalDecl {
  std::vector<Name> symbols;
  std::vector<std::pair<Name, Expr*>> values;
  SourceRange range;
};

struct Extern {
  Name name;
  std::vector<Param> params;
  std::optional<Type> result;
  SourceRange range;
};

/// The postfix operator of a right-hand item (docs/language.md, "Repetition, options and
/// groups"); the IR keeps it for the printer.
using Repeat = ir::RepeatOp;

struct Alternative;

/// One item of a right-hand side as written: a symbol or a parenthesised group, with an optional
/// postfix `?`, `+` or `*` and its probability `[p]`.
struct Item {
  Name symbol;                     ///< the symbol (empty text for a group)
  std::vector<Alternative> group;  ///< a group's alternatives; empty for a symbol
  Repeat repeat = Repeat::None;
  std::optional<double> repeat_probability;  ///< `[p]`: `?` present, `+`/`*` continue
  SourceRange repeat_probability_range;
  SourceRange range;  ///< the whole item; a group's `symbol.range` is its parentheses
  /// Filled by desugar(): the group's generated rule, and the repetition's (X_PLUS).
  std::string group_rule;
  std::string repeat_rule;
};

/// One plain right-hand side that an alternative stands for after desugaring
/// (frontend/desugar.cpp): only symbols, and the log of the `?`/`*` choices it takes.
struct Expansion {
  std::vector<Name> symbols;
  double log_factor = 0.0;   ///< ln of the product of p (taken) and 1 - p (left out), nats
  std::uint32_t absent = 0;  ///< bit i: the alternative's i-th `?`/`*` item is left out
};

struct Alternative {
  /// Every symbol the alternative names, groups included, in source order (for the editors).
  std::vector<Name> symbols;
  std::vector<Item> items;            ///< the right-hand side as written
  std::vector<Expansion> expansions;  ///< filled by desugar(): what the checker lowers
  std::optional<double> probability;
  SourceRange probability_range;
  bool has_block = false;
  std::vector<Stmt> block;
  SourceRange range;
};

/// Whether a rule was written or made by desugar() for a group or a repetition.
enum class RuleOrigin : std::uint8_t { Written, Group, Repetition };

struct Rule {
  Name lhs;
  std::vector<Alternative> alternatives;
  SourceRange range;
  RuleOrigin origin = RuleOrigin::Written;
};

struct Start {
  Name symbol;
  std::vector<Param> params;
  bool has_block = false;
  std::vector<Stmt> block;
  SourceRange range;
};

struct Scheme {
  ir::SchemeKind kind = ir::SchemeKind::Terminal;
  Name symbol_var;
  Name lhs_var;
  std::vector<Param> params;
  std::vector<Stmt> body;
  SourceRange range;
};

struct Use {
  Name module;
  SourceRange range;
};

/// Items in source order, so the printer and the checker see them as written.
struct File {
  /// Owns every Expr of the file; stable when the File moves.
  std::unique_ptr<std::pmr::monotonic_buffer_resource> pool =
      std::make_unique<std::pmr::monotonic_buffer_resource>();
  bool is_module = false;  ///< `module NAME` instead of `grammar NAME`
  Name name;
  std::vector<Use> uses;
  std::optional<std::string> library;
  SourceRange library_range;
  std::vector<TerminalDecl> terminals;
  std::vector<Attributes> attributes;
  std::vector<Extern> externs;
  std::vector<Start> starts;
  std::vector<Rule> rules;
  std::vector<Scheme> schemes;
  std::vector<ir::Comment> comments;
  /// How many expression and statement nodes lowering makes from this file at most (an
  /// attribute `A.x` counts once), so the checker can size the program's arenas once.
  std::size_t expr_count = 0;
  std::size_t stmt_count = 0;
};

}  // namespace mpg::frontend::ast
