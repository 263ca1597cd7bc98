// SPDX-License-Identifier: Apache-2.0
// The parse listing's text and JSON (grammar/parse_output.hpp), streamed through one buffered
// writer: trees are walked iteratively, so a tree of any depth costs O(its output), and the JSON
// is byte for byte what dumping one nlohmann::json object gives, without the object in memory.
#include "grammar/parse_output.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "grammar/earley.hpp"

namespace mpg::grammar {
namespace {

using nlohmann::json;

/// JSON text that a parse document repeats, dumped once by nlohmann::json (so the streamed
/// document is byte for byte what dumping one object gives): every symbol's name as a JSON
/// string, by symbol id, and every production's probability, by flat index.
struct JsonText {
  std::vector<std::string> names, probabilities;

  explicit JsonText(const CompiledGrammar& g) {
    const ir::SymbolTable& symbols = g.symbols();
    names.reserve(symbols.size());
    for (std::size_t id = 0; id < symbols.size(); ++id)
      names.push_back(json(symbols.name(static_cast<ir::SymbolId>(id))).dump());
    probabilities.reserve(g.production_count());
    for (std::uint32_t p = 0; p < g.production_count(); ++p)
      probabilities.push_back(json(g.prob(p)).dump());
  }
};

/// Tree lines deeper than this start with a depth marker instead of more indentation, so a
/// line costs O(kTreeIndentCap + its symbols) and a tree O(output) however deep it is.
constexpr std::uint32_t kTreeIndentCap = 32;

/// What every text tree line of a production ends with, formatted once per grammar:
/// " -> a B c  (0.7)".
std::vector<std::string> production_suffixes(const CompiledGrammar& g) {
  const ir::SymbolTable& symbols = g.symbols();
  std::vector<std::string> suffixes(g.production_count());
  for (std::uint32_t p = 0; p < g.production_count(); ++p) {
    std::string& s = suffixes[p];
    s = " ->";
    for (std::uint32_t code : g.rhs(p)) s.append(" ").append(symbols.name(g.symbol_of(code)));
    s += fmt::format("  ({:.6g})", g.prob(p));
  }
  return suffixes;
}

/// Appends the Viterbi tree as text, one node per line, two spaces per level (capped),
/// iteratively; `suffixes` from production_suffixes.
void put_tree_text(BufferedWriter& out, const CompiledGrammar& g,
                   const std::vector<std::string>& suffixes, const ParseTree& tree,
                   std::string_view margin) {
  if (tree.nodes.empty()) return;
  const ir::SymbolTable& symbols = g.symbols();
  static const std::string kIndent(std::size_t{2} * kTreeIndentCap, ' ');
  std::vector<std::pair<std::uint32_t, std::uint32_t>> stack{{0, 0}};  // node, depth
  while (!stack.empty()) {
    auto [node, depth] = stack.back();
    stack.pop_back();
    const ParseTree::Node& nd = tree.nodes[node];
    out.put(margin);
    out.put(std::string_view(kIndent).substr(0, std::size_t{2} * std::min(depth, kTreeIndentCap)));
    if (depth > kTreeIndentCap) out.format("[depth {}] ", depth);
    out.put(symbols.name(nd.symbol));
    if (nd.production != kNone) out.put(suffixes[nd.production]);
    out.put('\n');
    const auto kids = tree.children(node);
    for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back({*it, depth + 1});
  }
}

/// Appends the Viterbi tree as one-line JSON (": " and ", " as in the rest of the document)
/// while walking it (no document in memory, no recursion): alternative, begin, children, end,
/// probability, rule, symbol per production node; begin, end, symbol per terminal (the order
/// nlohmann::json sorts keys in).
void put_tree_json(BufferedWriter& out, const CompiledGrammar& g, const JsonText& text,
                   const ParseTree& tree) {
  struct Open {
    std::uint32_t node;
    std::size_t next;
  };
  auto open = [&](std::uint32_t id) {
    const ParseTree::Node& n = tree.nodes[id];
    if (n.production == kNone) {
      out.put("{\"begin\": ");
      out.put_uint(n.begin);
      out.put(", \"end\": ");
      out.put_uint(n.end);
      out.put(", \"symbol\": ");
      out.put(text.names[n.symbol]);
      out.put('}');
      return false;
    }
    out.put("{\"alternative\": ");
    out.put_uint(g.ref(n.production).alternative);
    out.put(", \"begin\": ");
    out.put_uint(n.begin);
    out.put(", \"children\": [");
    return true;
  };
  if (tree.nodes.empty()) {
    out.put("null");
    return;
  }
  std::vector<Open> stack;
  if (open(0)) stack.push_back({0, 0});
  while (!stack.empty()) {
    Open& top = stack.back();
    const ParseTree::Node& n = tree.nodes[top.node];
    if (top.next < n.child_count) {
      if (top.next != 0) out.put(", ");
      const std::uint32_t child = tree.child_ids[n.first_child + top.next++];
      if (open(child)) stack.push_back({child, 0});
      continue;
    }
    out.put("], \"end\": ");
    out.put_uint(n.end);
    out.put(", \"probability\": ");
    out.put(text.probabilities[n.production]);
    out.put(", \"rule\": ");
    out.put_uint(g.ref(n.production).rule);
    out.put(", \"symbol\": ");
    out.put(text.names[n.symbol]);
    out.put('}');
    stack.pop_back();
  }
}

/// One demonstration's object of the `sequences` array, keys sorted as nlohmann::json does.
void put_sequence_json(BufferedWriter& out, const ParseListing& p, const JsonText& text,
                       std::size_t i) {
  const ParseResult& r = p.scored.results[p.slot[i]];
  const Sequence& seq = p.corpus.sequences[p.slot[i]];
  out.put("    {\n");
  if (!r.ok && !r.over_budget) out.format("      \"fail_position\": {},\n", r.fail_position);
  out.format("      \"line\": {},\n", p.lines[i]);
  if (r.ok) out.format("      \"log_likelihood\": {},\n", json(r.log_prob).dump());
  out.format("      \"ok\": {},\n", r.ok);
  if (r.over_budget) out.put("      \"over_budget\": true,\n");
  if (r.ok)
    out.format("      \"parses\": {},\n      \"parses_saturated\": {},\n", r.parse_count,
               r.parse_count == UINT64_MAX);
  out.put("      \"terminals\": [");
  for (std::size_t k = 0; k < seq.size(); ++k) {
    out.put(k == 0 ? "\n        " : ",\n        ");
    out.put(text.names[seq[k]]);
  }
  out.put(seq.empty() ? "]" : "\n      ]");
  if (r.ok) {
    if (r.tree) {
      out.put(",\n      \"tree\": ");
      put_tree_json(out, p.grammar, text, *r.tree);
    }
    out.format(",\n      \"viterbi_log_likelihood\": {}", json(r.viterbi_log_prob).dump());
  }
  out.put("\n    }");
}

}  // namespace

void put_sequence(BufferedWriter& out, const ir::SymbolTable& symbols, const Sequence& s) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i != 0) out.put(' ');
    out.put(symbols.name(s[i]));
  }
}

// Streamed in the order nlohmann::json sorts its keys; `errors_json` is one value (it holds the
// failures only).
void write_parse_json(BufferedWriter& out, const ParseListing& p, std::string_view errors_json) {
  const JsonText text(p.grammar);
  std::string errors_text(errors_json);  // indented one level deeper below
  for (std::size_t at = 0; (at = errors_text.find('\n', at)) != std::string::npos; at += 3)
    errors_text.replace(at, 1, "\n  ");
  out.format("{{\n  \"demonstrations\": {},\n  \"distinct\": {},\n  \"errors\": {},\n",
             p.slot.size(), p.corpus.distinct(), errors_text);
  out.format(
      "  \"grammar\": {},\n  \"log_likelihood\": {},\n  \"ok\": {}",
      json(std::string(p.grammar_name)).dump(),
      (std::isfinite(p.scored.log_likelihood) ? json(p.scored.log_likelihood) : json(nullptr))
          .dump(),
      p.all_ok);
  if (!p.summary) {
    out.put(",\n  \"sequences\": [");
    for (std::size_t i = 0; i < p.slot.size(); ++i) {
      out.put(i == 0 ? "\n" : ",\n");
      put_sequence_json(out, p, text, i);
      out.maybe_flush();
    }
    out.put(p.slot.empty() ? "]" : "\n  ]");
  }
  out.put("\n}\n");
}

// A line per demonstration and its result (and tree), then the total.
void write_parse_text(BufferedWriter& out, const ParseListing& p) {
  const ir::SymbolTable& symbols = p.grammar.symbols();
  const std::vector<std::string> suffixes =
      p.tree ? production_suffixes(p.grammar) : std::vector<std::string>();
  for (std::size_t i = 0; i < p.slot.size() && !p.summary; ++i) {
    const ParseResult& r = p.scored.results[p.slot[i]];
    out.format("{}:{}: ", p.demos_path, p.lines[i]);
    put_sequence(out, symbols, p.corpus.sequences[p.slot[i]]);
    if (r.over_budget) {
      out.put("\n  over the chart memory budget (--max-memory)\n");
    } else if (!r.ok) {
      out.format("\n  not in the language (fails at terminal {})\n", r.fail_position + 1);
    } else {
      out.format("\n  log-likelihood {:.9g} nats; Viterbi {:.9g} nats; ", r.log_prob,
                 r.viterbi_log_prob);
      if (r.parse_count == UINT64_MAX)
        out.put(">= 18446744073709551615 parses\n");
      else
        out.format("{} parse{}\n", r.parse_count, r.parse_count == 1 ? "" : "s");
      if (r.tree) put_tree_text(out, p.grammar, suffixes, *r.tree, "    ");
    }
    out.maybe_flush();
  }
  out.format("total log-likelihood {:.9g} nats ({} demonstrations, {} distinct)\n",
             p.scored.log_likelihood, p.slot.size(), p.corpus.distinct());
}

std::string format_tree(const CompiledGrammar& grammar, const ParseTree& tree) {
  BufferedWriter out(nullptr);
  put_tree_text(out, grammar, production_suffixes(grammar), tree, "");
  return out.take();
}

}  // namespace mpg::grammar
