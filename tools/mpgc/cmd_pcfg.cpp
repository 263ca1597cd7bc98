// SPDX-License-Identifier: Apache-2.0
// `mpgc parse`, `mpgc sample`, `mpgc fit`: the PCFG engine (grammar/) on the command line
// (tools/). Thin: load the grammar, read demonstrations, call the engine, print text or one JSON
// object (docs/pcfg.md). `parse` streams its output through one buffered writer, the JSON too:
// it holds the distinct sequences and their results, never the document.
#include <tbb/global_control.h>
#include <unistd.h>

#include <fmt/format.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "grammar/compiled_grammar.hpp"
#include "grammar/corpus.hpp"
#include "grammar/earley.hpp"
#include "grammar/inside_outside.hpp"
#include "grammar/sampler.hpp"
#include "ir/demos.hpp"
#include "ir/printer.hpp"
#include "report/graph.hpp"
#include "tools/mpgc/driver.hpp"
#include "tools/mpgc/json_output.hpp"
#include "tools/mpgc/stream_output.hpp"
#include "util/memory.hpp"
#include "util/threads.hpp"

namespace mpg::cli {
namespace {

using nlohmann::json;

// With --json, every error also goes into the one JSON object the command prints, so stdout
// holds a single object even when the grammar or the demonstrations cannot be read.
struct JsonErrors {
  bool on = false;
  json list = json::array();
};
JsonErrors& json_errors() {
  static JsonErrors errors;
  return errors;
}

void record(const Diagnostics& diags, const SourceManager& sources) {
  if (!json_errors().on) return;
  for (const Diagnostic& d : diags.all()) {
    if (d.severity != Severity::Error) continue;
    json j = {{"message", d.message}};
    if (d.range.valid() && d.range.file < sources.size()) {
      const SourceFile& f = sources.file(d.range.file);
      const LineColumn lc = f.line_column(d.range.begin);
      j["file"] = f.name();
      j["line"] = lc.line;
      j["column"] = lc.column;
    }
    json_errors().list.push_back(std::move(j));
  }
}

/// Exit status 1; with --json, first the object {"ok": false, "errors": [...]}.
int failed() {
  if (json_errors().on)
    std::cout << json({{"ok", false}, {"errors", json_errors().list}}).dump(2) << '\n';
  return kExitDiagnostics;
}

void print_errors(const Diagnostics& diags, const SourceManager& sources, bool to_json = true) {
  if (to_json) record(diags, sources);
  if (diags.all().empty()) return;
  std::ostringstream out;
  diags.print(out, sources, ::isatty(STDERR_FILENO) != 0);
  std::cerr << out.str();
  std::cerr.flush();
}

/// A driver-level error: on stderr, and with --json also in the command's JSON object.
void fail(const std::string& command, const std::string& message) {
  if (json_errors().on) json_errors().list.push_back({{"message", message}});
  print_command_error(command, message);
}

/// The grammar, compiled for the engine; nullopt after printing why not.
struct Engine {
  Loaded loaded;
  std::optional<grammar::CompiledGrammar> compiled;
};

std::unique_ptr<Engine> load_engine(const std::string& command, const std::string& path,
                                    const CompileFlags& flags) {
  auto e = std::make_unique<Engine>();
  e->loaded = load_program(path, flags);
  record(e->loaded.diagnostics, e->loaded.sources);
  if (!e->loaded.program) return nullptr;
  auto c =
      grammar::CompiledGrammar::compile(e->loaded.program->symbols, e->loaded.program->grammar);
  if (!c) {
    fail(command, fmt::format("{}: {}", path, c.error()));
    return nullptr;
  }
  e->compiled = std::move(*c);
  return e;
}

/// Demonstrations files from this size on (bytes) get the heap on huge pages (advise_huge_heap).
constexpr std::size_t kLargeDemonstrations = std::size_t{2} << 20;

/// Whether `path` is a demonstrations file large enough for its command to start the worker
/// threads at once (WorkerThreads): the size from which load_demos puts the heap on huge pages.
bool large_demonstrations(const std::string& path) {
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  return !error && size >= kLargeDemonstrations;
}

std::optional<ir::Demonstrations> load_demos(const std::string& path, Engine& e) {
  std::string error;
  auto text = read_file(path, error);
  Diagnostics diags;
  if (!text) {
    diags.error({}, error);
    print_errors(diags, e.loaded.sources);
    return std::nullopt;
  }
  // A large file becomes as many small vectors, one per demonstration: on huge pages too.
  if (text->size() >= kLargeDemonstrations) advise_huge_heap(4 * text->size());
  const FileId f = e.loaded.sources.add(path, std::move(*text));
  // As many reading threads as -j allows the parse (the result is the same for any number).
  const auto threads = static_cast<unsigned>(
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  auto d = ir::read_demonstrations(e.loaded.sources, f, std::as_const(e.loaded.program->symbols),
                                   diags, threads);
  print_errors(diags, e.loaded.sources);
  return d;
}

/// Appends the names of `s`, separated by spaces.
void put_names(StdoutWriter& out, const ir::SymbolTable& symbols, const grammar::Sequence& s) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i != 0) out.put(' ');
    out.put(symbols.name(s[i]));
  }
}

json terminals_json(const ir::SymbolTable& symbols, const grammar::Sequence& s) {
  json a = json::array();
  for (ir::SymbolId id : s) a.push_back(symbols.name(id));
  return a;
}

/// JSON text that a parse document repeats, dumped once by nlohmann::json (so the streamed
/// document is byte for byte what dumping one object gives): every symbol's name as a JSON
/// string, by symbol id, and every production's probability, by flat index.
struct JsonText {
  std::vector<std::string> names, probabilities;

  explicit JsonText(const grammar::CompiledGrammar& g) {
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
std::vector<std::string> production_suffixes(const grammar::CompiledGrammar& g) {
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
void put_tree_text(StdoutWriter& out, const grammar::CompiledGrammar& g,
                   const std::vector<std::string>& suffixes, const grammar::ParseTree& tree,
                   std::string_view margin) {
  if (tree.nodes.empty()) return;
  const ir::SymbolTable& symbols = g.symbols();
  static const std::string kIndent(std::size_t{2} * kTreeIndentCap, ' ');
  std::vector<std::pair<std::uint32_t, std::uint32_t>> stack{{0, 0}};  // node, depth
  while (!stack.empty()) {
    auto [node, depth] = stack.back();
    stack.pop_back();
    const grammar::ParseTree::Node& nd = tree.nodes[node];
    out.put(margin);
    out.put(std::string_view(kIndent).substr(0, std::size_t{2} * std::min(depth, kTreeIndentCap)));
    if (depth > kTreeIndentCap) out.format("[depth {}] ", depth);
    out.put(symbols.name(nd.symbol));
    if (nd.production != grammar::kNone) out.put(suffixes[nd.production]);
    out.put('\n');
    const auto kids = tree.children(node);
    for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back({*it, depth + 1});
  }
}

/// Appends the Viterbi tree as one-line JSON (": " and ", " as in the rest of the document)
/// while walking it (no document in memory, no recursion): alternative, begin, children, end,
/// probability, rule, symbol per production node; begin, end, symbol per terminal (the order
/// nlohmann::json sorts keys in).
void put_tree_json(StdoutWriter& out, const grammar::CompiledGrammar& g, const JsonText& text,
                   const grammar::ParseTree& tree) {
  struct Open {
    std::uint32_t node;
    std::size_t next;
  };
  auto open = [&](std::uint32_t id) {
    const grammar::ParseTree::Node& n = tree.nodes[id];
    if (n.production == grammar::kNone) {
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
    const grammar::ParseTree::Node& n = tree.nodes[top.node];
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

/// Reports every demonstration outside the language at its failing terminal. Returns true when
/// all of them parse.
bool report_failures(const ir::Demonstrations& demos, const std::vector<std::uint32_t>& slot,
                     const grammar::Corpus& corpus, const grammar::CorpusScore& scored,
                     const Engine& e, json* errors) {
  Diagnostics diags;
  const std::string& gname = e.loaded.program->name;
  for (std::size_t i = 0; i < slot.size(); ++i) {
    const grammar::ParseResult& r = scored.results[slot[i]];
    if (r.ok) continue;
    const grammar::Sequence& seq = corpus.sequences[slot[i]];
    std::string message;
    const SourceRange at = r.over_budget
                               ? demos.ranges[i]
                               : ir::word_range(e.loaded.sources, demos.ranges[i], r.fail_position);
    if (r.over_budget) {
      message = MemoryFlag::over_budget(seq.size());
    } else if (r.fail_position < seq.size()) {
      message = fmt::format(
          "demonstration is not in the language of '{}': no derivation continues with '{}' "
          "(terminal {})",
          gname, e.loaded.program->symbols.name(seq[r.fail_position]), r.fail_position + 1);
    } else {
      message = fmt::format(
          "demonstration is not in the language of '{}': it ends after {} terminals, before a "
          "derivation of the start symbol is complete",
          gname, seq.size());
    }
    diags.error(at, message);
    if (errors) {
      const LineColumn lc = e.loaded.sources.file(at.file).line_column(at.begin);
      errors->push_back({{"file", e.loaded.sources.file(at.file).name()},
                         {"line", lc.line},
                         {"column", lc.column},
                         {"position", r.over_budget ? json(nullptr) : json(r.fail_position)},
                         {"message", message}});
    }
  }
  print_errors(diags, e.loaded.sources, false);
  return diags.error_count() == 0;
}

// --- mpgc parse -------------------------------------------------------------------------------

struct ParseOpts {
  std::string grammar, demos, plot;
  std::size_t plot_demo = 1;  ///< 1-based index of the demonstration --plot draws
  bool tree = false, json = false, summary = false;
  int threads = 0;
  CompileFlags flags;
  MemoryFlag memory;
};

/// --plot: the Viterbi tree of demonstration o.plot_demo (checked to be one of them) drawn
/// through Graphviz (Fig. 9). Returns false after reporting why it was not written.
bool plot_viterbi_tree(const ParseOpts& o, const Engine& e, const ir::Demonstrations& demos,
                       const grammar::Corpus& corpus, const std::vector<std::uint32_t>& slot) {
  const std::size_t i = o.plot_demo - 1;
  grammar::ParseWorkspace ws;
  const grammar::ParseResult r =
      grammar::parse(*e.compiled, corpus.sequences[slot[i]], ws, {.tree = true});
  if (!r.ok || !r.tree) {
    fail("parse", fmt::format("{}:{}: --plot: demonstration {} is not in the language, so it has "
                              "no parse tree",
                              o.demos, demos.lines[i], o.plot_demo));
    return false;
  }
  std::string error;
  if (!report::write_graph(grammar::tree_graph(*e.compiled, *r.tree), o.plot, error)) {
    fail("parse", error);
    return false;
  }
  return true;
}

/// What `parse` prints from: the demonstrations (lines and ranges; their sequences were moved
/// into the corpus), each one's distinct index, and the results.
struct Parsed {
  const ParseOpts& o;
  const Engine& e;
  const ir::Demonstrations& demos;
  const std::vector<std::uint32_t>& slot;
  const grammar::Corpus& corpus;
  const grammar::CorpusScore& scored;
  bool all_ok;
};

/// One demonstration's object of the `sequences` array, keys sorted as nlohmann::json does.
void put_sequence_json(StdoutWriter& out, const Parsed& p, const JsonText& text, std::size_t i) {
  const grammar::ParseResult& r = p.scored.results[p.slot[i]];
  const grammar::Sequence& seq = p.corpus.sequences[p.slot[i]];
  out.put("    {\n");
  if (!r.ok && !r.over_budget) out.format("      \"fail_position\": {},\n", r.fail_position);
  out.format("      \"line\": {},\n", p.demos.lines[i]);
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
      put_tree_json(out, *p.e.compiled, text, *r.tree);
    }
    out.format(",\n      \"viterbi_log_likelihood\": {}", json(r.viterbi_log_prob).dump());
  }
  out.put("\n    }");
}

/// The one JSON object of `parse --json`, streamed in the order nlohmann::json sorts its keys;
/// `errors` is dumped as one value (it holds the failures only).
void put_parse_json(const Parsed& p, const json& errors) {
  StdoutWriter out;
  const JsonText text(*p.e.compiled);
  std::string errors_text = errors.dump(2);  // indented one level deeper below
  for (std::size_t at = 0; (at = errors_text.find('\n', at)) != std::string::npos; at += 3)
    errors_text.replace(at, 1, "\n  ");
  out.format("{{\n  \"demonstrations\": {},\n  \"distinct\": {},\n  \"errors\": {},\n",
             p.slot.size(), p.corpus.distinct(), errors_text);
  out.format("  \"grammar\": {},\n  \"log_likelihood\": {},\n  \"ok\": {}",
             json(p.e.loaded.program->name).dump(), number_or_null(p.scored.log_likelihood).dump(),
             p.all_ok);
  if (!p.o.summary) {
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

/// The text of `parse`: a line per demonstration and its result (and tree), then the total.
void put_parse_text(const Parsed& p) {
  StdoutWriter out;
  const ir::SymbolTable& symbols = p.e.loaded.program->symbols;
  const std::vector<std::string> suffixes =
      p.o.tree ? production_suffixes(*p.e.compiled) : std::vector<std::string>();
  for (std::size_t i = 0; i < p.slot.size() && !p.o.summary; ++i) {
    const grammar::ParseResult& r = p.scored.results[p.slot[i]];
    out.format("{}:{}: ", p.o.demos, p.demos.lines[i]);
    put_names(out, symbols, p.corpus.sequences[p.slot[i]]);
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
      if (r.tree) put_tree_text(out, *p.e.compiled, suffixes, *r.tree, "    ");
    }
    out.maybe_flush();
  }
  out.format("total log-likelihood {:.9g} nats ({} demonstrations, {} distinct)\n",
             p.scored.log_likelihood, p.slot.size(), p.corpus.distinct());
}

int run_parse(const ParseOpts& o) {
  json_errors().on = o.json;
  o.memory.apply();
  const WorkerThreads workers(o.threads, large_demonstrations(o.demos));
  auto e = load_engine("parse", o.grammar, o.flags);
  if (!e) return failed();
  auto demos = load_demos(o.demos, *e);
  if (!demos) return failed();
  // A usage error (exit 2), checked before any parse.
  if (!o.plot.empty() && (o.plot_demo < 1 || o.plot_demo > demos->sequences.size())) {
    fail("parse", fmt::format("--plot-demo {}: {} has demonstrations 1 to {}", o.plot_demo, o.demos,
                              demos->sequences.size()));
    if (o.json) failed();  // prints the command's one JSON object
    return kExitUsage;
  }
  std::vector<std::uint32_t> slot;
  const grammar::Corpus corpus = grammar::Corpus::from(std::move(demos->sequences), slot);
  const grammar::CorpusScore scored =
      grammar::score(*e->compiled, corpus, {.trees = o.tree && !o.summary});
  json errors = json::array();
  bool all_ok = report_failures(*demos, slot, corpus, scored, *e, o.json ? &errors : nullptr);
  if (!o.plot.empty() && !plot_viterbi_tree(o, *e, *demos, corpus, slot)) {
    if (o.json) errors.push_back(json_errors().list.back());
    all_ok = false;
  }
  const Parsed parsed{o, *e, *demos, slot, corpus, scored, all_ok};
  if (o.json)
    put_parse_json(parsed, errors);
  else
    put_parse_text(parsed);
  return all_ok ? kExitOk : kExitDiagnostics;
}

// --- mpgc sample ------------------------------------------------------------------------------

struct SampleOpts {
  std::string grammar;
  std::size_t n = 10;
  std::uint64_t seed = 0;
  std::uint32_t max_depth = 10000;
  bool json = false;
  CompileFlags flags;
};

int run_sample(const SampleOpts& o) {
  json_errors().on = o.json;
  auto e = load_engine("sample", o.grammar, o.flags);
  if (!e) return failed();
  auto samples = grammar::sample(*e->compiled, o.n, o.seed, {.max_depth = o.max_depth});
  if (!samples) {
    fail("sample", fmt::format("{}: {}", o.grammar, samples.error()));
    return failed();
  }
  const ir::SymbolTable& symbols = e->loaded.program->symbols;
  if (o.json) {
    std::vector<const grammar::ParseTree*> trees;
    json seqs = json::array();
    grammar::ParseWorkspace ws;
    for (const grammar::Sequence& s : *samples) {
      const grammar::ParseResult r = grammar::parse(*e->compiled, s, ws);
      seqs.push_back({{"terminals", terminals_json(symbols, s)},
                      {"log_likelihood", number_or_null(r.log_prob)}});
    }
    json out = {{"ok", true},
                {"grammar", e->loaded.program->name},
                {"seed", o.seed},
                {"n", o.n},
                {"sequences", std::move(seqs)}};
    std::cout << out.dump(2) << '\n';
    return kExitOk;
  }
  StdoutWriter out;
  for (const grammar::Sequence& s : *samples) {
    put_names(out, symbols, s);
    out.put('\n');
    out.maybe_flush();
  }
  return kExitOk;
}

// --- mpgc fit ---------------------------------------------------------------------------------

struct FitOpts {
  std::string grammar, demos, output;
  double tolerance = 1e-9, floor = 1e-6;
  int max_iterations = 200, threads = 0;
  bool json = false;
  CompileFlags flags;
  MemoryFlag memory;
};

int run_fit(const FitOpts& o) {
  json_errors().on = o.json;
  o.memory.apply();
  const WorkerThreads workers(o.threads, large_demonstrations(o.demos));
  auto e = load_engine("fit", o.grammar, o.flags);
  if (!e) return failed();
  auto demos = load_demos(o.demos, *e);
  if (!demos) return failed();
  std::vector<std::uint32_t> slot;
  const grammar::Corpus corpus = grammar::Corpus::from(std::move(demos->sequences), slot);
  // Name every demonstration outside the language before EM, at its position.
  const grammar::CorpusScore scored = grammar::score(*e->compiled, corpus);
  if (!report_failures(*demos, slot, corpus, scored, *e, &json_errors().list)) return failed();
  auto em = grammar::reestimate(
      *e->compiled, corpus,
      {.tolerance = o.tolerance, .max_iterations = o.max_iterations, .floor = o.floor});
  if (!em) {
    fail("fit", em.error());
    return failed();
  }
  ir::Program program = *e->loaded.program;
  grammar::apply_log_probs(*e->compiled, em->log_probs, program.grammar);
  std::string error;
  if (!write_file_atomic(o.output, ir::print_mpg(program), error)) {
    fail("fit", error);
    return failed();
  }
  const grammar::CompiledGrammar& g = *e->compiled;
  const ir::SymbolTable& symbols = program.symbols;
  if (o.json) {
    json prods = json::array();
    for (std::uint32_t p = 0; p < g.production_count(); ++p) {
      json rhs = json::array();
      for (std::uint32_t c : g.rhs(p)) rhs.push_back(symbols.name(g.symbol_of(c)));
      prods.push_back({{"lhs", symbols.name(g.symbol_of(g.lhs(p)))},
                       {"rhs", std::move(rhs)},
                       {"probability", std::exp(em->log_probs[p])},
                       {"log_prob", number_or_null(em->log_probs[p])}});
    }
    json out = {{"ok", true},
                {"grammar", program.name},
                {"output", o.output},
                {"demonstrations", corpus.total()},
                {"distinct", corpus.distinct()},
                {"iterations", em->iterations},
                {"converged", em->converged},
                {"unambiguous", em->unambiguous},
                {"initial_log_likelihood", em->initial_log_likelihood},
                {"log_likelihood", em->log_likelihood},
                {"productions", std::move(prods)}};
    std::cout << out.dump(2) << '\n';
    return kExitOk;
  }
  const char* why = em->unambiguous ? "converged: one parse tree per demonstration, exact counts"
                    : em->converged ? "converged"
                                    : "stopped at --max-iterations";
  std::string text = fmt::format(
      "fit: {} E-step{} ({}); log-likelihood {:.9g} -> {:.9g} nats over {} demonstrations\n",
      em->iterations, em->iterations == 1 ? "" : "s", why, em->initial_log_likelihood,
      em->log_likelihood, corpus.total());
  for (std::uint32_t p = 0; p < g.production_count(); ++p) {
    std::string rhs;
    for (std::uint32_t c : g.rhs(p)) rhs += " " + symbols.name(g.symbol_of(c));
    text += fmt::format("  {} ->{}  ({})\n", symbols.name(g.symbol_of(g.lhs(p))), rhs,
                        ir::format_probability(em->log_probs[p]));
  }
  text += fmt::format("wrote {}\n", o.output);
  std::fputs(text.c_str(), stdout);
  return kExitOk;
}

}  // namespace

void add_pcfg_commands(Registry& registry) {
  {
    auto* cmd = registry.root.add_subcommand(
        "parse",
        "Parse demonstrations with a grammar's PCFG: log-likelihood per demonstration "
        "(nats), Viterbi tree, total");
    auto o = std::make_shared<ParseOpts>();
    cmd->add_option("GRAMMAR", o->grammar, "Grammar file (.mpg)")->required();
    cmd->add_option("--demos", o->demos, "Demonstrations file (one per line)")->required();
    cmd->add_flag("--tree", o->tree, "Print each demonstration's Viterbi parse tree");
    cmd->add_flag("--json", o->json, "Print one JSON object on stdout (docs/pcfg.md)");
    cmd->add_option(
        "--plot", o->plot,
        "Figure of a demonstration's Viterbi tree, laid out by Graphviz (.svg or .png)");
    cmd->add_option("--plot-demo", o->plot_demo,
                    "Which demonstration --plot draws (1-based, in file order)")
        ->capture_default_str();
    cmd->add_flag("--summary", o->summary,
                  "Print the total and the counts only, no line per demonstration");
    cmd->add_option("-j,--threads", o->threads, "Worker threads (default: all cores)");
    o->memory.add_to(*cmd);
    o->flags.add_to(*cmd);
    cmd->callback([o, &registry] { registry.action = [o] { return run_parse(*o); }; });
  }
  {
    auto* cmd = registry.root.add_subcommand(
        "sample", "Sample terminal sequences from a grammar's PCFG (same seed, same output)");
    auto o = std::make_shared<SampleOpts>();
    cmd->add_option("GRAMMAR", o->grammar, "Grammar file (.mpg)")->required();
    cmd->add_option("-n", o->n, "Number of sequences")->capture_default_str();
    cmd->add_option("--seed", o->seed, "Seed of the xoshiro256** generator")->capture_default_str();
    cmd->add_option("--max-depth", o->max_depth,
                    "Depth limit of derivations (deeper ones are an error)")
        ->capture_default_str();
    cmd->add_flag("--json", o->json, "Print one JSON object on stdout (docs/pcfg.md)");
    o->flags.add_to(*cmd);
    cmd->callback([o, &registry] { registry.action = [o] { return run_sample(*o); }; });
  }
  {
    auto* cmd = registry.root.add_subcommand(
        "fit",
        "Re-estimate a grammar's production probabilities from demonstrations "
        "(inside-outside EM); structure and names are kept");
    auto o = std::make_shared<FitOpts>();
    cmd->add_option("GRAMMAR", o->grammar, "Grammar file (.mpg)")->required();
    cmd->add_option("--demos", o->demos, "Demonstrations file (one per line)")->required();
    cmd->add_option("-o,--output", o->output, "Output grammar file (- for stdout)")->required();
    cmd->add_option("--tolerance", o->tolerance,
                    "Stop when ln p(D|G) improves by less than this, relative to |ln p(D|G)|")
        ->capture_default_str();
    cmd->add_option("--max-iterations", o->max_iterations, "Most E-steps")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    cmd->add_option("--floor", o->floor,
                    "Smallest probability of a production (zero-count policy, docs/pcfg.md)")
        ->capture_default_str()
        ->check(CLI::Range(1e-300, 0.5));
    cmd->add_option("-j,--threads", o->threads, "Worker threads (default: all cores)");
    cmd->add_flag("--json", o->json, "Print one JSON object on stdout (docs/pcfg.md)");
    o->memory.add_to(*cmd);
    o->flags.add_to(*cmd);
    cmd->callback([o, &registry] { registry.action = [o] { return run_fit(*o); }; });
  }
}

}  // namespace mpg::cli
