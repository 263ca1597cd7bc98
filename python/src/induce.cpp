// SPDX-License-Identifier: Apache-2.0
// mpg.induce (python/): grammar induction by MCMC (grammar/induce/) with the options of
// `mpgc induce`; a ProMP library becomes the connectivity relation (runtime/library_relation).
// The report carries the trace as a dict of NumPy arrays.
#include <cmath>
#include <sstream>

#include "frontend/frontend.hpp"
#include "grammar/induce/induce_api.hpp"
#include "grammar/induce/outliers.hpp"
#include "grammar/induce/summary.hpp"
#include "ir/names.hpp"
#include "ir/printer.hpp"
#include "python/src/common.hpp"
#include "runtime/library_relation.hpp"
#include "stdlib/stdlib.hpp"
#include "util/threads.hpp"

namespace mpg::python {
namespace {

template <class T>
py::array_t<T> column(const std::vector<induce::TraceRow>& rows,
                      T (*get)(const induce::TraceRow&)) {
  py::array_t<T> a(static_cast<py::ssize_t>(rows.size()));
  auto r = a.template mutable_unchecked<1>();
  for (std::size_t i = 0; i < rows.size(); ++i) r(static_cast<py::ssize_t>(i)) = get(rows[i]);
  return a;
}

/// The trace of every chain, chain-major, with the column names of `mpgc induce --trace`.
py::dict trace_arrays(const induce::InduceResult& r) {
  std::vector<induce::TraceRow> rows;
  for (const induce::ChainResult& c : r.chains)
    rows.insert(rows.end(), c.trace.begin(), c.trace.end());
  py::dict d;
  d["chain"] = column<int>(rows, [](const induce::TraceRow& t) { return t.chain; });
  d["iteration"] = column<int>(rows, [](const induce::TraceRow& t) { return t.iteration; });
  py::list ops;
  py::list phases;
  for (const induce::TraceRow& t : rows) {
    const bool mcmc = t.phase == induce::TracePhase::Mcmc;
    ops.append(!mcmc              ? std::string("-")
               : t.iteration == 0 ? std::string("initial")
                                  : std::string(induce::op_name(t.op)));
    phases.append(std::string(induce::phase_name(t.phase)));
  }
  d["operator"] = py::module_::import("numpy").attr("array")(ops);
  d["phase"] = py::module_::import("numpy").attr("array")(phases);
  d["valid"] = column<bool>(rows, [](const induce::TraceRow& t) { return t.valid; });
  d["accepted"] = column<bool>(rows, [](const induce::TraceRow& t) { return t.accepted; });
  d["temperature"] = column<double>(rows, [](const induce::TraceRow& t) { return t.temperature; });
  d["log_likelihood"] =
      column<double>(rows, [](const induce::TraceRow& t) { return t.log_likelihood; });
  for (std::size_t k = 0; k < induce::kPriorCount; ++k) {
    py::array_t<double> a(static_cast<py::ssize_t>(rows.size()));
    auto w = a.mutable_unchecked<1>();
    for (std::size_t i = 0; i < rows.size(); ++i)
      w(static_cast<py::ssize_t>(i)) = rows[i].log_priors[k];
    d[py::str("log_prior_" + std::string(induce::prior_name(static_cast<induce::PriorKind>(k))))] =
        a;
  }
  d["log_posterior"] =
      column<double>(rows, [](const induce::TraceRow& t) { return t.log_posterior; });
  d["current_log_posterior"] =
      column<double>(rows, [](const induce::TraceRow& t) { return t.current_log_posterior; });
  d["current_hash"] =
      column<std::uint64_t>(rows, [](const induce::TraceRow& t) { return t.current_hash; });
  return d;
}

/// The outliers as dicts: the index and line of the demonstration's first copy, its words and
/// the nats of induce::Outlier.
py::list outlier_list(const std::vector<induce::Outlier>& outliers, const ir::Demonstrations& demos,
                      const ir::SymbolTable& symbols) {
  const std::vector<std::size_t> first = induce::first_copies(demos.sequences);
  py::list out;
  for (const induce::Outlier& x : outliers) {
    const std::size_t i = first[x.sequence];
    py::list words;
    for (ir::SymbolId t : demos.sequences[i]) words.append(symbols.name(t));
    py::dict d;
    d["demonstration"] = i;
    d["line"] = demos.lines[i];
    d["sequence"] = words;
    d["nats"] = x.nats;
    d["log_p"] = x.log_p;
    d["log_p_without"] = x.log_p_without;
    d["log_chance"] = x.log_chance;
    out.append(d);
  }
  return out;
}

py::dict report(const induce::InduceResult& r, const induce::InduceOptions& opt,
                const std::vector<std::string>& unmatched) {
  py::dict d = to_python(induce::induce_summary(r, opt)).cast<py::dict>();
  d["unmatched"] = unmatched;
  d["trace"] = trace_arrays(r);
  return d;
}

/// op_weights as the CLI's text: a str as it is, a mapping {"merge": 2, ...} as "merge=2,...";
/// induce::parse_op_weights then checks the operator names and the weights.
std::string op_weights_text(const py::handle& weights) {
  if (py::isinstance<py::str>(weights)) return weights.cast<std::string>();
  if (!py::isinstance<py::dict>(weights))
    raise_value_error(
        "op_weights: expected a str such as 'merge=1,chunk=2' or a dict such as "
        "{'merge': 1, 'chunk': 2}, got " +
        std::string(py::str(weights.get_type().attr("__name__"))));
  std::string text;
  for (const auto& [key, value] : weights.cast<py::dict>()) {
    const std::string k = py::str(key);
    if (!py::isinstance<py::str>(key) || k.find_first_of(",=") != std::string::npos)
      raise_value_error("op_weights: " + std::string(py::repr(key)) +
                        " is not an operator (merge, split, chunk, insert)");
    if (!py::isinstance<py::float_>(value) && !py::isinstance<py::int_>(value))
      raise_value_error("op_weights: the weight of '" + k + "' is " + std::string(py::repr(value)) +
                        ", not a number");
    std::ostringstream x;
    x.precision(17);
    x << value.cast<double>();
    text += (text.empty() ? "" : ",") + k + "=" + x.str();
  }
  return text;
}

std::shared_ptr<LibraryHandle> library_of(const py::handle& library) {
  if (library.is_none()) return nullptr;
  if (py::isinstance<LibraryHandle>(library)) return library.cast<std::shared_ptr<LibraryHandle>>();
  return load_library(library);
}

/// Compiles the printed induced program, as `mpgc induce` leaves it in its output file.
std::shared_ptr<ProgramHandle> reread(const ir::Program& induced,
                                      std::shared_ptr<LibraryHandle> lib) {
  auto h = std::make_shared<ProgramHandle>();
  frontend::CompileOptions options;
  options.resolve_module = stdlib::find_module;
  Diagnostics diags;
  auto p = frontend::compile_text(h->sources, "<induced>", ir::print_mpg(induced), options, diags);
  if (!p) raise_compile_error(diags, h->sources);
  h->program = std::move(*p);
  h->warnings = diagnostic_tuples(diags, h->sources);
  h->library = std::move(lib);
  return h;
}

py::tuple induce(const py::handle& seqs, const py::handle& library, const induce::InduceSettings& s,
                 const std::string& name, const py::dict& keywords, const py::handle& library_path,
                 bool allow_unknown, int threads, int digits, bool drop_outliers) {
  auto opt = induce::make_induce_options(s);
  if (!opt) raise_value_error(opt.error());
  // Checked before the search, not when the induced program is read back after it.
  if (!ir::is_plain_identifier(name) || ir::is_keyword(name))
    raise_value_error("name: '" + name +
                      "' is not a grammar name (letters, digits and '_', not starting with a "
                      "digit, and not a keyword)");
  SourceManager sources;
  ir::SymbolTable symbols;
  const ir::Demonstrations demos = read_demos(seqs, sources, symbols, ir::UnknownWords::intern);
  if (demos.sequences.empty()) raise_value_error("no demonstrations");
  induce::InductionProblem problem = induce::make_problem(symbols, demos.sequences);
  const std::shared_ptr<LibraryHandle> lib = library_of(library);
  if (lib && !allow_unknown) {  // the check of `mpgc induce --library`, with its message
    Diagnostics diags;
    const std::string lib_name = lib->path.empty() ? "the library" : lib->path;
    if (!runtime::check_demonstration_words(lib->library, lib_name, sources, demos, symbols, diags))
      raise_compile_error(diags, sources);
  }
  std::vector<std::string> unmatched;
  if (lib) {
    auto rel = runtime::library_relation(lib->library, problem.alphabet, problem.corpus.sequences);
    if (!rel) raise_error(rel.error());
    problem.relation = std::move(rel->relation);
    unmatched = rel->unmatched;
  }
  ir::ProgramSkeleton skel;
  skel.name = name;
  if (lib) {
    skel.uses = {"sequencing"};
    const std::string path = library_path.is_none() ? lib->path : path_string(library_path);
    if (!path.empty()) skel.library = path;  // a library only in memory is not named
  }
  for (const auto& [terminal, keys] : keywords) {
    const std::string t = py::str(terminal);
    if (!symbols.find(t))
      raise_value_error("keywords: '" + t + "' is not a terminal of the demonstrations");
    if (!lib)
      raise_value_error("keywords need a library (keywords come with the sequencing scheme)");
    skel.keywords[t] = keys.cast<std::vector<std::string>>();
  }
  std::atomic<bool> cancel{false};  // Ctrl-C stops the chains (run_interruptible)
  opt->cancel = &cancel;
  std::optional<induce::InduceResult> r;
  r.emplace(run_interruptible(cancel, [&] {
    const WorkerThreads workers(threads);
    return induce::induce(problem, *opt);
  }));
  if (!r->best_score.valid) raise_error("the initial grammar does not generate the demonstrations");
  const std::vector<induce::Outlier> outliers =
      induce::leave_one_out(problem, r->best_dedup.grammar, r->best_score.log_probs);
  if (drop_outliers && !outliers.empty())
    r.emplace(run_interruptible(cancel, [&] {
      const WorkerThreads workers(threads);
      return induce::induce_without(problem, outliers, *opt);
    }));
  auto program = reread(induce::induced_program(problem.alphabet, *r, skel, digits), lib);
  py::dict rep = report(*r, *opt, unmatched);
  rep["outliers"] = outlier_list(outliers, demos, symbols);
  rep["outliers_dropped"] = drop_outliers && !outliers.empty();
  return py::make_tuple(program, rep);
}

}  // namespace

void bind_induce(py::module_& m) {
  m.def(
      "induce",
      [](const DemonstrationsArg& seqs, const LibraryArg& library, int iterations,
         std::uint64_t seed, std::optional<int> chains, std::optional<std::string> prior,
         std::optional<double> eta_rules, double eta_productions, double eta_length,
         const OpWeightsArg& op_weights, std::string mode, std::string chunk, std::string schedule,
         std::optional<double> t0, std::optional<double> t_end, std::optional<double> decay,
         bool hastings, bool polish, bool generalise, bool frames, std::string tie_break,
         bool trace, const std::string& name, const py::dict& keywords,
         const OptionalPathArg& library_path, bool allow_unknown, int threads, int digits,
         bool drop_outliers) {
        induce::InduceSettings s;
        s.mode = std::move(mode);
        s.prior = std::move(prior);
        s.eta = {eta_rules.value_or(5.0), eta_productions, eta_length};
        s.fixed_eta_rules = eta_rules.has_value();
        s.op_weights = op_weights_text(op_weights);
        s.chunk = std::move(chunk);
        s.schedule = std::move(schedule);
        s.tie_break = std::move(tie_break);
        s.t0 = t0;
        s.t_end = t_end;
        s.decay = decay;
        s.chains = chains;
        s.iterations = iterations;
        s.seed = seed;
        s.hastings = hastings;
        s.polish = polish;
        s.generalise = generalise;
        s.frames = frames;
        s.trace = trace;
        if (digits < 1 || digits > 15)
          raise_value_error("digits must be in 1..15, got " + std::to_string(digits));
        return induce(seqs, library, s, name, keywords, library_path, allow_unknown, threads,
                      digits, drop_outliers);
      },
      py::arg("seqs"), py::arg("library") = py::none(), py::kw_only(), py::arg("iterations") = 400,
      py::arg("seed") = 1, py::arg("chains") = py::none(), py::arg("prior") = py::none(),
      py::arg("eta_rules") = py::none(), py::arg("eta_productions") = 2.0,
      py::arg("eta_length") = 3.0, py::arg("op_weights") = "", py::arg("mode") = "default",
      py::arg("chunk") = "", py::arg("schedule") = "", py::arg("t0") = py::none(),
      py::arg("t_end") = py::none(), py::arg("decay") = py::none(), py::arg("hastings") = true,
      py::arg("polish") = true, py::arg("generalise") = true, py::arg("frames") = true,
      py::arg("tie_break") = "", py::arg("trace") = true, py::arg("name") = "induced",
      py::arg("keywords") = py::dict(), py::arg("library_path") = py::none(),
      py::arg("allow_unknown") = false, py::arg("threads") = 0,
      py::arg("digits") = induce::kDefaultDigits, py::arg("drop_outliers") = false,
      "Induces a PCFG from demonstrations (a path or a list of sequences) by MCMC (Sec. 7), with "
      "the options of `mpgc induce` (docs/induction.md). `library` (a promp.Library or a path) "
      "restricts grammars to connectible primitives and adds `use sequencing`; a demonstration "
      "word "
      "that is not one of its primitives raises mpg.CompileError at the word unless "
      "`allow_unknown`. Returns "
      "(Program, report); report['trace'] is a dict of NumPy arrays, one entry per iteration "
      "and chain, with the columns of `mpgc induce --trace`. Probabilities keep `digits` "
      "significant digits (4, as `mpgc induce --digits`). report['outliers'] lists the "
      "demonstrations found by leave-one-out (docs/induction.md, \"Outliers\"); with "
      "`drop_outliers` the grammar is induced again without them.");
}

}  // namespace mpg::python
