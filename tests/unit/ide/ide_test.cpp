// SPDX-License-Identifier: Apache-2.0
// Feature tests of the analysis library behind `mpgc lsp` (ide/), called directly as clangd's
// tests call ClangdServer: hover, definition, references, rename, completion, formatting,
// outline, semantic tokens, half-typed buffers, and every offset of every example.
#include <fmt/format.h>
#include <unistd.h>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "ide/ide.hpp"
#include "ide/line_index.hpp"

namespace {

using mpg::SourceRange;
using mpg::ide::Analysis;
using mpg::ide::kMainFile;

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::uint32_t at(const std::string& text, const std::string& needle, std::size_t nth = 0) {
  std::size_t pos = text.find(needle);
  for (std::size_t i = 0; i < nth; ++i) pos = text.find(needle, pos + 1);
  REQUIRE(pos != std::string::npos);
  return static_cast<std::uint32_t>(pos);
}

std::string text_of(const Analysis& a, SourceRange r) {
  return a.sources().file(r.file).text().substr(r.begin, r.end - r.begin);
}

const std::string kAnbn = R"(grammar anbn

terminal a, b

attributes START, A {
  inherited max_depth: int
  synthesized depth: int
}

start START(max_depth: int = 3) {
  START.max_depth = max_depth
}

START -> A (1.0) {
           A.max_depth = START.max_depth - 1
           START.depth = A.depth
         }
A -> a b (0.7) { A.depth = 1 }
   | a A b (0.3) {
       A[2].max_depth = A[1].max_depth - 1
       A[1].depth = A[2].depth + 1
     }
)";

}  // namespace

TEST_CASE("line index: offsets and UTF-16 / UTF-8 positions", "[ide]") {
  // "ρ" is 2 bytes and 1 UTF-16 unit; "😀" is 4 bytes and 2 UTF-16 units (a surrogate pair).
  mpg::ide::LineIndex lines("ab\nρx😀y\n");
  using mpg::ide::Encoding;
  CHECK(lines.position(4, Encoding::Utf8) == mpg::ide::Position{1, 1});    // inside ρ: clamps
  CHECK(lines.position(5, Encoding::Utf16) == mpg::ide::Position{1, 1});   // after ρ
  CHECK(lines.position(10, Encoding::Utf16) == mpg::ide::Position{1, 4});  // after 😀
  CHECK(lines.position(10, Encoding::Utf8) == mpg::ide::Position{1, 7});
  CHECK(lines.position(10, Encoding::Utf32) == mpg::ide::Position{1, 3});
  CHECK(lines.offset({1, 4}, Encoding::Utf16) == 10);
  CHECK(lines.offset({1, 99}, Encoding::Utf16) == 11);  // clamps to the end of the line
  CHECK(lines.offset({9, 0}, Encoding::Utf16) == 12);   // past the last line: end of text
}

TEST_CASE("hover: productions, attribute kinds and types, builtins from the stdlib", "[ide]") {
  Analysis a(kAnbn, {});
  REQUIRE(a.program() != nullptr);
  auto h = a.hover(kMainFile, at(kAnbn, "A -> a b"));
  REQUIRE(h);
  CHECK(h->markdown.find("A -> a b (0.7)\n  | a A b (0.3)") != std::string::npos);
  CHECK(text_of(a, h->range) == "A");
  auto depth = a.hover(kMainFile, at(kAnbn, "depth = A.depth") + 12);
  REQUIRE(depth);
  CHECK(depth->markdown.find("synthesized depth: int") != std::string::npos);
  CHECK(depth->markdown.find("attribute of START, A") != std::string::npos);
  auto max = a.hover(kMainFile, at(kAnbn, "A[2].max_depth") + 5);
  REQUIRE(max);
  CHECK(max->markdown.find("inherited max_depth: int") != std::string::npos);

  // The stdlib's own text gives the expected signature and doc comment of `traverse`.
  std::string stdlib = read(std::filesystem::path(MPG_SOURCE_DIR) / "stdlib/sequencing.mpg");
  std::size_t decl = stdlib.find("extern traverse(");
  std::string signature = stdlib.substr(decl, stdlib.find('\n', decl) - decl);
  std::size_t comment = stdlib.rfind("\n// If", decl) + 4;
  std::string first_doc_line = stdlib.substr(comment, stdlib.find('\n', comment) - comment);
  std::string g =
      "grammar g\nuse sequencing\nterminal t\nstart S\nS -> t (1.0) {\n"
      "  traverse(t, S.viapoints)\n}\n";
  Analysis b(g, {});
  auto t = b.hover(kMainFile, at(g, "traverse"));
  REQUIRE(t);
  CHECK(t->markdown.find(signature) != std::string::npos);
  CHECK(t->markdown.find(first_doc_line) != std::string::npos);
  auto endpoint = b.hover(kMainFile, at(g, "viapoints"));
  REQUIRE(endpoint);
  CHECK(endpoint->markdown.find("threaded viapoints: list<point>") != std::string::npos);
  CHECK(endpoint->markdown.find("module `sequencing`") != std::string::npos);
}

TEST_CASE("definition and references: symbols, attributes, modules", "[ide]") {
  Analysis a(kAnbn, {});
  auto d = a.definition(kMainFile, at(kAnbn, "A (1.0)"));
  REQUIRE(d.size() == 1);
  CHECK(d[0].begin == at(kAnbn, "A -> a b"));
  auto attr = a.definition(kMainFile, at(kAnbn, "A[1].depth") + 5);
  REQUIRE(attr.size() == 1);
  CHECK(attr[0].begin == at(kAnbn, "synthesized depth") + 12);
  // `depth` is written 6 times: its declaration and five uses (`max_depth` does not count).
  auto refs = a.references(kMainFile, at(kAnbn, "synthesized depth") + 12, true);
  CHECK(refs.size() == 6);
  CHECK(a.references(kMainFile, at(kAnbn, "synthesized depth") + 12, false).size() == 5);

  std::string g =
      "grammar g\nuse sequencing\nterminal t\nstart S\nS -> t (1.0) {\n"
      "  S.transition = t.endpoint\n}\n";
  Analysis b(g, {});
  auto m = b.definition(kMainFile, at(g, "sequencing"));
  REQUIRE(m.size() == 1);
  CHECK(b.module_name(m[0].file) == "sequencing");
  CHECK(text_of(b, m[0]) == "sequencing");
  auto tr = b.definition(kMainFile, at(g, "transition"));
  REQUIRE(tr.size() == 1);
  const std::string& module = b.sources().file(tr[0].file).text();
  CHECK(module.substr(tr[0].begin - 9, 19) == "threaded transition");
}

TEST_CASE("rename: every occurrence, clashes and keywords refused", "[ide]") {
  Analysis a(kAnbn, {});
  auto edits = a.rename(at(kAnbn, "A -> a b"), "AA");
  REQUIRE(edits);
  std::string renamed = kAnbn;
  for (auto it = edits->rbegin(); it != edits->rend(); ++it)
    renamed.replace(it->range.begin, it->range.end - it->range.begin, it->text);
  // A second method: rename the whole words in the text by hand.
  std::string expected;
  for (std::size_t i = 0; i < kAnbn.size(); ++i) {
    auto word = [&](std::size_t k) {
      return k < kAnbn.size() && (std::isalnum(kAnbn[k]) || kAnbn[k] == '_');
    };
    if (kAnbn[i] == 'A' && !word(i + 1) && (i == 0 || !word(i - 1)))
      expected += "AA";
    else
      expected += kAnbn[i];
  }
  CHECK(renamed == expected);
  CHECK(Analysis(renamed, {}).program() != nullptr);
  CHECK_FALSE(a.rename(at(kAnbn, "A -> a b"), "b"));       // a terminal's name
  CHECK_FALSE(a.rename(at(kAnbn, "A -> a b"), "START"));   // another non-terminal
  CHECK_FALSE(a.rename(at(kAnbn, "A -> a b"), "assert"));  // a keyword
  CHECK_FALSE(a.rename(at(kAnbn, "A -> a b"), "9lives"));  // not a name
  CHECK_FALSE(a.rename(at(kAnbn, "synthesized depth") + 12, "max_depth"));
  auto attr = a.rename(at(kAnbn, "synthesized depth") + 12, "count");
  REQUIRE(attr);
  CHECK(attr->size() == 6);
  std::string g = "grammar g\nuse sequencing\nterminal t\nstart S\nS -> t (1.0)\n";
  Analysis b(g, {});
  CHECK_FALSE(b.rename(at(g, "sequencing"), "x"));
}

TEST_CASE("completion: attributes after X., keywords, modules, symbols and builtins", "[ide]") {
  std::string g = kAnbn + "B -> A (1.0) {\n  A.";
  Analysis a(g, {});
  CHECK_FALSE(a.complete());
  std::set<std::string> labels;
  for (const auto& c : a.complete(static_cast<std::uint32_t>(g.size()))) labels.insert(c.label);
  CHECK(labels == std::set<std::string>{"max_depth", "depth"});

  std::string k =
      "grammar g\nuse sequencing\nterminal t { keywords = [\"stone\"] }\n"
      "terminal u { keywords = [";
  Analysis b(k, {});
  auto items = b.complete(static_cast<std::uint32_t>(k.size()));
  REQUIRE(items.size() == 1);
  CHECK(items[0].label == "\"stone\"");

  std::string u = "grammar g\nuse ";
  Analysis c(u, {});
  auto modules = c.complete(static_cast<std::uint32_t>(u.size()));
  REQUIRE(modules.size() == 1);
  CHECK(modules[0].label == "sequencing");

  std::string s = "grammar g\nuse sequencing\nterminal t\nstart S\nS -> t (1.0) {\n  assert \n}\n";
  Analysis d(s, {});
  bool traverse = false, terminal = false, keyword = false;
  for (const auto& item : d.complete(at(s, "assert ") + 7)) {
    if (item.label == "traverse") traverse = item.detail.find("inout points") != std::string::npos;
    terminal |= item.label == "t" && item.kind == mpg::ide::CompletionKind::Terminal;
    keyword |= item.label == "for" && item.kind == mpg::ide::CompletionKind::Keyword;
  }
  CHECK(traverse);
  CHECK(terminal);
  CHECK(keyword);
}

TEST_CASE("a half-typed buffer still answers for what parsed", "[ide]") {
  std::string g =
      "grammar g\nterminal a, b\nstart S\nS -> T (1.0)\nBROKEN -> a (\n"
      "T -> a b (1.0)\n";
  Analysis a(g, {});
  CHECK_FALSE(a.complete());
  CHECK(a.program() == nullptr);
  REQUIRE_FALSE(a.diagnostics().empty());
  CHECK(a.diagnostics().front().severity == mpg::Severity::Error);
  auto before = a.hover(kMainFile, at(g, "S -> T"));
  REQUIRE(before);
  CHECK(before->markdown.find("S -> T (1.0)") != std::string::npos);
  auto after = a.hover(kMainFile, at(g, "T -> a b"));
  REQUIRE(after);
  CHECK(after->markdown.find("T -> a b (1.0)") != std::string::npos);
  CHECK_FALSE(a.rename(at(g, "T -> a b"), "U"));  // incomplete trees: renaming could miss uses
  CHECK_FALSE(a.format());
}

TEST_CASE("outline and semantic tokens", "[ide]") {
  Analysis a(kAnbn, {});
  std::vector<std::string> names;
  for (const auto& s : a.document_symbols()) names.push_back(s.name);
  CHECK(names == std::vector<std::string>{"a", "b", "attributes", "start START", "START", "A"});
  using mpg::ide::TokenType;
  for (const auto& t : a.semantic_tokens()) {
    std::string word = text_of(a, t.range);
    if (word == "a" || word == "b") CHECK(t.type == TokenType::Terminal);
    if (word == "A" || word == "START") CHECK(t.type == TokenType::NonTerminal);
    if (word == "depth") CHECK((t.modifiers & mpg::ide::kSynthesized) != 0);
    if (word == "max_depth" && t.type == TokenType::Attribute)
      CHECK((t.modifiers & mpg::ide::kInherited) != 0);
  }
}

TEST_CASE("every example: canonical format, and every offset and prefix answers", "[ide]") {
  for (const auto& entry : std::filesystem::recursive_directory_iterator(
           std::filesystem::path(MPG_SOURCE_DIR) / "examples")) {
    if (entry.path().extension() != ".mpg") continue;
    std::string text = read(entry.path());
    mpg::ide::AnalysisOptions options;
    options.path = entry.path().string();
    Analysis a(text, options);
    INFO(entry.path());
    REQUIRE(a.program() != nullptr);
    auto formatted = a.format();
    REQUIRE(formatted);
    CHECK(*formatted == text);  // the examples are kept canonical (mpgc fmt --check)
    for (const auto& o : a.occurrences()) CHECK(text_of(a, o.range) == a.entities()[o.entity].name);
    for (std::uint32_t i = 0; i <= text.size(); i += 3) {
      (void)a.hover(kMainFile, i);
      (void)a.definition(kMainFile, i);
      (void)a.references(kMainFile, i, true);
      (void)a.prepare_rename(i);
    }
    // Prefixes stand for a buffer being typed: each still analyses, and its names are right.
    for (std::uint32_t n = 0; n <= text.size(); n += 97) {
      Analysis p(text.substr(0, n), {});
      for (const auto& o : p.occurrences())
        if (o.range.file == kMainFile) CHECK(text_of(p, o.range) == p.entities()[o.entity].name);
      (void)p.complete(n);
      (void)p.semantic_tokens();
    }
  }
}

TEST_CASE("the grammar's ProMP library: terminal completion, hover, a warning when missing",
          "[ide]") {
  auto dir = std::filesystem::path(MPG_SOURCE_DIR) / "examples/tictactoe";
  nlohmann::json lib = nlohmann::json::parse(read(dir / "tictactoe.promp.json"));
  std::set<std::string> primitives;
  double close_duration = 0;
  for (const auto& p : lib["primitives"]) {
    primitives.insert(p["name"].get<std::string>());
    if (p["name"] == "close") close_duration = p["duration"].get<double>();
  }
  std::string g = "grammar g\nlibrary \"tictactoe.promp.json\"\nterminal close\nterminal ";
  mpg::ide::AnalysisOptions options;
  options.path = (dir / "unsaved.mpg").string();
  Analysis a(g, options);
  std::set<std::string> offered;
  for (const auto& c : a.complete(static_cast<std::uint32_t>(g.size()))) offered.insert(c.label);
  primitives.erase("close");  // already declared
  CHECK(offered == primitives);
  auto h = a.hover(kMainFile, at(g, "close"));
  REQUIRE(h);
  CHECK(h->markdown.find(fmt::format("duration: {:.3f} s", close_duration)) != std::string::npos);
  CHECK(h->markdown.find(fmt::format("DOFs: {}", lib["dofs"].size())) != std::string::npos);

  std::string m =
      "grammar g\nlibrary \"no_such_library.json\"\nterminal a\nstart S\nS -> a (1.0)\n";
  options.path = (dir / "unsaved.mpg").string();
  Analysis b(m, options);
  REQUIRE(b.diagnostics().size() == 1);
  CHECK(b.diagnostics()[0].severity == mpg::Severity::Warning);
  CHECK(text_of(b, b.diagnostics()[0].range) == "\"no_such_library.json\"");
}

TEST_CASE("a module of the user's beside the buffer: checked and navigated like mpgc check",
          "[ide]") {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / fmt::format("mpg_ide_modules_{}", ::getpid());
  fs::create_directories(dir / "lib");
  std::ofstream(dir / "lib" / "budget.mpg") << "module budget\n\nattributes nonterminal {\n"
                                               "  inherited budget: int = 3\n}\n";
  std::string g =
      "grammar g\n\nuse budget\n\nterminal t\n\nSTART -> t (1.0) {\n"
      "           assert START.budget > 0\n         }\n";
  mpg::ide::AnalysisOptions options;
  options.path = (dir / "g.mpg").string();
  // Not beside the buffer: unknown, and the program does not check.
  CHECK(Analysis(g, options).program() == nullptr);
  // On the module path: the buffer checks and `budget` leads into the module's file.
  options.module_path = {(dir / "lib").string()};
  Analysis a(g, options);
  CHECK(a.diagnostics().empty());
  CHECK(a.program() != nullptr);
  auto d = a.definition(kMainFile, at(g, "budget >"));
  REQUIRE(d.size() == 1);
  CHECK(a.sources().file(d[0].file).name() == (dir / "lib" / "budget.mpg").string());
  CHECK(text_of(a, d[0]) == "budget");
  fs::remove_all(dir);
}

TEST_CASE("a module file in the editor: no error for being a module, formatted, checked", "[ide]") {
  // The built-in module as a buffer of its own: it checks, and is kept canonical.
  const std::string stdlib = read(std::filesystem::path(MPG_SOURCE_DIR) / "stdlib/sequencing.mpg");
  Analysis s(stdlib, {});
  CHECK(s.diagnostics().empty());
  REQUIRE(s.program() != nullptr);
  CHECK(s.program()->is_module);
  auto same = s.format();
  REQUIRE(same);
  CHECK(*same == stdlib);
  // A module written loosely formats to the canonical text (spelt out by hand here).
  Analysis loose(
      "module   mine\nattributes nonterminal {  inherited budget : int = 3 }\n"
      "extern ready(a: terminal)->bool\n",
      {});
  CHECK(loose.diagnostics().empty());
  auto formatted = loose.format();
  REQUIRE(formatted);
  CHECK(*formatted ==
        "module mine\n\nattributes nonterminal {\n  inherited budget: int = 3\n}\n\n"
        "extern ready(a: terminal) -> bool\n");
  // What a module cannot hold is still an error, at the rule.
  const std::string bad = "module bad\n\nterminal t\n\nS -> t (1.0)\n";
  Analysis b(bad, {});
  REQUIRE(b.diagnostics().size() == 1);
  CHECK(b.diagnostics()[0].severity == mpg::Severity::Error);
  CHECK(b.diagnostics()[0].message == "modules cannot define rules");
  CHECK(b.diagnostic_sources().file(kMainFile).text().substr(b.diagnostics()[0].range.begin, 1) ==
        "S");
}

TEST_CASE("repetition, options and groups: hover as written, names, every offset", "[ide]") {
  const std::string g =
      "grammar g\n\nterminal a, b, c\n\nstart S\n\n"
      "S -> a+[0.7] (b (0.5) | T (0.5))?[0.4] (1.0)\n"
      "T -> (a c (0.5) | c (0.5))*[0.2] b (1.0)\n";
  Analysis a(g, {});
  REQUIRE(a.program() != nullptr);
  auto h = a.hover(kMainFile, at(g, "S -> a"));
  REQUIRE(h);
  CHECK(h->markdown.find("S -> a+[0.7] (b (0.5) | T (0.5))?[0.4] (1.0)") != std::string::npos);
  // The symbols inside groups are occurrences like any other; the generated rules are not.
  auto refs = a.references(kMainFile, at(g, "T -> "), true);
  CHECK(refs.size() == 2);
  for (const auto& o : a.occurrences()) CHECK(text_of(a, o.range) == a.entities()[o.entity].name);
  for (const auto& e : a.entities()) CHECK(e.name.find("_PLUS") == std::string::npos);
  auto formatted = a.format();
  REQUIRE(formatted);
  CHECK(*formatted == g);
  for (std::uint32_t i = 0; i <= g.size(); ++i) {
    (void)a.hover(kMainFile, i);
    (void)a.definition(kMainFile, i);
    (void)a.complete(i);
    Analysis p(g.substr(0, i), {});
    (void)p.semantic_tokens();
  }
}
