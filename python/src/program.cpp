// SPDX-License-Identifier: Apache-2.0
// mpg.compile and mpg.Program (python/): the front end, the printers and the PCFG engine
// (sample, fit, score; parse.cpp parses) over a compiled program. Long calls run without the GIL.
#include <cmath>
#include <filesystem>

#include "frontend/frontend.hpp"
#include "grammar/compiled_grammar.hpp"
#include "grammar/corpus.hpp"
#include "grammar/earley.hpp"
#include "grammar/induce/induce_api.hpp"
#include "grammar/induce/summary.hpp"
#include "grammar/inside_outside.hpp"
#include "grammar/rounding.hpp"
#include "grammar/sampler.hpp"
#include "ir/printer.hpp"
#include "python/src/common.hpp"
#include "stdlib/stdlib.hpp"
#include "util/files.hpp"
#include "util/threads.hpp"

namespace mpg::python {
namespace {

using Handle = std::shared_ptr<ProgramHandle>;

/// A file when `source` is os.PathLike, or a str of one line naming an existing file; else text.
bool names_a_file(const py::handle& source) {
  if (py::hasattr(source, "__fspath__")) return true;
  if (!py::isinstance<py::str>(source)) throw py::type_error("source: expected str or os.PathLike");
  const std::string s = source.cast<std::string>();
  std::error_code ec;
  return s.find('\n') == std::string::npos && std::filesystem::is_regular_file(s, ec);
}

/// A one-line str that names no file but looks like a path: meant as a file, not as text.
bool looks_like_path(const std::string& s) {
  return s.find('\n') == std::string::npos &&
         (s.ends_with(".mpg") || s.find('/') != std::string::npos) &&
         s.find("grammar ") == std::string::npos && s.find("module ") == std::string::npos;
}

/// Compiles `text` as file `name` into a new handle (path `path`).
Handle compile_text_handle(std::string name, std::string text, std::string path, bool renormalize,
                           bool warnings_as_errors) {
  auto h = std::make_shared<ProgramHandle>();
  h->path = std::move(path);
  h->renormalized = renormalize;
  frontend::CompileOptions options;
  options.resolve_module = stdlib::find_module;
  options.renormalize = renormalize;
  Diagnostics diags;
  diags.set_warnings_as_errors(warnings_as_errors);
  auto program =
      frontend::compile_text(h->sources, std::move(name), std::move(text), options, diags);
  if (!program) raise_compile_error(diags, h->sources);
  h->program = std::move(*program);
  h->warnings = diagnostic_tuples(diags, h->sources);
  return h;
}

Handle compile_source(const PathArg& source, bool renormalize, bool warnings_as_errors) {
  if (names_a_file(source)) {
    std::string path = path_string(source);
    std::string text = read_input(path);
    return compile_text_handle(path, std::move(text), path, renormalize, warnings_as_errors);
  }
  std::string text = source.cast<std::string>();
  if (looks_like_path(text))
    raise_with(exceptions().file_not_found,
               text +
                   ": no such file (a str is compiled as a path when it names a file, "
                   "otherwise as .mpg text, which starts with 'grammar NAME')",
               {});
  return compile_text_handle("<string>", std::move(text), "", renormalize, warnings_as_errors);
}

/// What a pickle of a Program holds: its source text and name, path, library and flags.
py::tuple program_state(const ProgramHandle& h) {
  const SourceFile& f = h.sources.file(0);
  return py::make_tuple(std::string(f.name()), std::string(f.text()), h.path,
                        h.library ? py::cast(h.library) : py::object(py::none()), h.renormalized);
}

Handle program_from_state(const py::tuple& t) {
  if (t.size() != 5) raise_value_error("Program: not a pickled Program");
  Handle h = compile_text_handle(t[0].cast<std::string>(), t[1].cast<std::string>(),
                                 t[2].cast<std::string>(), t[4].cast<bool>(), false);
  if (!t[3].is_none()) h->library = t[3].cast<std::shared_ptr<LibraryHandle>>();
  return h;
}

grammar::CompiledGrammar engine(const ProgramHandle& h) {
  auto c = grammar::CompiledGrammar::compile(h.program.symbols, h.program.grammar);
  if (!c) raise_error(c.error());
  return std::move(*c);
}

py::list sample_sequences(const ProgramHandle& h, std::size_t n, std::uint64_t seed,
                          std::uint32_t max_depth) {
  const grammar::CompiledGrammar g = engine(h);
  std::optional<Expected<std::vector<grammar::Sequence>>> samples;
  {
    py::gil_scoped_release release;
    samples.emplace(grammar::sample(g, n, seed, {.max_depth = max_depth}));
  }
  if (!*samples) raise_error(samples->error());
  py::list out;
  for (const grammar::Sequence& s : **samples) out.append(symbol_names(h.program.symbols, s));
  return out;
}

Handle fit_program(const ProgramHandle& h, const DemonstrationsArg& seqs, double tolerance,
                   int max_iterations, double floor, int threads, int digits) {
  if (max_iterations < 1) raise_value_error("max_iterations must be at least 1");
  if (digits < 1 || digits > 15)
    raise_value_error("digits must be in 1..15, got " + std::to_string(digits));
  if (!(floor >= 1e-300 && floor <= 0.5)) raise_value_error("floor must be in [1e-300, 0.5]");
  auto out = std::make_shared<ProgramHandle>(h);
  const ir::Demonstrations demos = read_demos(seqs, out->sources, h.program.symbols);
  grammar::CompiledGrammar g = engine(h);
  const grammar::Corpus corpus = grammar::Corpus::from(demos.sequences);
  std::optional<Expected<grammar::EmResult>> em;
  std::optional<Expected<grammar::RoundedFit>> rounded;
  {
    py::gil_scoped_release release;
    const WorkerThreads workers(threads);
    em.emplace(grammar::reestimate(
        g, corpus, {.tolerance = tolerance, .max_iterations = max_iterations, .floor = floor}));
    if (*em) {
      grammar::apply_log_probs(g, (**em).log_probs, out->program.grammar);
      rounded.emplace(grammar::round_fit(g, corpus, out->program, digits));
    }
  }
  if (!*em) raise_error(em->error());
  if (!*rounded) raise_error(rounded->error());
  return out;
}

py::dict score_demos(const ProgramHandle& h, const DemonstrationsArg& seqs,
                     const std::string& prior, bool fit, double eta_rules, double eta_productions,
                     double eta_length) {
  auto kind = induce::parse_prior(prior);
  if (!kind) raise_value_error("unknown prior '" + prior + "'");
  SourceManager sources = h.sources;
  const ir::Demonstrations demos = read_demos(seqs, sources, h.program.symbols);
  std::optional<Expected<induce::Score>> s;
  {
    py::gil_scoped_release release;
    s.emplace(induce::score_program(h.program.symbols, h.program.grammar, demos.sequences,
                                    {eta_rules, eta_productions, eta_length}, fit));
  }
  if (!*s) raise_error(s->error());
  return to_python(induce::score_summary(**s, *kind, fit)).cast<py::dict>();
}

py::list read_demonstrations(const PathArg& path) {
  SourceManager sources;
  ir::SymbolTable symbols;
  const ir::Demonstrations d = read_demos(path, sources, symbols, ir::UnknownWords::intern);
  py::list out;
  for (const ir::Sequence& s : d.sequences) out.append(symbol_names(symbols, s));
  return out;
}

py::list symbols_of(const ProgramHandle& h, bool terminal) {
  py::list out;
  for (std::size_t i = 0; i < h.program.symbols.size(); ++i) {
    const auto id = static_cast<ir::SymbolId>(i);
    if (h.program.symbols.is_terminal(id) == terminal) out.append(h.program.symbols.name(id));
  }
  return out;
}

}  // namespace

py::list symbol_names(const ir::SymbolTable& symbols, const ir::Sequence& s) {
  py::list out;
  for (ir::SymbolId id : s) out.append(symbols.name(id));
  return out;
}

void bind_program(py::module_& m) {
  py::class_<ProgramHandle, Handle> program(
      m, "Program", "A compiled .mpg program (immutable). Made by mpg.compile or mpg.induce.");
  program
      .def_property_readonly(
          "name", [](const ProgramHandle& h) { return h.program.name; },
          "The grammar's name (`grammar NAME`).")
      .def(py::pickle(&program_state, &program_from_state))
      .def("__copy__", [](const Handle& h) { return h; })
      .def(
          "__deepcopy__", [](const Handle& h, const py::dict&) { return h; }, py::arg("memo"))
      .def_property_readonly(
          "path", [](const ProgramHandle& h) { return h.path; },
          "The file it was compiled from ('' for text).")
      .def_property_readonly(
          "library", [](const ProgramHandle& h) { return h.program.library; },
          "The `library \"…\"` path as written, or None.")
      .def_property_readonly(
          "terminals", [](const ProgramHandle& h) { return symbols_of(h, true); },
          "Terminal names, in symbol order.")
      .def_property_readonly(
          "nonterminals", [](const ProgramHandle& h) { return symbols_of(h, false); },
          "Non-terminal names, in symbol order.")
      .def_property_readonly(
          "warnings", [](const ProgramHandle& h) { return h.warnings; },
          "The compile's warnings as (file, line, col, severity, message).")
      .def(
          "format",
          [](const ProgramHandle& h, bool comments) {
            return ir::print_mpg(h.program, {.expand = false, .comments = comments});
          },
          py::arg("comments") = true, "Canonical .mpg text (what `mpgc fmt` prints).")
      .def(
          "expand",
          [](const ProgramHandle& h) { return ir::print_mpg(h.program, {.expand = true}); },
          "The program with the schemes applied and the modules inlined, as .mpg text "
          "(`mpgc compile --expand --emit mpg`).")
      .def(
          "to_json",
          [](const ProgramHandle& h, bool expand) {
            return ir::print_json(h.program, {.expand = expand});
          },
          py::arg("expand") = false, "The IR as a JSON document (docs/ir-json.md).")
      .def(
          "to_dot", [](const ProgramHandle& h) { return ir::print_dot(h.program); },
          "The grammar as a Graphviz digraph.")
      .def("sample", &sample_sequences, py::arg("n") = 10, py::arg("seed") = 0,
           py::arg("max_depth") = 10000,
           "n terminal sequences drawn from the PCFG (same seed, same sequences as `mpgc sample`).")
      .def("fit", &fit_program, py::arg("seqs"), py::arg("tolerance") = 1e-9,
           py::arg("max_iterations") = 200, py::arg("floor") = 1e-6, py::arg("threads") = 0,
           py::arg("digits") = grammar::kDefaultDigits,
           "A new Program with probabilities re-estimated by inside-outside EM (`mpgc fit`), "
           "rounded to `digits` significant digits (4, as `mpgc fit --digits`).")
      .def("score", &score_demos, py::arg("seqs"), py::arg("prior") = "description",
           py::arg("fit") = false, py::arg("eta_rules") = 5.0, py::arg("eta_productions") = 2.0,
           py::arg("eta_length") = 3.0,
           "ln p(D|G), ln p(G) and the log posterior (nats) under a prior (`mpgc score --json`).")
      .def("__repr__",
           [](const ProgramHandle& h) { return "<mpg.Program '" + h.program.name + "'>"; });
  bind_parse(m, program);
  m.def("compile", &compile_source, py::arg("source"), py::arg("renormalize") = false,
        py::arg("warnings_as_errors") = false,
        "Compiles .mpg text, or the file a path names, into a Program. Raises mpg.CompileError "
        "with every diagnostic.");
  m.def("read_demonstrations", &read_demonstrations, py::arg("path"),
        "Reads a demonstrations file (one per line, '#' comments) into lists of terminal names.");
}

}  // namespace mpg::python
