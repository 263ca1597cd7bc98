// SPDX-License-Identifier: Apache-2.0
// `mpgc report -o OUT.html [--grammar G] [--library L] [--demos D] [run flags] [--induce]
// [--recordings R… [--segmentation S]]` (tools/): loads what was given (the recordings through
// report::load_recordings), runs the grammar and the inducer when asked, and writes one
// self-contained HTML page (report/html.hpp) atomically, then prints its sections. Flags and
// loading only; the sections are report/'s. Whatever was given and cannot be loaded, run or
// drawn is an error.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "grammar/compiled_grammar.hpp"
#include "grammar/induce/induce_api.hpp"
#include "ir/build.hpp"
#include "ir/demos.hpp"
#include "report/html.hpp"
#include "report/recordings.hpp"
#include "runtime/library_use.hpp"
#include "runtime/output.hpp"
#include "runtime/promp/demos.hpp"
#include "runtime/promp/library.hpp"
#include "tools/mpgc/driver.hpp"
#include "tools/mpgc/induce_common.hpp"
#include "tools/mpgc/run_inputs.hpp"

namespace mpg::cli {
namespace {

struct ReportFlags : RunInputs {
  std::string output, grammar, library, demos, prior = "description";
  std::vector<std::string> recordings;  ///< continuous recordings (report/recordings.hpp)
  std::string segmentation;             ///< their segmentation.json; empty: segment them
  std::size_t demo = 0;                 ///< 1-based; 0: the first demonstration in the language
  bool run = false, induce = false;
  int iterations = 400, chains = 16;
  std::uint64_t induce_seed = 1;
  std::vector<std::string> keywords;  ///< --keyword TERMINAL=KEY of the induced grammar
  CompileFlags flags;
  MemoryFlag memory;

  [[nodiscard]] bool wants_run() const { return run || any_start(); }
};

/// Everything loaded for the page; parts stay empty when not given.
struct Inputs {
  Loaded loaded;  ///< the grammar (sources also hold the demos)
  std::optional<grammar::CompiledGrammar> compiled;
  std::optional<promp::Library> library;  ///< --library or the grammar's `library`
  std::string library_path;
  SourceManager demo_sources;               ///< the demos' file when there is no grammar
  ir::SymbolTable demo_symbols;             ///< their words when there is no grammar
  std::optional<ir::Demonstrations> demos;  ///< against the grammar when there is one
  std::string demos_text;
  std::optional<std::vector<std::vector<int>>> promp_demos;  ///< as primitive indices
};

/// Prints `message` as a report error and returns `code`.
int failure(int code, const std::string& message) {
  print_command_error("report", message);
  return code;
}

/// Flags that go together; an empty string when they do.
std::string usage_problem(const ReportFlags& o) {
  if (o.grammar.empty() && o.library.empty() && o.demos.empty() && o.recordings.empty())
    return "nothing to report: give --grammar, --library, --demos or --recordings";
  if (!o.segmentation.empty() && o.recordings.empty()) return "--segmentation needs --recordings";
  if (!o.recordings.empty() && !o.library.empty() && o.segmentation.empty())
    return "--library with --recordings names the library of --segmentation; without "
           "--segmentation the recordings are segmented and learn their own";
  if (o.wants_run() && o.grammar.empty())
    return "a run (--run, --start, --target, …) needs --grammar";
  if (o.induce && o.demos.empty()) return "--induce needs --demos";
  if (!o.keywords.empty() && !o.induce) return "--keyword (of the induced grammar) needs --induce";
  if (o.demo != 0 && o.demos.empty()) return "--demo needs --demos";
  if (o.demo != 0 && o.grammar.empty()) return "--demo (a Viterbi tree) needs --grammar";
  if (o.iterations < 0 || o.chains < 1 || o.chains > induce::kMaxChains)
    return fmt::format("--chains must be 1 to {} and --iterations >= 0", induce::kMaxChains);
  if (!induce::parse_prior(o.prior)) return "unknown prior '" + o.prior + "'";
  std::string error;
  return check_depth(o, error) ? std::string() : error;
}

/// The grammar and its library (or the library alone); exit code, 0 when loaded.
int load_grammar_and_library(const ReportFlags& o, Inputs& in) {
  if (!o.grammar.empty()) {
    in.loaded = load_program(o.grammar, o.flags);
    if (!in.loaded.program) return kExitDiagnostics;
    in.loaded.diagnostics.clear();  // printed; the settings stay
    // A library the grammar names but nobody asked for is a warning when it is missing.
    runtime::ProgramLibrary bound =
        runtime::load_program_library(*in.loaded.program, o.grammar, o.library,
                                      in.loaded.diagnostics, o.library.empty() && !o.wants_run());
    print_diagnostics(in.loaded);
    if (bound.failed) return kExitDiagnostics;
    in.library = std::move(bound.library);
    in.library_path = in.library ? bound.path : std::string();
    auto c =
        grammar::CompiledGrammar::compile(in.loaded.program->symbols, in.loaded.program->grammar);
    if (!c) return failure(kExitDiagnostics, o.grammar + ": " + c.error());
    in.compiled = std::move(*c);
  } else if (!o.library.empty()) {
    auto lib = promp::load_library(o.library);
    if (!lib) return failure(kExitDiagnostics, lib.error());
    in.library = std::move(*lib);
    in.library_path = o.library;
  }
  return kExitOk;
}

/// The demonstrations: against the grammar (unknown words are errors, as in `parse`) or on
/// their own, and as primitive indices when there is a library; exit code, 0 when read.
int read_report_demos(const ReportFlags& o, Inputs& in) {
  std::string error;
  auto text = read_file(o.demos, error);
  if (!text) return failure(kExitDiagnostics, error);
  in.demos_text = *text;
  Diagnostics diags;
  SourceManager& sources = in.loaded.program ? in.loaded.sources : in.demo_sources;
  const FileId f = sources.add(o.demos, std::move(*text));
  in.demos =
      in.loaded.program
          ? ir::read_demonstrations(sources, f, in.loaded.program->symbols, diags)
          : ir::read_demonstrations(sources, f, in.demo_symbols, diags, ir::UnknownWords::intern);
  if (!diags.all().empty()) {
    std::ostringstream out;
    diags.print(out, sources, ::isatty(STDERR_FILENO) != 0);
    std::cerr << out.str();
  }
  if (!in.demos) return kExitDiagnostics;
  if (in.demos->sequences.empty())
    return failure(kExitDiagnostics, o.demos + ": no demonstrations");
  if (o.demo > in.demos->sequences.size())
    return failure(kExitUsage, fmt::format("--demo {}: {} has demonstrations 1 to {}", o.demo,
                                           o.demos, in.demos->sequences.size()));
  if (in.library) {
    auto d = promp::read_demos(in.demos_text, in.library->names(), o.demos);
    if (!d)
      return failure(kExitDiagnostics,
                     fmt::format("{} (the connectivity of {} needs every demonstrated word to "
                                 "be one of its primitives)",
                                 d.error(), in.library_path));
    in.promp_demos = std::move(*d);
  }
  return kExitOk;
}

/// The run: the grammar lowered with its library, one run of seed o.seed; exit code, 0 when
/// it produced a sequence (`tree` set).
int run_grammar(const ReportFlags& o, Inputs& in, std::optional<runtime::Executable>& exe,
                runtime::RunResult& result) {
  Diagnostics& diags = in.loaded.diagnostics;
  exe = runtime::lower(*in.loaded.program, in.library ? &*in.library : nullptr, diags);
  print_diagnostics(in.loaded);
  if (!exe) return kExitDiagnostics;
  std::string error;
  const auto params = bind_start(o, *exe, error);
  if (!params) return failure(kExitUsage, error);
  result = runtime::run(*exe, o.options(o.seed, *params, &in.loaded.sources));
  if (result.error) {  // at its position, with the trace, as `mpgc run` prints it
    Diagnostics run_error;
    runtime::report_run_error(run_error, *result.error, o.seed);
    run_error.print(std::cerr, in.loaded.sources, ::isatty(STDERR_FILENO) != 0);
    return kExitDiagnostics;
  }
  if (!result.ok || !result.tree)
    return failure(kExitUnsatisfiable, runtime::unsatisfiable_message(
                                           *exe, result.explanation.get(), &in.loaded.sources));
  return kExitOk;
}

/// The induced grammar's name: the given grammar's, else the demonstrations file's, + "_induced".
std::string induced_name(const ReportFlags& o, const Inputs& in) {
  return (in.loaded.program ? in.loaded.program->name : grammar_name(o.demos)) + "_induced";
}

/// The induction on the demonstrations (their own alphabet), with the library's connectivity
/// when there is one; exit code, 0 when it found a grammar. The grammar, named `name`, keeps
/// the keywords of the given grammar's terminals, --keyword replacing a terminal's.
int induce_grammar(const ReportFlags& o, const Inputs& in, const std::string& name,
                   induce::InduceResult& result, std::string& text) {
  const std::string& library_path = in.library_path;
  Diagnostics diags;
  SourceManager sources;
  ir::SymbolTable symbols;
  std::string error;
  auto demo_text = read_file(o.demos, error);
  if (!demo_text) return failure(kExitDiagnostics, error);
  auto demos = ir::read_demonstrations(sources, sources.add(o.demos, std::move(*demo_text)),
                                       symbols, diags, ir::UnknownWords::intern);
  if (!demos) return failure(kExitDiagnostics, o.demos + ": cannot be read for the induction");
  induce::InductionProblem problem = induce::make_problem(symbols, demos->sequences);
  if (!library_path.empty()) {
    auto rel = library_relation("report", library_path, problem.alphabet, problem.corpus);
    if (!rel) return kExitDiagnostics;
    problem.relation = std::move(*rel);
  }
  auto keywords = keyword_flags("report", o.keywords, problem.alphabet, !library_path.empty());
  if (!keywords) return kExitUsage;
  if (in.loaded.program && !library_path.empty())
    for (auto& [terminal, keys] : ir::terminal_keywords(*in.loaded.program))
      if (std::find(problem.alphabet.begin(), problem.alphabet.end(), terminal) !=
          problem.alphabet.end())
        keywords->emplace(terminal, std::move(keys));  // --keyword's stay
  induce::InduceOptions opt;
  opt.prior = *induce::parse_prior(o.prior);
  opt.iterations = o.iterations;
  opt.chains = o.chains;
  opt.seed = o.induce_seed;
  opt.trace = true;
  result = induce::induce(problem, opt);
  if (!result.best_score.valid)
    return failure(kExitDiagnostics, "the induction found no grammar of the demonstrations");
  // Written next to the page: its library path is relative to the page's folder.
  const std::string beside =
      is_standard_output(o.output)
          ? name + ".mpg"
          : (std::filesystem::absolute(o.output).parent_path() / (name + ".mpg")).string();
  text = induced_program(result, problem.alphabet, beside, library_path, *keywords);
  return kExitOk;
}

/// The command line the page shows, flags in a fixed order.
std::string command_line(const ReportFlags& o) {
  std::string c = "mpgc report -o " + o.output;
  if (!o.grammar.empty()) c += " --grammar " + o.grammar;
  if (!o.library.empty()) c += " --library " + o.library;
  if (!o.demos.empty()) c += " --demos " + o.demos;
  if (o.demo != 0) c += fmt::format(" --demo {}", o.demo);
  if (o.wants_run()) c += (o.run ? " --run" : "") + o.arguments();
  if (!o.recordings.empty()) c += fmt::format(" --recordings {}", fmt::join(o.recordings, " "));
  if (!o.segmentation.empty()) c += " --segmentation " + o.segmentation;
  if (o.induce)
    c += fmt::format(" --induce --prior {} --iterations {} --chains {} --induce-seed {}", o.prior,
                     o.iterations, o.chains, o.induce_seed);
  for (const std::string& k : o.keywords) c += " --keyword " + k;
  return c;
}

int run_report(const ReportFlags& o) {
  if (const std::string problem = usage_problem(o); !problem.empty())
    return failure(kExitUsage, problem);
  o.memory.apply();
  Inputs in;
  if (int code = load_grammar_and_library(o, in); code != kExitOk) return code;
  if (!o.demos.empty())
    if (int code = read_report_demos(o, in); code != kExitOk) return code;
  std::optional<runtime::Executable> exe;
  runtime::RunResult run_result;
  if (o.wants_run())
    if (int code = run_grammar(o, in, exe, run_result); code != kExitOk) return code;
  induce::InduceResult induced;
  std::string induced_text;
  if (o.induce)
    if (int code = induce_grammar(o, in, induced_name(o, in), induced, induced_text);
        code != kExitOk)
      return code;
  report::RecordingsData recordings;
  if (!o.recordings.empty()) {
    std::string error;
    if (!report::load_recordings({o.recordings, o.segmentation, o.library}, recordings, error))
      return failure(kExitDiagnostics, error);
  }
  const report::GrammarPart grammar_part{
      .path = o.grammar, .text = o.grammar.empty() ? "" : in.loaded.sources.file(0).text()};
  const bool segmented_library = !in.library && !o.recordings.empty();
  const report::LibraryPart library_part{
      .library = segmented_library ? &recordings.segmentation.library
                                   : (in.library ? &*in.library : nullptr),
      .path = segmented_library ? (recordings.library_path.empty() ? "(learned from the recordings)"
                                                                   : recordings.library_path)
                                : in.library_path,
      .demos = in.promp_demos ? &*in.promp_demos : nullptr};
  const bool with_grammar = in.loaded.program.has_value();
  const report::DemosPart demos_part{
      .demos = in.demos ? &*in.demos : nullptr,
      .sources = with_grammar ? &in.loaded.sources : &in.demo_sources,
      .symbols = with_grammar ? &in.loaded.program->symbols : &in.demo_symbols,
      .grammar = in.compiled ? &*in.compiled : nullptr,
      .path = o.demos,
      .chosen = o.demo};
  const report::RunPart run_part{
      .exe = exe ? &*exe : nullptr, .tree = run_result.tree.get(), .dt = o.dt};
  const report::InductionPart induction_part{.result = &induced,
                                             .prior = *induce::parse_prior(o.prior),
                                             .name = induced_name(o, in),
                                             .grammar_text = induced_text,
                                             .demos_path = o.demos};
  const report::ReportInput page{
      .title = "mpgc report: " + (!o.grammar.empty()   ? o.grammar
                                  : !o.demos.empty()   ? o.demos
                                  : !o.library.empty() ? o.library
                                                       : o.recordings.front() +
                                                             (o.recordings.size() > 1 ? " …" : "")),
      .command = command_line(o),
      .grammar = with_grammar ? &grammar_part : nullptr,
      .library = library_part.library ? &library_part : nullptr,
      .demos = in.demos ? &demos_part : nullptr,
      .run = exe ? &run_part : nullptr,
      .induction = o.induce ? &induction_part : nullptr,
      .recordings = o.recordings.empty() ? nullptr : &recordings};
  std::string html, error;
  if (!report::report_html(page, html, error))
    return failure(kExitDiagnostics, o.output + ": " + error);
  if (!write_file_atomic(o.output, html, error)) return failure(kExitDiagnostics, error);
  std::vector<std::string> parts;
  for (auto [given, name] : {std::pair{page.grammar != nullptr, "grammar"},
                             {page.library != nullptr, "library"},
                             {page.demos != nullptr, "demonstrations"},
                             {page.run != nullptr, "run"},
                             {page.recordings != nullptr, "recordings"},
                             {page.induction != nullptr, "induction"}})
    if (given) parts.emplace_back(name);
  std::cout << fmt::format("{}: {}\n", o.output, fmt::join(parts, ", "));
  return kExitOk;
}

}  // namespace

void add_report_command(Registry& registry) {
  auto* cmd = registry.root.add_subcommand(
      "report",
      "Write one self-contained HTML page for a grammar, a library, demonstrations, "
      "a run and an induction (each section when its input is given)");
  auto o = std::make_shared<ReportFlags>();
  cmd->add_option("-o,--output", o->output, "Output .html file (- for stdout)")->required();
  cmd->add_option("--grammar", o->grammar,
                  "Grammar file (.mpg): shown coloured; parses the "
                  "demonstrations; runs");
  cmd->add_option(
      "--library", o->library,
      "ProMP library (default: the grammar's `library \"…\"`, relative to the grammar)");
  cmd->add_option("--demos", o->demos, "Demonstrations file (one per line)");
  cmd->add_option("--demo", o->demo,
                  "Which demonstration's Viterbi tree is drawn (1-based; default: the first in the "
                  "language)");
  cmd->add_flag("--run", o->run,
                "Run the grammar (implied by --start, --target, --viapoint, --param)");
  o->add_to(*cmd);
  cmd->add_option("--recordings", o->recordings,
                  "Continuous recordings (CSV, as mpgc segment reads): each drawn with its "
                  "segments, and the library they give");
  cmd->add_option("--segmentation", o->segmentation,
                  "segmentation.json of mpgc segment for --recordings (default: segment them "
                  "as mpgc segment does with its defaults); its library is library.promp.json "
                  "beside it, or --library");
  cmd->add_flag("--induce", o->induce, "Induce a grammar from the demonstrations (mpgc induce)");
  cmd->add_option("--prior", o->prior, "Prior of the induction (as mpgc induce --prior)")
      ->capture_default_str();
  cmd->add_option("--iterations", o->iterations, "MCMC iterations per chain of the induction")
      ->capture_default_str();
  cmd->add_option("--chains", o->chains, "Chains of the induction")->capture_default_str();
  cmd->add_option("--induce-seed", o->induce_seed, "Seed of the induction")->capture_default_str();
  cmd->add_option("--keyword", o->keywords,
                  "TERMINAL=KEY: a keyword of a terminal of the induced grammar (repeatable; "
                  "default: the keywords of --grammar's terminals)");
  o->memory.add_to(*cmd);
  o->flags.add_to(*cmd);
  cmd->callback([o, &registry] { registry.action = [o] { return run_report(*o); }; });
}

}  // namespace mpg::cli
