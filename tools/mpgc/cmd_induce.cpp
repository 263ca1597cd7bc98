// SPDX-License-Identifier: Apache-2.0
// `mpgc induce` and `mpgc score` (tools/): grammar induction by MCMC (grammar/induce.hpp) and the
// likelihood, prior and posterior of any grammar. The ProMP library, when given, becomes the
// inducer's abstract connectivity relation here, so grammar/ never sees runtime/.
#include <unistd.h>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "grammar/earley.hpp"
#include "grammar/induce/extend.hpp"
#include "grammar/induce/induce.hpp"
#include "grammar/induce/induce_api.hpp"
#include "grammar/induce/induce_report.hpp"
#include "grammar/induce/outliers.hpp"
#include "grammar/induce/summary.hpp"
#include "ir/build.hpp"
#include "ir/demos.hpp"
#include "ir/names.hpp"
#include "ir/printer.hpp"
#include "report/figures.hpp"
#include "report/induce_trace.hpp"
#include "runtime/library_relation.hpp"
#include "runtime/promp/library.hpp"
#include "tools/mpgc/driver.hpp"
#include "tools/mpgc/induce_common.hpp"
#include "tools/mpgc/json_output.hpp"
#include "util/threads.hpp"

namespace mpg::cli {
namespace {

using nlohmann::json;

/// The prior flags shared by induce and score.
struct PriorFlags {
  std::string prior = "description";
  double eta_rules = 5.0, eta_productions = 2.0, eta_length = 3.0;
  void add_to(CLI::App& app) {
    app.add_option(
        "--prior", prior,
        "Prior: description (default: rho integrated out and the structure's code length, "
        "no eta), marginal (rho and eta_R integrated out, Poisson structure prior), "
        "grammar-poisson (Eq. 13, the paper's), geometric-poisson, mdl, poisson-mdl, "
        "avg-poisson");
    app.add_option("--eta-rules", eta_rules,
                   "eta_R: expected number of rules (Eq. 13); induce: from the data unless given");
    app.add_option("--eta-productions", eta_productions,
                   "eta_RA: expected productions per rule (Eq. 14)");
    app.add_option("--eta-length", eta_length, "eta_r: expected symbols per production (Eq. 15)");
  }
  [[nodiscard]] induce::PriorParams params() const {
    return {eta_rules, eta_productions, eta_length};
  }
};

/// Prints `diags` on stderr, clang-style (with color on a terminal).
void print_to_stderr(const Diagnostics& diags, const SourceManager& sources) {
  if (diags.all().empty()) return;
  std::ostringstream out;
  diags.print(out, sources, ::isatty(STDERR_FILENO) != 0);
  std::cerr << out.str();
}

/// Demonstrations read into `sources` against `symbols` (unknown words interned as terminals
/// when `intern_words`, in order of first appearance).
std::optional<ir::Demonstrations> read_demos(const std::string& command, const std::string& path,
                                             SourceManager& sources, ir::SymbolTable& symbols,
                                             bool intern_words) {
  std::string error;
  auto text = read_file(path, error);
  if (!text) {
    print_command_error(command, error);
    return std::nullopt;
  }
  const FileId f = sources.add(path, std::move(*text));
  Diagnostics diags;
  auto d =
      ir::read_demonstrations(sources, f, symbols, diags,
                              intern_words ? ir::UnknownWords::intern : ir::UnknownWords::error);
  print_to_stderr(diags, sources);
  if (d && d->sequences.empty()) {
    print_command_error(command, path + ": no demonstrations");
    return std::nullopt;
  }
  return d;
}

/// With --library (and without --allow-unknown): every demonstration word must be one of the
/// library's primitives (runtime::check_demonstration_words), or the induced grammar would be
/// one `mpgc check` rejects. False after printing the errors at their words.
bool demonstrations_name_primitives(const std::string& library, const SourceManager& sources,
                                    const ir::Demonstrations& demos,
                                    const ir::SymbolTable& symbols) {
  auto lib = promp::load_library(library);
  if (!lib) {
    print_command_error("induce", lib.error());
    return false;
  }
  Diagnostics diags;
  const bool ok = runtime::check_demonstration_words(*lib, library, sources, demos, symbols, diags);
  print_to_stderr(diags, sources);
  return ok;
}

/// The grammar of `--from`: the checked program, its compact form over the problem's alphabet
/// and the ir symbol of each of its non-terminals (from_ir's order: START, then rule order).
struct FromGrammar {
  ir::Program program;
  induce::InductionGrammar grammar;
  std::vector<ir::SymbolId> ids;
  std::vector<std::uint32_t> lines;  ///< the line of each distinct demonstration
};

/// The 1-based line of each distinct demonstration (its first copy), in the corpus's order.
std::vector<std::uint32_t> distinct_lines(const ir::Demonstrations& demos) {
  std::vector<std::uint32_t> out;
  for (std::size_t i : induce::first_copies(demos.sequences)) out.push_back(demos.lines[i]);
  return out;
}

/// Loads `--from` and the demonstrations against it (new words become terminals; with
/// `library`, each word must be one of its primitives), fills
/// `problem`'s alphabet and corpus, and starts the search from the grammar extended to the
/// demonstrations it does not generate.
std::optional<FromGrammar> load_from(const std::string& path, const std::string& demos_path,
                                     const std::string& library,
                                     induce::InductionProblem& problem) {
  Loaded loaded = load_program(path, CompileFlags{});
  if (!loaded.program) return std::nullopt;
  FromGrammar f{std::move(*loaded.program), {}, {}, {}};
  SourceManager sources;
  auto demos = read_demos("induce", demos_path, sources, f.program.symbols, true);
  if (!demos) return std::nullopt;
  if (!library.empty() &&
      !demonstrations_name_primitives(library, sources, *demos, f.program.symbols))
    return std::nullopt;
  induce::InductionProblem alphabet =
      induce::alphabet_problem(f.program.symbols, f.program.grammar, demos->sequences);
  problem.alphabet = std::move(alphabet.alphabet);
  problem.corpus = std::move(alphabet.corpus);
  f.lines = distinct_lines(*demos);
  auto g = induce::from_ir(f.program.symbols, f.program.grammar, problem.alphabet);
  if (!g) {
    print_command_error("induce", path + ": " + g.error());
    return std::nullopt;
  }
  f.grammar = std::move(*g);
  f.ids.push_back(f.program.grammar.start);
  for (const ir::Rule& r : f.program.grammar.rules)
    if (r.lhs != f.program.grammar.start) f.ids.push_back(r.lhs);
  problem.initial = induce::extend_grammar(f.grammar, problem.corpus, problem.alphabet.size());
  auto pinned = induce::written_blocks(f.program, f.ids);
  if (!pinned.empty())
    problem.admissible = [from = f.grammar,
                          pinned = std::move(pinned)](const induce::InductionGrammar& candidate) {
      return induce::keeps_productions(from, pinned, candidate);
    };
  return f;
}

struct InduceFlags {
  std::string demos, from, library, output, trace, plot, mode = "default", chunk, schedule,
                                                         tie_break;
  std::string op_weights;
  std::vector<std::string> keywords;
  int iterations = 400, chains = 16, threads = 0, digits = induce::kDefaultDigits;
  std::uint64_t seed = 1;
  double t0 = 0.3, t_end = 0.03, decay = 0.99;
  bool json = false, no_hastings = false, no_polish = false, no_generalise = false,
       no_frames = false, allow_unknown = false, drop_outliers = false;
  PriorFlags prior;
  MemoryFlag memory;
};

/// Refuses, before any parse, a demonstration whose chart under a grammar of `nonterminals`
/// and `codes` symbols would pass the memory budget even at its lower bound.
bool within_budget(std::string_view command, const std::string& path,
                   const ir::Demonstrations& demos, std::size_t nonterminals, std::size_t codes) {
  const std::size_t budget = grammar::memory_budget();
  for (std::size_t i = 0; i < demos.sequences.size(); ++i) {
    const std::size_t n = demos.sequences[i].size();
    if (budget == 0 || grammar::chart_bytes_estimate(nonterminals, codes, n) <= budget) continue;
    print_command_error(command,
                        fmt::format("{}:{}: {}", path, demos.lines[i], MemoryFlag::over_budget(n)));
    return false;
  }
  return true;
}

json outliers_json(const std::vector<induce::Outlier>& outliers,
                   const std::vector<std::uint32_t>& lines) {
  json out = json::array();
  for (const induce::Outlier& x : outliers)
    out.push_back({{"line", lines[x.sequence]},
                   {"nats", x.nats},
                   {"log_p", x.log_p},
                   {"log_p_without", number_or_null(x.log_p_without)},
                   {"log_chance", x.log_chance}});
  return out;
}

/// One line per outlier after the summary: where it is and by how much it stands out.
void print_outliers(const std::vector<induce::Outlier>& outliers,
                    const std::vector<std::uint32_t>& lines, const std::string& path,
                    bool dropped) {
  for (const induce::Outlier& x : outliers)
    std::cout << fmt::format(
        "{}:{}: outlier: {:.2f} nats (ln p(d|G) = {:.4f}; without it: {}; by chance: "
        "{:.4f}){}\n",
        path, lines[x.sequence], x.nats, x.log_p,
        std::isinf(x.log_p_without) ? std::string("not derivable")
                                    : fmt::format("{:.4f}", x.log_p_without),
        x.log_chance, dropped ? "; dropped, induced again without it" : "");
}

/// The demonstrations (from --demos, or --from's grammar and demonstrations), their lines and
/// the connectivity relation. Returns false after printing why.
bool load_problem(const InduceFlags& o, induce::InductionProblem& problem,
                  std::optional<FromGrammar>& from, std::vector<std::uint32_t>& lines) {
  if (!o.from.empty()) {
    from = load_from(o.from, o.demos, o.allow_unknown ? "" : o.library, problem);
    if (!from) return false;
    lines = from->lines;
  } else {
    ir::SymbolTable symbols;
    SourceManager sources;
    auto demos = read_demos("induce", o.demos, sources, symbols, true);
    if (!demos) return false;
    if (!o.library.empty() && !o.allow_unknown &&
        !demonstrations_name_primitives(o.library, sources, *demos, symbols))
      return false;
    for (std::size_t i = 0; i < symbols.size(); ++i)
      problem.alphabet.push_back(symbols.name(static_cast<ir::SymbolId>(i)));
    problem.corpus = grammar::Corpus::from(demos->sequences);
    lines = distinct_lines(*demos);
    // The initial grammar: START and one non-terminal per distinct demonstration.
    if (!within_budget("induce", o.demos, *demos, problem.corpus.distinct() + 1,
                       problem.corpus.distinct() + 1 + problem.alphabet.size()))
      return false;
  }
  if (o.library.empty()) {
    problem.relation = induce::ConnectivityRelation::everything(problem.alphabet.size());
  } else {
    auto rel = library_relation("induce", o.library, problem.alphabet, problem.corpus);
    if (!rel) return false;
    problem.relation = std::move(*rel);
  }
  return true;
}

/// The options: the defaults, or the paper's method, then every explicit flag on top.
induce::InduceSettings induce_settings(const InduceFlags& o, const CLI::App& cmd) {
  auto explicit_flag = [&](const char* name) { return cmd.get_option(name)->count() > 0; };
  induce::InduceSettings settings;
  settings.mode = o.mode;
  if (explicit_flag("--prior")) settings.prior = o.prior.prior;
  settings.eta = o.prior.params();
  // η_R from the data (docs/induction.md) unless given; --mode paper keeps the paper's fixed η.
  settings.fixed_eta_rules = explicit_flag("--eta-rules");
  settings.op_weights = o.op_weights;
  settings.chunk = o.chunk;
  settings.schedule = o.schedule;
  settings.tie_break = o.tie_break;
  if (explicit_flag("--t0")) settings.t0 = o.t0;
  if (explicit_flag("--t-end")) settings.t_end = o.t_end;
  if (explicit_flag("--decay")) settings.decay = o.decay;
  if (explicit_flag("--chains")) settings.chains = o.chains;
  settings.iterations = o.iterations;
  settings.seed = o.seed;
  settings.hastings = !o.no_hastings;
  settings.polish = !o.no_polish;
  settings.generalise = !o.no_generalise;
  settings.frames = !o.no_frames;
  settings.trace = !o.trace.empty() || !o.plot.empty();
  return settings;
}

/// --keyword TERMINAL=KEY…, checked before the search so that a typo costs nothing. Returns
/// false after printing why.
bool parse_keywords(const InduceFlags& o, const induce::InductionProblem& problem,
                    std::map<std::string, std::vector<std::string>>& keywords) {
  auto parsed = keyword_flags("induce", o.keywords, problem.alphabet, !o.library.empty());
  if (!parsed) return false;
  keywords = std::move(*parsed);
  return true;
}

/// --trace and --plot of the search. Returns false after printing why.
bool write_search_outputs(const InduceFlags& o, const induce::InduceResult& r,
                          const induce::InduceOptions& opt) {
  std::string error;
  if (!o.trace.empty()) {
    const bool as_json = o.trace.size() >= 5 && o.trace.substr(o.trace.size() - 5) == ".json";
    const std::string t =
        as_json ? report::trace_json(r, opt.prior) : report::trace_csv(r, opt.prior);
    if (!write_file_atomic(o.trace, t, error)) {
      print_command_error("induce", error);
      return false;
    }
  }
  if (!o.plot.empty() &&
      !report::write_figure(report::posterior_figure(r, opt.prior, grammar_name(o.output)), o.plot,
                            error)) {
    print_command_error("induce", error);
    return false;
  }
  return true;
}

/// The summary on stdout: one JSON object, or the one-line text with the outliers after it.
void print_induce_summary(const InduceFlags& o, const induce::InduceResult& r,
                          const induce::InduceOptions& opt,
                          const std::vector<induce::Outlier>& outliers,
                          const std::vector<std::uint32_t>& lines) {
  if (o.json) {
    json j = induce::induce_summary(r, opt);
    j["output"] = o.output;
    j["outliers"] = outliers_json(outliers, lines);
    j["outliers_dropped"] = o.drop_outliers && !outliers.empty();
    std::cout << j.dump() << '\n';
    return;
  }
  const auto cut = std::count_if(r.chains.begin(), r.chains.end(),
                                 [](const auto& c) { return c.polish_budget_exhausted; });
  if (cut > 0)
    std::cerr << fmt::format(
        "mpgc induce: note: the polish stopped at its budget in {} of {} "
        "chains (a large corpus; --no-polish skips it)\n",
        cut, r.chains.size());
  const induce::InductionGrammar& g = r.best_dedup.grammar;
  const auto pi = static_cast<std::size_t>(opt.prior);
  std::cout << fmt::format(
      "{}: {} rules, {} productions; ln p(D|G) = {:.6f}, ln p(G) = {:.6f} ({}), ln posterior "
      "= {:.6f}; best at iteration {} of chain {}; {} of {} proposals accepted\n",
      o.output, g.rules.size(), g.production_count(), r.best_score.log_likelihood,
      r.best_score.log_priors[pi], induce::prior_name(opt.prior),
      r.best_score.log_posterior(opt.prior), r.best_iteration, r.best_chain, r.accepted,
      r.iterations);
  print_outliers(outliers, lines, o.demos, o.drop_outliers);
}

int run_induce(const InduceFlags& o, const CLI::App& cmd) {
  o.memory.apply();
  if (!o.from.empty() && !o.keywords.empty()) {
    print_command_error("induce",
                        "--keyword does not go with --from (the grammar declares its keywords)");
    return kExitUsage;
  }
  induce::InductionProblem problem;
  std::optional<FromGrammar> from;
  std::vector<std::uint32_t> lines;
  if (!load_problem(o, problem, from, lines)) return kExitDiagnostics;
  auto made = induce::make_induce_options(induce_settings(o, cmd));
  if (!made) {
    print_command_error("induce", made.error());
    return kExitUsage;
  }
  if (o.digits < 1 || o.digits > 15) {
    print_command_error("induce", fmt::format("--digits must be in 1..15, got {}", o.digits));
    return kExitUsage;
  }
  induce::InduceOptions opt = std::move(*made);
  std::map<std::string, std::vector<std::string>> keywords;
  if (!parse_keywords(o, problem, keywords)) return kExitUsage;
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  if (tty)
    opt.progress = [&](int it, int acc, double best) {
      std::fputs(fmt::format("\rinduce: iteration {}/{}  acceptance {:.0f}%  best log posterior "
                             "{:.4f}   ",
                             it, opt.iterations, it ? 100.0 * acc / it : 0.0, best)
                     .c_str(),
                 stderr);
    };
  const WorkerThreads workers(o.threads);
  induce::InduceResult r = induce::induce(problem, opt);
  if (tty) std::fputs("\n", stderr);
  if (!r.best_score.valid) {
    print_command_error("induce", "the initial grammar does not generate the demonstrations");
    return kExitDiagnostics;
  }
  const std::vector<induce::Outlier> outliers =
      induce::leave_one_out(problem, r.best_dedup.grammar, r.best_score.log_probs);
  if (o.drop_outliers && !outliers.empty()) {
    r = induce::induce_without(problem, outliers, opt, from ? &from->grammar : nullptr);
    if (tty) std::fputs("\n", stderr);
  }
  const induce::InductionGrammar& g = r.best_dedup.grammar;
  const std::string text =
      from ? ir::print_mpg(induce::rebuild_program(
                 from->program, from->ids, from->grammar, g,
                 induce::rounded_log_probs(g, r.best_score.log_probs, o.digits), problem.alphabet,
                 induce::nonterminal_names(g, problem.alphabet)))
           : induced_program(r, problem.alphabet, o.output, o.library, keywords, o.digits);
  std::string error;
  if (!write_file_atomic(o.output, text, error)) {
    print_command_error("induce", error);
    return kExitDiagnostics;
  }
  if (!write_search_outputs(o, r, opt)) return kExitDiagnostics;
  print_induce_summary(o, r, opt, outliers, lines);
  return kExitOk;
}

struct ScoreFlags {
  std::string grammar, demos;
  bool fit = false, json = false;
  PriorFlags prior;
  CompileFlags flags;
  MemoryFlag memory;
};

int run_score(const ScoreFlags& o) {
  Loaded loaded = load_program(o.grammar, o.flags);
  if (!loaded.program) return kExitDiagnostics;
  ir::Program& program = *loaded.program;
  SourceManager sources;
  auto demos = read_demos("score", o.demos, sources, program.symbols, false);
  if (!demos) return kExitDiagnostics;
  o.memory.apply();
  if (!within_budget("score", o.demos, *demos, program.grammar.rules.size(),
                     program.symbols.size()))
    return kExitDiagnostics;
  auto kind = induce::parse_prior(o.prior.prior);
  if (!kind) {
    print_command_error("score", "unknown prior '" + o.prior.prior + "'");
    return kExitUsage;
  }
  auto scored = induce::score_program(program.symbols, program.grammar, demos->sequences,
                                      o.prior.params(), o.fit);
  if (!scored) {
    print_command_error("score", o.grammar + ": " + scored.error());
    return kExitDiagnostics;
  }
  const induce::Score& s = *scored;
  if (o.json) {
    json j = induce::score_summary(s, *kind, o.fit);
    j["grammar"] = o.grammar;
    std::cout << j.dump() << '\n';
  } else if (s.valid) {
    const auto pi = static_cast<std::size_t>(*kind);
    std::cout << fmt::format("log_likelihood {:.6f}\nlog_prior {:.6f}\nlog_posterior {:.6f}\n",
                             s.log_likelihood, s.log_priors[pi], s.log_posterior(*kind));
  } else {
    std::cout << "log_likelihood -inf (some demonstration is not generated)\n";
  }
  return s.valid ? kExitOk : kExitDiagnostics;
}

}  // namespace

/// The library at `path` as the inducer's relation over `alphabet` (runtime/library_relation),
/// with a warning per terminal that the library lacks.
std::optional<induce::ConnectivityRelation> library_relation(
    std::string_view command, const std::string& path, const std::vector<std::string>& alphabet,
    const grammar::Corpus& corpus) {
  auto lib = promp::load_library(path);
  if (!lib) {
    print_command_error(command, lib.error());
    return std::nullopt;
  }
  auto rel = runtime::library_relation(*lib, alphabet, corpus.sequences);
  if (!rel) {
    print_command_error(command, rel.error());
    return std::nullopt;
  }
  for (const std::string& t : rel->unmatched)
    std::fputs(fmt::format("mpgc {}: warning: terminal '{}' is not in {}; it is not "
                           "subject to connectivity\n",
                           command, t, path)
                   .c_str(),
               stderr);
  return std::move(rel->relation);
}

std::optional<std::map<std::string, std::vector<std::string>>> keyword_flags(
    std::string_view command, const std::vector<std::string>& flags,
    const std::vector<std::string>& alphabet, bool with_library) {
  std::map<std::string, std::vector<std::string>> keywords;
  for (const std::string& k : flags) {
    const auto eq = k.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == k.size()) {
      print_command_error(command, "--keyword wants TERMINAL=KEY, got '" + k + "'");
      return std::nullopt;
    }
    keywords[k.substr(0, eq)].push_back(k.substr(eq + 1));
  }
  for (const auto& [t, keys] : keywords) {
    if (std::find(alphabet.begin(), alphabet.end(), t) == alphabet.end()) {
      print_command_error(command,
                          "--keyword: '" + t + "' is not a terminal of the demonstrations");
      return std::nullopt;
    }
    if (!with_library) {
      print_command_error(command,
                          "--keyword needs --library (keywords come with the sequencing scheme)");
      return std::nullopt;
    }
  }
  return keywords;
}

/// An identifier from a file name that is not a keyword: "out/tic-tac.mpg" → "tic_tac",
/// "grammar.mpg" → "induced_grammar", "1x.mpg" → "induced_1x".
std::string grammar_name(const std::string& path) {
  if (is_standard_output(path)) return "induced";
  std::string stem = std::filesystem::path(path).stem().string();
  for (char& c : stem)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  if (stem.empty() || std::isdigit(static_cast<unsigned char>(stem[0])) || ir::is_keyword(stem))
    stem = "induced_" + stem;
  return stem;
}

std::string induced_program(const induce::InduceResult& result,
                            const std::vector<std::string>& alphabet, const std::string& output,
                            const std::string& library,
                            const std::map<std::string, std::vector<std::string>>& keywords,
                            int digits) {
  ir::ProgramSkeleton skel;
  skel.name = grammar_name(output);
  if (!library.empty()) {
    skel.uses = {"sequencing"};
    // A grammar on the standard output names its library relative to the working folder.
    const auto out_dir = is_standard_output(output)
                             ? std::filesystem::current_path()
                             : std::filesystem::absolute(output).parent_path();
    skel.library =
        std::filesystem::relative(std::filesystem::absolute(library), out_dir).generic_string();
  }
  skel.keywords = keywords;
  return ir::print_mpg(induce::induced_program(alphabet, result, skel, digits));
}

void add_induce_commands(Registry& registry) {
  {
    auto* cmd = registry.root.add_subcommand(
        "induce", "Induce a PCFG from demonstrations by MCMC over merge/split/chunk/insert");
    auto o = std::make_shared<InduceFlags>();
    cmd->add_option("--demos", o->demos, "Demonstrations file")->required();
    cmd->add_option("--from", o->from,
                    "Start from this grammar and extend it to the demonstrations (its names and "
                    "attribute blocks stay where a production survives)");
    cmd->add_option("--library", o->library,
                    "ProMP library (connectivity, Sec. 6); every demonstration word must be one "
                    "of its primitives");
    cmd->add_flag("--allow-unknown", o->allow_unknown,
                  "With --library: keep demonstration words the library lacks as terminals "
                  "outside connectivity (a warning each) instead of refusing them; the grammar "
                  "then does not run with that library");
    cmd->add_option("-o,--output", o->output, "Output .mpg file (- for stdout)")->required();
    cmd->add_option("--iterations", o->iterations, "MCMC iterations per chain (400)");
    cmd->add_option("--seed", o->seed, "Seed (1)");
    cmd->add_option("--digits", o->digits,
                    "Significant digits of the printed probabilities (4; 1..15)");
    cmd->add_option("--chains", o->chains, "Independent chains, run in parallel (16; paper: 1)");
    cmd->add_option("--threads", o->threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    o->memory.add_to(*cmd);
    o->prior.add_to(*cmd);
    cmd->add_option("--op-weights", o->op_weights,
                    "eta_op of Eq. 16, e.g. merge=1,split=1,chunk=2,insert=2");
    cmd->add_option("--mode", o->mode,
                    "default, paper (Eq. 16-21 as printed, uniform chunks, one chain, "
                    "T = 0.99^i) "
                    "or exact (enumerated proposal probabilities)");
    cmd->add_option("--chunk", o->chunk, "Chunk proposal: repeats (default) or uniform (paper)");
    cmd->add_option("--schedule", o->schedule,
                    "Temperature: geometric (default), linear, constant, decay (paper mode)");
    cmd->add_option("--t0", o->t0, "Initial temperature (0.3; paper mode 1)");
    cmd->add_option("--t-end", o->t_end,
                    "Final temperature of geometric and linear schedules (0.03)");
    cmd->add_option("--decay", o->decay,
                    "Factor per iteration of the decay schedule, T_i = T0 * decay^i (0.99)");
    cmd->add_flag("--no-hastings", o->no_hastings, "Drop q(G|G')/q(G'|G) from Eq. 21");
    cmd->add_flag("--no-polish", o->no_polish,
                  "Skip the greedy polish of each chain's best grammar (paper mode: skipped)");
    cmd->add_flag("--no-generalise", o->no_generalise,
                  "Do not also polish from the merged automata of the demonstrations");
    cmd->add_flag("--no-frames", o->no_frames,
                  "Do not weight frame instances (a x b) in the repeats chunk proposal");
    cmd->add_option("--tie-break", o->tie_break,
                    "Equal posteriors: structure (default: complete actions, then frames), "
                    "actions, or first (paper)");
    cmd->add_option("--keyword", o->keywords, "TERMINAL=KEY: a keyword of a terminal (repeatable)");
    cmd->add_option("--trace", o->trace, "Trace file, CSV (or JSON for *.json)");
    cmd->add_option("--plot", o->plot, "Posterior plot like Fig. 8/11 (.svg or .png)");
    cmd->add_flag("--drop-outliers", o->drop_outliers,
                  "Induce again without the demonstrations found to be outliers (leave-one-out)");
    cmd->add_flag("--json", o->json, "Print one JSON object");
    cmd->callback(
        [o, cmd, &registry] { registry.action = [o, cmd] { return run_induce(*o, *cmd); }; });
  }
  {
    auto* cmd = registry.root.add_subcommand(
        "score", "Natural-log likelihood, prior and posterior of a grammar on demonstrations");
    auto o = std::make_shared<ScoreFlags>();
    cmd->add_option("GRAMMAR", o->grammar, "Grammar file")->required();
    cmd->add_option("--demos", o->demos, "Demonstrations file")->required();
    o->prior.add_to(*cmd);
    cmd->add_flag("--fit", o->fit, "Re-estimate the probabilities (inside-outside) first");
    cmd->add_flag("--json", o->json, "Print one JSON object");
    o->memory.add_to(*cmd);
    o->flags.add_to(*cmd);
    cmd->callback([o, &registry] { registry.action = [o] { return run_score(*o); }; });
  }
}

}  // namespace mpg::cli
