// SPDX-License-Identifier: Apache-2.0
// Unit tests of semantic analysis and lowering (frontend/): slots, schedules, schemes, checks.
#include <fmt/format.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "compile_helper.hpp"
#include "ir/printer.hpp"

using namespace mpg;

namespace {
std::vector<ir::StmtKind> kinds(const ir::Program& p, const std::vector<ir::StmtId>& list) {
  std::vector<ir::StmtKind> out;
  out.reserve(list.size());
  for (ir::StmtId s : list) out.push_back(p.stmts[s].kind);
  return out;
}
const ir::Block& block_of(const ir::Program& p, std::size_t rule, std::size_t alt) {
  return p.blocks[p.grammar.rules[rule].productions[alt].block];
}
}  // namespace

TEST_CASE("anbn: A[2] is evaluated where its depth is first read, left to right") {
  auto c = test::compile(test::read(test::source_dir() / "examples/anbn/anbn.mpg"));
  INFO(c->messages());
  REQUIRE(c->program);
  const ir::Program& p = *c->program;
  const ir::Block& b = block_of(p, 1, 1);  // A -> a A b
  using K = ir::StmtKind;
  CHECK(kinds(p, b.executed) ==
        std::vector<K>{K::Assert, K::Assign, K::Eval, K::Eval, K::Assign, K::Eval});
  CHECK(p.stmts[b.executed[2]].index == 1);
  CHECK(p.stmts[b.executed[3]].index == 2);
  CHECK(p.stmts[b.executed[5]].index == 3);
  // Occurrences [A, a, A, b]: A has two attribute slots, the terminals none.
  CHECK(b.layout.attr_offset == std::vector<std::uint32_t>{0, 2, 2, 4});
  CHECK(b.layout.slot_count == 4);
  // A[2].max_depth = …: the target is A[2]'s slot for max_depth.
  const ir::Expr& target = p.exprs[p.stmts[b.written[1]].target];
  CHECK(target.kind == ir::ExprKind::Attr);
  CHECK(target.index == 2);
  CHECK(target.slot ==
        2 + static_cast<std::uint32_t>(p.attribute_index(p.grammar.rules[1].lhs, target.attr)));
}

TEST_CASE("tictactoe: the simplified grammar expands to the written-out one") {
  auto simple = test::compile(test::read(test::source_dir() / "examples/tictactoe/tictactoe.mpg"));
  auto full =
      test::compile(test::read(test::source_dir() / "examples/tictactoe/tictactoe_full.mpg"));
  INFO(simple->messages() << full->messages());
  REQUIRE(simple->program);
  REQUIRE(full->program);
  ir::PrintOptions expand;
  expand.expand = true;
  CHECK(ir::print_mpg(*simple->program, expand) == ir::print_mpg(*full->program, expand));
  CHECK(ir::print_json(*simple->program, expand) == ir::print_json(*full->program, expand));
}

TEST_CASE("sequencing: the terminal scheme runs at its terminal, the Eval before endpoint") {
  auto c = test::compile(
      "grammar t\nuse sequencing\nterminal a { keywords = [\"k\"] }\nstart S\n"
      "S -> a (1.0)\n");
  INFO(c->messages());
  REQUIRE(c->program);
  const ir::Program& p = *c->program;
  using K = ir::StmtKind;
  // assert reachable, for keywords, traverse, Eval(a), S.transition = a.endpoint
  CHECK(kinds(p, block_of(p, 0, 0).executed) ==
        std::vector<K>{K::Assert, K::For, K::Expr, K::Eval, K::Assign});
  // The start block: three assignments, then producible(S) evaluates S.
  CHECK(kinds(p, p.blocks[p.start_block].executed) ==
        std::vector<K>{K::Assign, K::Assign, K::Assign, K::Eval, K::Assert, K::Assert, K::Assert});
  REQUIRE(p.start_params.size() == 3);
  CHECK(p.start_params[0].name == "initial");
  CHECK(p.user_start_param_count == 0);
}

TEST_CASE("omitted probabilities share the remaining mass; renormalize rescales") {
  auto c = test::compile("grammar g\nterminal a, b, c\nstart S\nS -> a (0.5) | b | c\n");
  REQUIRE(c->program);
  for (std::size_t i = 1; i < 3; ++i)
    CHECK(std::exp(c->program->grammar.rules[0].productions[i].log_prob) == Approx(0.25));
  SourceManager sources;
  Diagnostics d;
  frontend::CompileOptions options;
  options.renormalize = true;
  auto p = frontend::compile_text(sources, "r.mpg",
                                  "grammar g\nterminal a, b\nstart S\n"
                                  "S -> a (0.2) | b (0.2)\n",
                                  options, d);
  REQUIRE(p);
  CHECK(std::exp(p->grammar.rules[0].productions[0].log_prob) == Approx(0.5));
  REQUIRE(d.all().size() == 1);
  CHECK(d.all()[0].warning == Warning::Renormalized);
}

TEST_CASE("every semantic error of a file is reported in one run, in source order") {
  auto c = test::compile(
      "grammar g\nterminal a\nattributes S { synthesized n: int }\nstart S\n"
      "S -> a b (0.5) | a (0.6)\nT -> T (1.0)\n");
  CHECK_FALSE(c->program);
  std::string m = c->messages();
  INFO(m);
  CHECK(m.find("undefined symbol 'b'") != std::string::npos);
  CHECK(m.find("unreachable") != std::string::npos);
  CHECK(m.find("'T' is unproductive") != std::string::npos);
  CHECK(m.find("undefined symbol 'b'") < m.find("'T' is unproductive"));
}

TEST_CASE("start parameters are typed, defaulted and read-only") {
  auto ok = test::compile(
      "grammar g\nterminal a\nattributes S { inherited k: int }\n"
      "start S(k: int = 4) { S.k = k + 1 }\nS -> a (1.0)\n");
  INFO(ok->messages());
  REQUIRE(ok->program);
  CHECK(ok->program->start_params.size() == 1);
  auto bad = test::compile(
      "grammar g\nterminal a\nattributes S { inherited k: int }\n"
      "start S(k: int = \"x\") { k = 2 }\nS -> a (1.0)\n");
  CHECK_FALSE(bad->program);
  CHECK(bad->messages().find("read-only") != std::string::npos);
  CHECK(bad->messages().find("'string' where 'int' is expected") != std::string::npos);
}

TEST_CASE("threaded attributes may be written on both sides and read after evaluation") {
  auto c = test::compile(
      "grammar g\nterminal a\nattributes S, B { threaded n: int = 0 }\nstart S\n"
      "S -> B (1.0) { B.n = S.n + 1; assert producible(B); S.n = B.n }\n"
      "B -> a (1.0) { B.n = B.n * 2 }\n");
  INFO(c->messages());
  CHECK(c->program);
  // A child's threaded attribute written after the child is evaluated never reaches it
  // (issue 25, item 2): an error like the inherited one, with the evaluation point as a note.
  auto late = test::compile(
      "grammar g\nterminal a\nattributes S, B { threaded n: int = 0 }\nstart S\n"
      "S -> B (1.0) { B.n = S.n + 1; assert producible(B); S.n = B.n; B.n = 0 }\n"
      "B -> a (1.0) { B.n = B.n * 2 }\n");
  CHECK_FALSE(late->program);
  CHECK(late->messages().find("threaded attribute 'B.n' is assigned after 'B' is evaluated") !=
        std::string::npos);
  CHECK(late->messages().find("note: 'B' is evaluated here") != std::string::npos);
}

TEST_CASE("a module cannot define rules and must be named as used") {
  SourceManager sources;
  Diagnostics d;
  frontend::CompileOptions options;
  options.resolve_module = [](std::string_view n) -> std::optional<std::string> {
    if (n == "bad") return std::string("module bad\nterminal x\nS -> x (1.0)\n");
    if (n == "misnamed") return std::string("module other\n");
    return std::nullopt;
  };
  CHECK_FALSE(frontend::compile_text(sources, "m.mpg",
                                     "grammar g\nuse bad\nterminal a\n"
                                     "start S\nS -> a (1.0)\n",
                                     options, d));
  std::ostringstream out;
  d.print(out, sources);
  CHECK(out.str().find("modules cannot define rules") != std::string::npos);
  Diagnostics d2;
  CHECK_FALSE(frontend::compile_text(sources, "m2.mpg", "grammar g\nuse misnamed\n", options, d2));
  CHECK(d2.all()[0].message.find("must start with 'module misnamed'") != std::string::npos);
}

TEST_CASE("the expression and statement arenas are sized once, from the parser's node counts") {
  auto c = test::compile(R"(grammar sized
terminal a, b
attributes nonterminal {
  inherited budget: int = 3
  synthesized size: int
}
start S
S -> a T b (1.0) {
  T.budget = S.budget - 1
  S.size = T.size + 2
}
T -> a (1.0) {
  T.size = len([1, 2])
}
)");
  INFO(c->messages());
  REQUIRE(c->program);
  const ir::Program& p = *c->program;
  // By hand: the default 3 (1); S's block: Attr, Attr, Int, Binary twice (8); T's block: Attr,
  // Call, List, Int, Int (5).
  CHECK(p.exprs.size() == 14);
  // The default is lowered before the arenas are sized and counted again in the reservation.
  CHECK(p.exprs.capacity() == 15);
  // Written statements 2 + 1, Eval points 3 + 1 and the start block's Eval of S.
  CHECK(p.stmts.size() == 8);
  CHECK(p.stmts.capacity() == 8);
}

TEST_CASE("a grammar of 6,000 rules compiles with its arenas sized exactly") {
  // About 700 kB of source: the tree's pool starts with a block of more than 4 MiB (the
  // huge-page path) and the arenas hold hundreds of thousands of nodes.
  constexpr int kRules = 6000;
  std::string text =
      "grammar chain\nterminal t\nattributes nonterminal {\n"
      "  inherited budget: int = 10\n  synthesized size: int\n}\nstart N0\n";
  for (int i = 0; i < kRules; ++i) {
    if (i + 1 < kRules)
      text += fmt::format(
          "N{0} -> t N{1} t (0.5) {{\n  N{1}.budget = N{0}.budget - 1\n"
          "  N{0}.size = N{1}.size + 1\n}}\n  | t (0.5) {{ N{0}.size = 1 }}\n",
          i, i + 1);
    else
      text += fmt::format("N{} -> t {{ N{}.size = 1 }}\n", i, i);
  }
  REQUIRE(text.size() > (std::size_t{512} << 10));
  auto c = test::compile(std::move(text));
  INFO(c->messages());
  REQUIRE(c->program);
  const ir::Program& p = *c->program;
  CHECK(p.grammar.production_count() == 2 * kRules - 1);
  // By hand: a chain rule's blocks make Attr, Attr, Int, Binary twice and Attr, Int once (10);
  // the last rule's Attr, Int (2); the default 10 (1).
  CHECK(p.exprs.size() == 10 * (kRules - 1) + 2 + 1);
  CHECK(p.exprs.capacity() == p.exprs.size() + 1);  // the default is counted again
  // Written statements 2 + 1 and Eval points 3 + 1 per chain rule, 1 + 1 for the last rule,
  // and the start block's Eval.
  CHECK(p.stmts.size() == 7 * (kRules - 1) + 2 + 1);
  CHECK(p.stmts.capacity() == p.stmts.size());
}
