// SPDX-License-Identifier: Apache-2.0
// Stage 1 of the front end (frontend/): runs the PEGTL grammar with actions that build the owned
// AST directly, so no parse tree and no PEGTL type outlives this file.
#include "frontend/parser.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <charconv>
#include <map>
#include <new>
#include <optional>
#include <tao/pegtl.hpp>

#include "frontend/parser_errors.hpp"
#include "frontend/parser_grammar.hpp"
#include "frontend/parser_state.hpp"
#include "frontend/parser_text.hpp"
#include "util/files.hpp"
#include "util/memory.hpp"

namespace mpg::frontend {
namespace {

namespace pg = tao::pegtl;
using namespace peg;

using detail::check_encoding;
using detail::report_syntax_error;
using detail::State;
using detail::symbol_text;
using detail::unescape;

template <typename Rule>
// NOLINTNEXTLINE(readability-identifier-naming): PEGTL actions are snake_case
struct action : pg::nothing<Rule> {};

template <typename Rule>
// NOLINTNEXTLINE(readability-identifier-naming): PEGTL actions are snake_case
struct name_action {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.names.push_back({in.string(), st.range(in)});
  }
};

// Comments are kept for the printer.
template <typename Rule>
// NOLINTNEXTLINE(readability-identifier-naming): PEGTL actions are snake_case
struct comment_action {
  template <typename In>
  static void apply(const In& in, State& st) {
    auto b = static_cast<std::uint32_t>(in.begin() - st.base);
    bool own_line = true;
    for (std::uint32_t i = b; i > 0 && st.base[i - 1] != '\n'; --i)
      if (st.base[i - 1] != ' ' && st.base[i - 1] != '\t') own_line = false;
    // A line comment ends before its trailing white space, which is padding like any other
    // (State::range strips it, and the canonical form does not keep it).
    auto e = static_cast<std::uint32_t>(in.end() - st.base);
    while (e > b && (st.base[e - 1] == ' ' || st.base[e - 1] == '\t' || st.base[e - 1] == '\r'))
      --e;
    st.comments[b] = ir::Comment{{st.file, b, e}, std::string(st.base + b, st.base + e), own_line};
    st.comment_ends[e] = b;
  }
};
template <>
struct action<line_comment> : comment_action<line_comment> {};
template <>
struct action<block_comment> : comment_action<block_comment> {};

// Literals.
template <>
struct action<number_literal> {
  template <typename In>
  static void apply(const In& in, State& st) {
    std::string text = in.string();
    bool is_int = text.find_first_of(".eE") == std::string::npos;
    st.push(is_int ? ast::ExprKind::Int : ast::ExprKind::Number, st.range(in));
    auto& e = *st.exprs.back();
    if (is_int) {
      auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), e.integer);
      if (ec != std::errc()) {
        e.kind = ast::ExprKind::Number;  // too large for int: keep it as a number
        e.number = std::strtod(text.c_str(), nullptr);
      }
    } else {
      e.number = std::strtod(text.c_str(), nullptr);
    }
  }
};

template <>
struct action<string_literal> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.push(ast::ExprKind::String, st.range(in));
    st.exprs.back()->text = st.keep(unescape(in.string_view()));
  }
};
template <>
struct action<kw_true> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.push(ast::ExprKind::Bool, st.range(in));
    st.exprs.back()->integer = 1;
  }
};
template <>
struct action<kw_false> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.push(ast::ExprKind::Bool, st.range(in));
  }
};

// Marks for variadic constructs.
template <typename Rule>
// NOLINTNEXTLINE(readability-identifier-naming): PEGTL actions are snake_case
struct mark_action {
  template <typename In>
  static void apply(const In&, State& st) {
    st.marks.push_back(st.exprs.size());
  }
};
template <>
struct action<list_open> : mark_action<list_open> {};
template <>
struct action<map_open> : mark_action<map_open> {};
template <>
struct action<call_open> : mark_action<call_open> {};

template <>
struct action<list_literal> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.push_marked(ast::ExprKind::List, st.range(in));
  }
};
template <>
struct action<map_literal> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.push_marked(ast::ExprKind::Map, st.range(in));
  }
};
template <>
struct action<name_expr> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.push(ast::ExprKind::Name, st.range(in));
    std::string_view written = in.string_view();
    // An identifier is its own text; only a quoted name needs unquoting first.
    st.exprs.back()->text =
        written.starts_with('\'') ? st.keep(symbol_text(written)) : st.keep(written);
    st.exprs.back()->text_range = st.range(in);
  }
};
template <>
struct action<call_args> {
  template <typename In>
  static void apply(const In& in, State& st) {
    auto args = st.pop_marked();
    ast::Expr& callee = *st.exprs.back();
    callee.kind = ast::ExprKind::Call;
    callee.args = args;
    callee.range.end = st.range(in).end;
  }
};
template <>
struct action<member_name> : name_action<member_name> {};
template <>
struct action<member> {
  template <typename In>
  static void apply(const In& in, State& st) {
    ast::Name name = st.pop_name();
    ast::Expr* object = st.pop();
    ast::Expr* e =
        st.push(ast::ExprKind::Member, {st.file, object->range.begin, st.range(in).end}, {object});
    e->text = st.keep(name.text);
    e->text_range = name.range;
    if (object->kind == ast::ExprKind::Name) --st.out.expr_count;  // `A.x` lowers to one node
  }
};
template <>
struct action<index> {
  template <typename In>
  static void apply(const In& in, State& st) {
    ast::Expr* idx = st.pop();
    ast::Expr* object = st.pop();
    st.push(ast::ExprKind::Index, {st.file, object->range.begin, st.range(in).end}, {object, idx});
  }
};

template <typename Rule, ir::UnaryOp Op>
// NOLINTNEXTLINE(readability-identifier-naming): PEGTL actions are snake_case
struct unary_action {
  template <typename In>
  static void apply(const In& in, State& st) {
    ast::Expr* operand = st.pop();
    st.push(ast::ExprKind::Unary, st.range(in), {operand})->op = static_cast<std::uint8_t>(Op);
  }
};
template <>
struct action<neg_expr> : unary_action<neg_expr, ir::UnaryOp::Neg> {};
template <>
struct action<not_apply> : unary_action<not_apply, ir::UnaryOp::Not> {};

template <>
struct action<mul_tail> {
  template <typename In>
  static void apply(const In& in, State& st) {
    char c = *in.begin();
    st.binary(c == '*' ? ir::BinaryOp::Mul : c == '/' ? ir::BinaryOp::Div : ir::BinaryOp::Mod);
  }
};
template <>
struct action<add_tail> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.binary(*in.begin() == '+' ? ir::BinaryOp::Add : ir::BinaryOp::Sub);
  }
};
template <>
struct action<cmp_tail> {
  template <typename In>
  static void apply(const In& in, State& st) {
    std::string_view s = in.string_view();
    using B = ir::BinaryOp;
    B op = s.starts_with("==")   ? B::Eq
           : s.starts_with("!=") ? B::Ne
           : s.starts_with("<=") ? B::Le
           : s.starts_with(">=") ? B::Ge
           : s.starts_with("<")  ? B::Lt
           : s.starts_with(">")  ? B::Gt
           : s.starts_with("in") ? B::In
                                 : B::NotIn;
    st.binary(op);
  }
};
template <>
struct action<and_tail> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.binary(ir::BinaryOp::And);
  }
};
template <>
struct action<or_tail> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.binary(ir::BinaryOp::Or);
  }
};

template <>
struct action<cond_expr> {
  template <typename In>
  static void apply(const In& in, State& st) {
    ast::Expr* otherwise = st.pop();
    ast::Expr* then = st.pop();
    ast::Expr* test = st.pop();
    st.push(ast::ExprKind::Cond, st.range(in), {test, then, otherwise});
  }
};

// Statements.
template <>
struct action<assign_value> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.pending_assign = true;
  }
};
template <>
struct action<assign_or_expr> {
  template <typename In>
  static void apply(const In& in, State& st) {
    ast::Stmt s;
    s.range = st.range(in);
    s.value = st.pop();
    if (st.pending_assign) {
      s.kind = ast::StmtKind::Assign;
      s.target = st.pop();
      st.pending_assign = false;
    }
    st.add_stmt(std::move(s));
  }
};
template <>
struct action<assert_stmt> {
  template <typename In>
  static void apply(const In& in, State& st) {
    ast::Stmt s;
    s.kind = ast::StmtKind::Assert;
    s.range = st.range(in);
    s.value = st.pop();
    st.add_stmt(std::move(s));
  }
};
template <>
struct action<let_name> : name_action<let_name> {};
template <>
struct action<let_stmt> {
  template <typename In>
  static void apply(const In& in, State& st) {
    ast::Stmt s;
    s.kind = ast::StmtKind::Let;
    s.range = st.range(in);
    s.value = st.pop();
    s.name = st.pop_name();
    st.add_stmt(std::move(s));
  }
};
template <>
struct action<for_name> : name_action<for_name> {};
template <>
struct action<for_stmt> {
  template <typename In>
  static void apply(const In& in, State& st) {
    ast::Stmt s;
    s.kind = ast::StmtKind::For;
    s.range = st.range(in);
    s.body = st.pop_block();
    s.value = st.pop();
    s.name = st.pop_name();
    st.add_stmt(std::move(s));
  }
};
template <>
struct action<block_open> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.blocks.emplace_back();
  }
};

// Types and parameters.
template <>
struct action<type_name> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.types.push_back({in.string(), nullptr, st.range(in)});
  }
};
template <>
struct action<type_args> {
  template <typename In>
  static void apply(const In& in, State& st) {
    ast::Type inner = st.pop_type();
    st.types.back().elem = std::make_unique<ast::Type>(std::move(inner));
    st.types.back().range.end = st.range(in).end;
  }
};
template <>
struct action<param_inout> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.param.inout = true;
  }
};
template <>
struct action<param_name> : name_action<param_name> {};
template <>
struct action<param_default> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.has_default = true;
  }
};
template <>
struct action<param> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.param.range = st.range(in);
    if (st.has_default) st.param.default_value = st.pop();
    st.param.type = st.pop_type();
    st.param.name = st.pop_name();
    st.params.push_back(std::move(st.param));
    st.param = {};
    st.has_default = false;
  }
};

// Items.
template <>
struct action<header_name> : name_action<header_name> {};
template <>
struct action<grammar_header> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.out.name = st.pop_name();
  }
};
template <>
struct action<module_header> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.out.name = st.pop_name();
    st.out.is_module = true;
  }
};
template <>
struct action<use_name> : name_action<use_name> {};
template <>
struct action<use_item> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.out.uses.push_back({st.pop_name(), st.range(in)});
  }
};
template <>
struct action<library_path> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.out.library = unescape(in.string_view());
    st.out.library_range = st.range(in);
  }
};
template <>
struct action<terminal_name> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.terminal.symbols.push_back({symbol_text(in.string_view()), st.range(in)});
  }
};
template <>
struct action<terminal_value_name> : name_action<terminal_value_name> {};
template <>
struct action<terminal_value> {
  template <typename In>
  static void apply(const In&, State& st) {
    ast::Expr* value = st.pop();
    st.terminal.values.emplace_back(st.pop_name(), value);
  }
};
template <>
struct action<terminal_item> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.terminal.range = st.range(in);
    st.out.terminals.push_back(std::move(st.terminal));
    st.terminal = {};
  }
};
template <>
struct action<attrs_all_terminals> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.attrs.scope = ir::AttrScope::AllTerminals;
  }
};
template <>
struct action<attrs_all_nonterminals> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.attrs.scope = ir::AttrScope::AllNonTerminals;
  }
};
template <>
struct action<attrs_symbol> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.attrs.symbols.push_back({symbol_text(in.string_view()), st.range(in)});
  }
};
template <>
struct action<attr_host> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.attr.host = true;
  }
};
template <>
struct action<attr_kind> {
  template <typename In>
  static void apply(const In& in, State& st) {
    std::string_view s = in.string_view();
    st.attr.kind = s == "inherited"     ? ir::AttrKind::Inherited
                   : s == "synthesized" ? ir::AttrKind::Synthesized
                                        : ir::AttrKind::Threaded;
  }
};
template <>
struct action<attr_name> : name_action<attr_name> {};
template <>
struct action<attr_default> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.has_default = true;
  }
};
template <>
struct action<attr_decl> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.attr.range = st.range(in);
    if (st.has_default) st.attr.default_value = st.pop();
    st.attr.type = st.pop_type();
    st.attr.name = st.pop_name();
    st.attrs.attrs.push_back(std::move(st.attr));
    st.attr = {};
    st.has_default = false;
  }
};
template <>
struct action<attributes_item> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.attrs.range = st.range(in);
    st.out.attributes.push_back(std::move(st.attrs));
    st.attrs = {};
  }
};
template <>
struct action<extern_name> : name_action<extern_name> {};
template <>
struct action<extern_result> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.has_result = true;
  }
};
template <>
struct action<extern_item> {
  template <typename In>
  static void apply(const In& in, State& st) {
    ast::Extern e;
    e.range = st.range(in);
    if (st.has_result) e.result = st.pop_type();
    st.has_result = false;
    e.name = st.pop_name();
    e.params = std::move(st.params);
    st.params.clear();
    st.out.externs.push_back(std::move(e));
  }
};
template <>
struct action<start_name> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.names.push_back({symbol_text(in.string_view()), st.range(in)});
  }
};
template <>
struct action<start_block> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.start.block = st.pop_block();
    st.start.has_block = true;
  }
};
template <>
struct action<start_item> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.start.range = st.range(in);
    st.start.symbol = st.pop_name();
    st.start.params = std::move(st.params);
    st.params.clear();
    st.out.starts.push_back(std::move(st.start));
    st.start = {};
  }
};
template <>
struct action<scheme_terminal> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.scheme.kind = ir::SchemeKind::Terminal;
  }
};
template <>
struct action<scheme_nonterminal> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.scheme.kind = ir::SchemeKind::NonTerminal;
  }
};
template <>
struct action<scheme_start> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.scheme.kind = ir::SchemeKind::Start;
  }
};
template <>
struct action<scheme_var> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.scheme.symbol_var = {in.string(), st.range(in)};
  }
};
template <>
struct action<scheme_lhs_var> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.scheme.lhs_var = {in.string(), st.range(in)};
  }
};
template <>
struct action<scheme_body> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.scheme.body = st.pop_block();
  }
};
template <>
struct action<scheme_item> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.scheme.range = st.range(in);
    st.scheme.params = std::move(st.params);
    st.params.clear();
    st.out.schemes.push_back(std::move(st.scheme));
    st.scheme = {};
  }
};
template <>
struct action<lhs_name> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.rule = {};
    st.rule.lhs = {symbol_text(in.string_view()), st.range(in)};
    st.alts.clear();
    st.groups.clear();
  }
};
template <typename Rule>
// NOLINTNEXTLINE(readability-identifier-naming): PEGTL actions are snake_case
struct open_alt_action {
  template <typename In>
  static void apply(const In&, State& st) {
    st.alts.emplace_back();
  }
};
template <>
struct action<alt_open> : open_alt_action<alt_open> {};
template <>
struct action<group_alt_open> : open_alt_action<group_alt_open> {};
template <>
struct action<rhs_symbol> {
  template <typename In>
  static void apply(const In& in, State& st) {
    ast::Item item;
    item.symbol = {symbol_text(in.string_view()), st.range(in)};
    st.alts.back().symbols.push_back(item.symbol);
    st.alts.back().items.push_back(std::move(item));
  }
};
template <>
struct action<group_open> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.groups.emplace_back();
  }
};
template <>
struct action<group_alternative> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.alts.back().range = st.range(in);
    st.groups.back().push_back(std::move(st.alts.back()));
    st.alts.pop_back();
  }
};
template <>
struct action<group> {
  template <typename In>
  static void apply(const In& in, State& st) {
    ast::Item item;
    item.symbol.range = st.range(in);
    item.group = std::move(st.groups.back());
    st.groups.pop_back();
    ast::Alternative& parent = st.alts.back();
    for (const ast::Alternative& a : item.group)
      parent.symbols.insert(parent.symbols.end(), a.symbols.begin(), a.symbols.end());
    parent.items.push_back(std::move(item));
  }
};
template <>
struct action<repeat_op> {
  template <typename In>
  static void apply(const In& in, State& st) {
    char c = *in.begin();
    st.alts.back().items.back().repeat = c == '?'   ? ast::Repeat::Optional
                                         : c == '+' ? ast::Repeat::Plus
                                                    : ast::Repeat::Star;
  }
};
template <>
struct action<repeat_probability_value> {
  template <typename In>
  static void apply(const In& in, State& st) {
    ast::Item& item = st.alts.back().items.back();
    item.repeat_probability = std::strtod(in.string().c_str(), nullptr);
    item.repeat_probability_range = st.range(in);
  }
};
template <>
struct action<rhs_item> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.alts.back().items.back().range = st.range(in);
  }
};
template <>
struct action<probability_value> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.alts.back().probability = std::strtod(in.string().c_str(), nullptr);
    st.alts.back().probability_range = st.range(in);
  }
};
template <>
struct action<alt_block> {
  template <typename In>
  static void apply(const In&, State& st) {
    st.alts.back().block = st.pop_block();
    st.alts.back().has_block = true;
  }
};
template <>
struct action<alternative> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.alts.back().range = st.range(in);
    st.rule.alternatives.push_back(std::move(st.alts.back()));
    st.alts.pop_back();
  }
};
template <>
struct action<rule_item> {
  template <typename In>
  static void apply(const In& in, State& st) {
    st.rule.range = st.range(in);
    st.out.rules.push_back(std::move(st.rule));
    st.rule = {};
  }
};

// Control: error messages from the table, and a depth limit on the recursive rules so that
// deeply nested input is a diagnostic, not a stack overflow.
template <typename Rule>
// NOLINTNEXTLINE(readability-identifier-naming): PEGTL actions are snake_case
struct control : pg::must_if<errors>::control<Rule> {};

template <typename Rule>
// NOLINTNEXTLINE(readability-identifier-naming): PEGTL actions are snake_case
struct depth_control : pg::must_if<errors>::control<Rule> {
  template <typename In>
  static void start(const In& in, State& st) {
    if (++st.depth > st.max_depth)
      throw pg::parse_error(fmt::format("nesting is too deep (more than {} levels)", st.max_depth),
                            in);
  }
  template <typename In>
  static void success(const In&, State& st) {
    --st.depth;
  }
  template <typename In>
  static void failure(const In& in, State& st) {
    --st.depth;
    pg::must_if<errors>::control<Rule>::failure(in, st);
  }
};
template <>
struct control<expr> : depth_control<expr> {};
template <>
struct control<not_apply> : depth_control<not_apply> {};
template <>
struct control<neg_expr> : depth_control<neg_expr> {};
template <>
struct control<for_stmt> : depth_control<for_stmt> {};
template <>
struct control<group> : depth_control<group> {};

}  // namespace

std::optional<ast::File> parse(const SourceManager& sources, FileId id, Diagnostics& diagnostics,
                               int max_nesting) {
  const SourceFile& file = sources.file(id);
  if (file.text().size() > (std::size_t{1} << 30)) {
    diagnostics.error({id, 0, 0}, "file is larger than 1 GiB");
    return std::nullopt;
  }
  if (!check_encoding(file, id, diagnostics)) return std::nullopt;
  State st;
  // The first block is sized from the source (8 bytes per byte), the next ones grow from it.
  st.out.pool = std::make_unique<std::pmr::monotonic_buffer_resource>(
      std::max<std::size_t>(file.text().size() * 8, 4096), huge_page_resource());
  st.base = file.text().data();
  st.file = id;
  st.max_depth = max_nesting;
  st.blocks.emplace_back();  // never used for items; keeps add_stmt safe
  pg::memory_input<pg::tracking_mode::lazy> in(file.text().data(), file.text().size(), file.name());
  try {
    pg::parse<peg::file, action, control>(in, st);
  } catch (const pg::parse_error& e) {
    auto at = static_cast<std::uint32_t>(e.positions().empty() ? 0 : e.positions().front().byte);
    std::string message(e.message());
    bool closer = message == errors::message<group_close>;
    report_syntax_error(file.text(), id, at, std::move(message), closer, diagnostics);
    return std::nullopt;
  }
  for (auto& [offset, c] : st.comments) st.out.comments.push_back(std::move(c));
  return std::move(st.out);
}

}  // namespace mpg::frontend
