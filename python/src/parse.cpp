// SPDX-License-Identifier: Apache-2.0
// Program.parse and Program.parse_many (python/): demonstrations scored by the PCFG engine, as
// `mpgc parse` scores them (ir::read_demonstrations, grammar::Corpus::from, grammar::score).
// The file is read and parsed without the GIL; parse_many returns mpg.ParseResults, NumPy
// columns with each tree built only when asked for.
#include <cstdint>
#include <limits>

#include "grammar/compiled_grammar.hpp"
#include "grammar/corpus.hpp"
#include "grammar/earley.hpp"
#include "python/src/common.hpp"
#include "util/files.hpp"
#include "util/threads.hpp"

namespace mpg::python {

/// Demonstrations scored against one program: what both parse calls convert.
struct ParseResults {
  /// The program parsed against, kept alive: `grammar` refers to its symbol table.
  std::shared_ptr<const ProgramHandle> program;
  std::shared_ptr<const grammar::CompiledGrammar> grammar;
  ir::SymbolTable symbols;  ///< the program's, with unknown words interned (allow_unknown)
  std::string grammar_name;
  grammar::Corpus corpus;            ///< the distinct demonstrations
  std::vector<std::uint32_t> slot;   ///< each demonstration's index in corpus
  std::vector<std::uint32_t> lines;  ///< each demonstration's 1-based line
  grammar::CorpusScore scored;       ///< one result per distinct demonstration
  [[nodiscard]] std::size_t size() const { return slot.size(); }
  [[nodiscard]] const grammar::ParseResult& result(std::size_t i) const {
    return scored.results[slot[i]];
  }
};

namespace {

using Results = std::shared_ptr<ParseResults>;

/// What went wrong while the GIL was released, raised once it is held again.
struct Failure {
  std::string read_error;  ///< the file could not be read
  Diagnostics diagnostics;
  bool failed = false;
};

/// Reads and scores `seqs` against `h`. Python objects are only touched before the GIL is
/// released (a list becomes text); the read, the deduplication and the parse run without it.
Results score_demos(const std::shared_ptr<ProgramHandle>& program, const py::handle& seqs,
                    bool trees, int threads, bool allow_unknown) {
  const std::optional<std::string> path = demonstrations_path(seqs);
  std::string text = path ? std::string() : demonstrations_list_text(seqs);
  const ProgramHandle& h = *program;
  auto compiled = grammar::CompiledGrammar::compile(h.program.symbols, h.program.grammar);
  if (!compiled) raise_error(compiled.error());
  auto out = std::make_shared<ParseResults>();
  out->program = program;
  out->grammar = std::make_shared<const grammar::CompiledGrammar>(std::move(*compiled));
  out->symbols = h.program.symbols;
  out->grammar_name = h.program.name;
  SourceManager sources = h.sources;
  Failure failure;
  {
    py::gil_scoped_release release;
    const WorkerThreads workers(threads);
    std::optional<ir::Demonstrations> demos;
    if (path) {
      auto read = read_file(*path, failure.read_error);
      failure.failed = !read;
      if (read) text = std::move(*read);
    }
    if (!failure.failed) {
      const FileId f = sources.add(path ? *path : std::string(kListName), std::move(text));
      // With allow_unknown, a word that is no symbol of the grammar is interned beyond its
      // table: the parser fails that demonstration at the word, the others parse.
      const unsigned reading_threads =
          threads > 0 ? static_cast<unsigned>(threads) : std::thread::hardware_concurrency();
      demos = allow_unknown ? ir::read_demonstrations(sources, f, out->symbols, failure.diagnostics,
                                                      ir::UnknownWords::intern)
                            : ir::read_demonstrations(sources, f, std::as_const(out->symbols),
                                                      failure.diagnostics, reading_threads);
      failure.failed = !demos;
    }
    if (demos) {
      out->lines = std::move(demos->lines);
      out->corpus = grammar::Corpus::from(std::move(demos->sequences), out->slot);
      out->scored = grammar::score(*out->grammar, out->corpus, {.trees = trees});
    }
  }
  if (failure.failed && !failure.read_error.empty()) raise_read_error(*path, failure.read_error);
  if (failure.failed) raise_compile_error(failure.diagnostics, sources);
  return out;
}

py::dict parse_tree_dict(const grammar::CompiledGrammar& g, const grammar::ParseTree& tree,
                         std::uint32_t node) {
  const grammar::ParseTree::Node& n = tree.nodes[node];
  py::dict d;
  d["symbol"] = g.symbols().name(n.symbol);
  d["begin"] = n.begin;
  d["end"] = n.end;
  if (n.production != grammar::kNone) {
    d["rule"] = g.ref(n.production).rule;
    d["alternative"] = g.ref(n.production).alternative;
    d["probability"] = g.prob(n.production);
    py::list kids;
    for (std::uint32_t c : tree.children(node)) kids.append(parse_tree_dict(g, tree, c));
    d["children"] = kids;
  }
  return d;
}

/// The Viterbi tree of demonstration i as nested dicts, or None outside the language: from the
/// results when they kept it, else parsed again (ParseResults keeps no trees).
py::object tree_of(const ParseResults& r, std::size_t i) {
  const grammar::ParseResult& result = r.result(i);
  if (!result.ok) return py::none();
  if (result.tree) return parse_tree_dict(*r.grammar, *result.tree, 0);
  grammar::ParseWorkspace ws;
  const grammar::ParseResult again =
      grammar::parse(*r.grammar, r.corpus.sequences[r.slot[i]], ws, {.tree = true});
  if (!again.tree) return py::none();
  return parse_tree_dict(*r.grammar, *again.tree, 0);
}

/// Demonstration i as one dict of Program.parse's "sequences" (with its tree when `tree`).
py::dict demonstration_dict(const ParseResults& r, std::size_t i, bool tree) {
  const grammar::ParseResult& x = r.result(i);
  py::dict d;
  d["terminals"] = symbol_names(r.symbols, r.corpus.sequences[r.slot[i]]);
  d["ok"] = x.ok;
  d["log_likelihood"] = x.log_prob;
  d["viterbi_log_likelihood"] = x.viterbi_log_prob;
  d["parses"] = x.parse_count;
  d["parses_saturated"] = x.parse_count == UINT64_MAX;
  d["fail_position"] = x.ok ? py::object(py::none()) : py::object(py::int_(x.fail_position));
  d["tree"] = tree ? tree_of(r, i) : py::object(py::none());
  return d;
}

bool all_ok(const ParseResults& r) {
  for (const grammar::ParseResult& x : r.scored.results)
    if (!x.ok) return false;
  return true;
}

py::dict parse_dicts(const std::shared_ptr<ProgramHandle>& h, const DemonstrationsArg& seqs,
                     bool trees, int threads, bool allow_unknown) {
  const Results r = score_demos(h, seqs, trees, threads, allow_unknown);
  py::list per;
  for (std::size_t i = 0; i < r->size(); ++i) per.append(demonstration_dict(*r, i, trees));
  py::dict out;
  out["grammar"] = r->grammar_name;
  out["demonstrations"] = r->size();
  out["distinct"] = r->corpus.distinct();
  out["ok"] = all_ok(*r);
  out["log_likelihood"] = r->scored.log_likelihood;
  out["sequences"] = per;
  return out;
}

/// One NumPy column of the results: get(result, demonstration index) for every demonstration.
template <class T, class Get>
py::array_t<T> column(const ParseResults& r, Get get) {
  py::array_t<T> a(static_cast<py::ssize_t>(r.size()));
  auto w = a.template mutable_unchecked<1>();
  for (std::size_t i = 0; i < r.size(); ++i) w(static_cast<py::ssize_t>(i)) = get(r.result(i), i);
  return a;
}

std::size_t checked_index(const ParseResults& r, py::ssize_t i) {
  const auto n = static_cast<py::ssize_t>(r.size());
  if (i < 0) i += n;
  if (i < 0 || i >= n) throw py::index_error("demonstration index out of range");
  return static_cast<std::size_t>(i);
}

using R = grammar::ParseResult;

void bind_results_class(py::module_& m) {
  py::class_<ParseResults, Results>(
      m, "ParseResults",
      "Program.parse_many's results: one entry per demonstration, in input order, as NumPy "
      "arrays; result[i] is the dict Program.parse gives for demonstration i, its tree built "
      "when asked for.")
      .def("__len__", &ParseResults::size)
      .def(
          "__getitem__",
          [](const ParseResults& r, py::ssize_t i) {
            return demonstration_dict(r, checked_index(r, i), true);
          },
          py::arg("index"))
      .def_property_readonly(
          "grammar", [](const ParseResults& r) { return r.grammar_name; }, "The grammar's name.")
      .def_property_readonly(
          "distinct", [](const ParseResults& r) { return r.corpus.distinct(); },
          "The number of distinct demonstrations (each parsed once).")
      .def_property_readonly(
          "all_ok", [](const ParseResults& r) { return all_ok(r); },
          "Whether every demonstration is in the language.")
      .def_property_readonly(
          "total_log_likelihood", [](const ParseResults& r) { return r.scored.log_likelihood; },
          "ln p(D|G) of all of them (nats; -inf when one is outside the language).")
      .def_property_readonly(
          "ok",
          [](const ParseResults& r) {
            return column<bool>(r, [](const R& x, auto) { return x.ok; });
          },
          "bool array (N,): the demonstration is in the language.")
      .def_property_readonly(
          "log_likelihood",
          [](const ParseResults& r) {
            return column<double>(r, [](const R& x, auto) { return x.log_prob; });
          },
          "float64 array (N,): ln p(d|G) (nats), -inf outside the language.")
      .def_property_readonly(
          "viterbi_log_likelihood",
          [](const ParseResults& r) {
            return column<double>(r, [](const R& x, auto) { return x.viterbi_log_prob; });
          },
          "float64 array (N,): ln of the most probable tree's probability (nats).")
      .def_property_readonly(
          "parses",
          [](const ParseResults& r) {
            return column<std::uint64_t>(r, [](const R& x, auto) { return x.parse_count; });
          },
          "uint64 array (N,): the number of parse trees (2^64 - 1 when saturated).")
      .def_property_readonly(
          "fail_position",
          [](const ParseResults& r) {
            return column<std::int64_t>(r, [](const R& x, auto) {
              return x.ok ? std::int64_t{-1} : static_cast<std::int64_t>(x.fail_position);
            });
          },
          "int64 array (N,): the 0-based terminal where the parse failed, -1 when it did not.")
      .def_property_readonly(
          "line",
          [](const ParseResults& r) {
            return column<std::uint32_t>(r, [&r](const R&, std::size_t i) { return r.lines[i]; });
          },
          "uint32 array (N,): each demonstration's 1-based line in its file.")
      .def(
          "terminals",
          [](const ParseResults& r, py::ssize_t i) {
            const std::size_t k = checked_index(r, i);
            return symbol_names(r.symbols, r.corpus.sequences[r.slot[k]]);
          },
          py::arg("index"), "The terminal names of demonstration `index`.")
      .def(
          "tree",
          [](const ParseResults& r, py::ssize_t i) { return tree_of(r, checked_index(r, i)); },
          py::arg("index"),
          "The Viterbi tree of demonstration `index` as nested dicts (Program.parse's form), "
          "parsed again when asked for; None outside the language.")
      .def("__repr__", [](const ParseResults& r) {
        return "<mpg.ParseResults of " + std::to_string(r.size()) + " demonstrations of '" +
               r.grammar_name + "'>";
      });
}

}  // namespace

void bind_parse(py::module_& m,
                py::class_<ProgramHandle, std::shared_ptr<ProgramHandle>>& program) {
  bind_results_class(m);
  program
      .def("parse", &parse_dicts, py::arg("seqs"), py::arg("trees") = false, py::arg("threads") = 0,
           py::arg("allow_unknown") = false,
           "Parses demonstrations (a path or a list of sequences): per demonstration the "
           "log-likelihood and Viterbi log-likelihood (nats), the number of parses, the failing "
           "position and, with trees=True, the Viterbi tree as nested dicts; and the total "
           "ln p(D|G). The same numbers as `mpgc parse --json`. A word that is not a terminal of "
           "the grammar raises mpg.CompileError at the word; with allow_unknown=True only its "
           "demonstration fails (ok False, log-likelihood -inf, fail_position at the word). "
           "For many demonstrations, parse_many is faster.")
      .def(
          "parse_many",
          [](const std::shared_ptr<ProgramHandle>& h, const DemonstrationsArg& seqs, int threads,
             bool allow_unknown) { return score_demos(h, seqs, false, threads, allow_unknown); },
          py::arg("seqs"), py::arg("threads") = 0, py::arg("allow_unknown") = false,
          "Parses demonstrations as Program.parse does, for many of them: an mpg.ParseResults "
          "of NumPy arrays (ok, log_likelihood, viterbi_log_likelihood, parses, fail_position, "
          "line), with each demonstration's dict and tree built only when asked for "
          "(result[i], result.tree(i)). The GIL is released while the file is read and parsed.");
}

}  // namespace mpg::python
