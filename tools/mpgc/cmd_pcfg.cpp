// SPDX-License-Identifier: Apache-2.0
// `mpgc parse`, `mpgc sample`, `mpgc fit`: the PCFG engine (grammar/) on the command line
// (tools/): load the grammar, read demonstrations, call the engine, print text or one JSON
// object (docs/pcfg.md). `parse` prints through grammar/parse_output.hpp, streamed: it holds
// the distinct sequences and their results, never the document.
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
#include "grammar/parse_output.hpp"
#include "grammar/rounding.hpp"
#include "grammar/sampler.hpp"
#include "ir/demos.hpp"
#include "ir/printer.hpp"
#include "report/graph.hpp"
#include "tools/mpgc/driver.hpp"
#include "tools/mpgc/json_output.hpp"
#include "util/buffered_output.hpp"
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

json terminals_json(const ir::SymbolTable& symbols, const grammar::Sequence& s) {
  json a = json::array();
  for (ir::SymbolId id : s) a.push_back(symbols.name(id));
  return a;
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
  const grammar::ParseListing listing{.grammar = *e->compiled,
                                      .grammar_name = e->loaded.program->name,
                                      .demos_path = o.demos,
                                      .lines = demos->lines,
                                      .slot = slot,
                                      .corpus = corpus,
                                      .scored = scored,
                                      .all_ok = all_ok,
                                      .summary = o.summary,
                                      .tree = o.tree};
  BufferedWriter out;
  if (o.json)
    grammar::write_parse_json(out, listing, errors.dump(2));
  else
    grammar::write_parse_text(out, listing);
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
  BufferedWriter out;
  for (const grammar::Sequence& s : *samples) {
    grammar::put_sequence(out, symbols, s);
    out.put('\n');
    out.maybe_flush();
  }
  return kExitOk;
}

// --- mpgc fit ---------------------------------------------------------------------------------

struct FitOpts {
  std::string grammar, demos, output;
  double tolerance = 1e-9, floor = 1e-6;
  int max_iterations = 200, threads = 0, digits = grammar::kDefaultDigits;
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
  // What is written: the fit rounded to --digits, scored again on the same corpus.
  ir::Program program = *e->loaded.program;
  grammar::apply_log_probs(*e->compiled, em->log_probs, program.grammar);
  auto rounded = grammar::round_fit(*e->compiled, corpus, program, o.digits);
  if (!rounded) {
    fail("fit", rounded.error());
    return failed();
  }
  const std::vector<double>& written = rounded->log_probs;
  const double written_log_likelihood = rounded->log_likelihood;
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
                       {"probability", std::exp(written[p])},
                       {"log_prob", number_or_null(written[p])}});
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
                {"log_likelihood", written_log_likelihood},
                {"unrounded_log_likelihood", em->log_likelihood},
                {"digits", o.digits},
                {"productions", std::move(prods)}};
    std::cout << out.dump(2) << '\n';
    return kExitOk;
  }
  const char* why = em->unambiguous ? "converged: one parse tree per demonstration, exact counts"
                    : em->converged ? "converged"
                                    : "stopped at --max-iterations";
  std::string text = fmt::format(
      "fit: {} E-step{} ({}); log-likelihood {:.9g} -> {:.9g} nats over {} demonstrations "
      "({:.9g} before rounding to {} digits)\n",
      em->iterations, em->iterations == 1 ? "" : "s", why, em->initial_log_likelihood,
      written_log_likelihood, corpus.total(), em->log_likelihood, o.digits);
  for (std::uint32_t p = 0; p < g.production_count(); ++p) {
    std::string rhs;
    for (std::uint32_t c : g.rhs(p)) rhs += " " + symbols.name(g.symbol_of(c));
    text += fmt::format("  {} ->{}  ({})\n", symbols.name(g.symbol_of(g.lhs(p))), rhs,
                        ir::format_probability(written[p]));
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
    cmd->add_option("-j,--threads", o->threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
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
    cmd->add_option("--digits", o->digits,
                    "Significant digits of the written probabilities (4; 1..15), each rule "
                    "still summing to 1")
        ->check(CLI::Range(1, 15));
    cmd->add_option("-j,--threads", o->threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    cmd->add_flag("--json", o->json, "Print one JSON object on stdout (docs/pcfg.md)");
    o->memory.add_to(*cmd);
    o->flags.add_to(*cmd);
    cmd->callback([o, &registry] { registry.action = [o] { return run_fit(*o); }; });
  }
}

}  // namespace mpg::cli
