// SPDX-License-Identifier: Apache-2.0
// The state the PEGTL actions of frontend/parser.cpp build the AST in: stacks of expressions,
// statement lists, names, types and the alternatives and groups of the rule being parsed.
// Internal to the parser.
#pragma once

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <new>
#include <span>
#include <string_view>
#include <vector>

#include "frontend/ast.hpp"
#include "ir/program.hpp"
#include "ir/source.hpp"

namespace mpg::frontend::detail {

/// Everything the actions build, as stacks: expressions, open statement lists, pending items.
struct State {
  const char* base = nullptr;
  FileId file = kNoFile;
  int depth = 0;
  int max_depth = 256;
  ast::File out;
  std::map<std::uint32_t, ir::Comment> comments;        // keyed by offset: matches may repeat
  std::map<std::uint32_t, std::uint32_t> comment_ends;  // end offset ↦ begin offset

  std::vector<ast::Expr*> exprs;
  std::vector<std::size_t> marks;
  std::vector<std::vector<ast::Stmt>> blocks;
  std::vector<ast::Name> names;  // pending names (let, for, member, terminal values)
  std::vector<ast::Type> types;
  bool pending_assign = false;

  ast::Rule rule;
  std::vector<ast::Alternative> alts;                 // the alternative being parsed, groups inside
  std::vector<std::vector<ast::Alternative>> groups;  // the open groups' finished alternatives
  ast::TerminalDecl terminal;
  ast::Attributes attrs;
  ast::AttrDecl attr;
  ast::Param param;
  std::vector<ast::Param> params;
  bool has_default = false;
  bool has_result = false;
  ast::Extern ext;
  ast::Start start;
  ast::Scheme scheme;

  template <typename In>
  SourceRange range(const In& in) const {
    auto b = static_cast<std::uint32_t>(in.begin() - base);
    auto e = static_cast<std::uint32_t>(in.end() - base);
    // Drop the trailing padding that tokens carry: white space and the comments in it (each
    // comment has been recorded by the time the enclosing rule's action runs).
    for (;;) {
      while (e > b && (base[e - 1] == ' ' || base[e - 1] == '\n' || base[e - 1] == '\t' ||
                       base[e - 1] == '\r'))
        --e;
      auto c = comment_ends.find(e);
      if (c == comment_ends.end() || c->second < b) break;
      e = c->second;
    }
    return {file, b, e};
  }
  ast::Expr* pop() {
    ast::Expr* e = exprs.back();
    exprs.pop_back();
    return e;
  }
  ast::Type pop_type() {
    ast::Type t = std::move(types.back());
    types.pop_back();
    return t;
  }
  ast::Name pop_name() {
    ast::Name n = std::move(names.back());
    names.pop_back();
    return n;
  }
  std::vector<ast::Stmt> pop_block() {
    auto b = std::move(blocks.back());
    blocks.pop_back();
    return b;
  }
  /// A copy of `text` in the file's pool, alive as long as the AST.
  std::string_view keep(std::string_view text) {
    auto* p = static_cast<char*>(out.pool->allocate(text.size() + 1, 1));
    std::copy(text.begin(), text.end(), p);
    return {p, text.size()};
  }
  /// A copy of `children` in the file's pool.
  std::span<ast::Expr* const> keep(std::span<ast::Expr* const> children) {
    if (children.empty()) return {};
    auto* p = static_cast<ast::Expr**>(
        out.pool->allocate(children.size() * sizeof(ast::Expr*), alignof(ast::Expr*)));
    std::copy(children.begin(), children.end(), p);
    return {p, children.size()};
  }
  /// Allocates a node in the file's pool and pushes it; `args` become its children.
  ast::Expr* push(ast::ExprKind kind, SourceRange r, std::initializer_list<ast::Expr*> args = {}) {
    auto* e = new (out.pool->allocate(sizeof(ast::Expr), alignof(ast::Expr))) ast::Expr;
    e->kind = kind;
    e->range = r;
    e->args = keep(std::span<ast::Expr* const>(args.begin(), args.size()));
    exprs.push_back(e);
    ++out.expr_count;
    return e;
  }
  /// Everything pushed since the last mark, popped, as a child array in the pool.
  std::span<ast::Expr* const> pop_marked() {
    std::size_t m = marks.back();
    marks.pop_back();
    auto children = keep(std::span<ast::Expr* const>(exprs).subspan(m));
    exprs.resize(m);
    return children;
  }
  /// Pushes a node whose children are everything pushed since the last mark.
  ast::Expr* push_marked(ast::ExprKind kind, SourceRange r) {
    auto children = pop_marked();
    ast::Expr* e = push(kind, r);
    e->args = children;
    return e;
  }
  void binary(ir::BinaryOp op) {
    ast::Expr* rhs = pop();
    ast::Expr* lhs = pop();
    push(ast::ExprKind::Binary, {file, lhs->range.begin, rhs->range.end}, {lhs, rhs})->op =
        static_cast<std::uint8_t>(op);
  }
  void add_stmt(ast::Stmt s) {
    blocks.back().push_back(std::move(s));
    ++out.stmt_count;
  }
};

}  // namespace mpg::frontend::detail
