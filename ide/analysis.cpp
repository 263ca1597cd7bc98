// SPDX-License-Identifier: Apache-2.0
// Building an ide::Analysis (ide/): compile the buffer as `mpgc check` does for diagnostics and
// the IR, then parse it again with error recovery (unparsable top-level items blanked out, byte
// offsets kept) so that a half-typed buffer still has syntax trees to answer from.
#include <fmt/format.h>
#include <algorithm>
#include <filesystem>

#include "frontend/frontend.hpp"
#include "frontend/parser.hpp"
#include "ide/analysis_data.hpp"
#include "ir/printer.hpp"
#include "stdlib/stdlib.hpp"

namespace mpg::ide {

namespace {

// At most this many items are blanked before recovery gives up on the rest of the buffer.
constexpr int kMaxRecoveries = 64;

// Byte offsets where top-level items start: lines that begin with neither white space, nor a
// comment, nor the `|`, `}` or `)` that continue an item.
std::vector<std::uint32_t> item_starts(std::string_view text) {
  std::vector<std::uint32_t> starts;
  for (std::size_t i = 0; i < text.size(); i = text.find('\n', i) + 1) {
    char c = text[i];
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n' && c != '/' && c != '|' && c != '}' &&
        c != ')')
      starts.push_back(static_cast<std::uint32_t>(i));
    if (text.find('\n', i) == std::string_view::npos) break;
  }
  return starts;
}

// Blanks the item that a syntax error at `error` belongs to: the item before when the error
// sits right at an item start (that item is unterminated), else the item around it. Newlines
// stay, so every other byte keeps its offset. Returns false when nothing was left to blank.
bool blank_item(std::string& text, std::uint32_t error) {
  std::vector<std::uint32_t> starts = item_starts(text);
  auto n = static_cast<std::uint32_t>(text.size());
  error = std::min(error, n);
  auto it = std::upper_bound(starts.begin(), starts.end(), error);
  std::uint32_t begin = 0, end = 0;
  if (it == starts.begin()) {
    end = starts.empty() ? n : starts.front();
  } else {
    auto k = static_cast<std::size_t>(it - starts.begin() - 1);
    if (starts[k] == error && k > 0) {
      begin = starts[k - 1];
      end = error;
    } else {
      begin = starts[k];
      end = k + 1 < starts.size() ? starts[k + 1] : n;
    }
  }
  bool changed = false;
  for (std::uint32_t i = begin; i < end; ++i)
    if (text[i] != '\n' && text[i] != ' ') {
      text[i] = ' ';
      changed = true;
    }
  return changed;
}

// Parses `text` as file kMainFile of a fresh `sources`, blanking unparsable items until it
// parses. Returns nullopt when even the header does not parse.
std::optional<frontend::ast::File> parse_recovering(std::string text, SourceManager& sources) {
  for (int attempt = 0; attempt <= kMaxRecoveries; ++attempt) {
    sources = SourceManager();
    FileId id = sources.add("<recovered>", text);
    Diagnostics diagnostics;
    auto file = frontend::parse(sources, id, diagnostics);
    if (file) return file;
    std::uint32_t error = static_cast<std::uint32_t>(text.size());
    for (const Diagnostic& d : diagnostics.all())
      if (d.range.valid()) {
        error = d.range.begin;
        break;
      }
    if (!blank_item(text, error)) return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace

std::string_view AnalysisData::slice(SourceRange r) const {
  if (!r.valid() || r.file >= sources.size()) return {};
  const std::string& t = sources.file(r.file).text();
  if (r.begin > t.size() || r.end > t.size() || r.begin > r.end) return {};
  return std::string_view(t).substr(r.begin, r.end - r.begin);
}

std::vector<std::uint32_t> AnalysisData::find(EntityKind kind, std::string_view name) const {
  std::vector<std::uint32_t> out;
  for (std::uint32_t i = 0; i < entities.size(); ++i)
    if (entities[i].kind == kind && entities[i].name == name) out.push_back(i);
  return out;
}

namespace {

// The compile options of the buffer: its modules resolve as `mpgc check` resolves them.
frontend::CompileOptions compile_options_of(const AnalysisOptions& options) {
  frontend::CompileOptions o;
  o.resolve_module = stdlib::find_module;
  o.module_names = stdlib::module_names();
  o.accept_module = true;  // a module of one's own is edited, checked and formatted too
  o.module_path =
      frontend::module_search_path(options.path.empty() ? "." : options.path, options.module_path);
  if (options.path.empty()) o.module_path.erase(o.module_path.begin());  // no folder of its own
  return o;
}

// Adds the modules `file` uses, depth first, each once.
void load_modules(AnalysisData& d, const frontend::ast::File& file, int depth) {
  if (depth > 16) return;
  for (const frontend::ast::Use& use : file.uses) {
    const std::string& name = use.module.text;
    if (std::find(d.module_names.begin(), d.module_names.end(), name) != d.module_names.end())
      continue;
    std::optional<frontend::ModuleSource> found =
        frontend::find_module_source(name, compile_options_of(d.options));
    if (!found) continue;
    FileId id = d.sources.add(std::move(found->path), std::move(found->text));
    Diagnostics ignored;
    d.files.push_back(frontend::parse(d.sources, id, ignored));
    d.module_names.push_back(name);
    if (d.files.back()) load_modules(d, *d.files.back(), depth + 1);
  }
}

void load_library(AnalysisData& d) {
  const auto& main = d.files[kMainFile];
  if (!d.options.load_library || !main || !main->library) return;
  namespace fs = std::filesystem;
  fs::path p(*main->library);
  if (p.is_relative() && !d.options.path.empty()) p = fs::path(d.options.path).parent_path() / p;
  d.library_path = p.string();
  auto lib = promp::load_library(d.library_path);
  if (lib) {
    d.library = std::move(lib.value());
    return;
  }
  d.library_error = lib.error();
  Diagnostic diag;
  diag.severity = Severity::Warning;
  diag.range = main->library_range;
  diag.message = fmt::format("library not loaded, so hover and completion know no primitives: {}",
                             lib.error());
  d.diagnostics.push_back(std::move(diag));
}

}  // namespace

Analysis::Analysis(const std::string& text, const AnalysisOptions& options)
    : data_(std::make_unique<AnalysisData>()) {
  AnalysisData& d = *data_;
  d.options = options;
  d.sources.add(options.path.empty() ? "<buffer>" : options.path, text);
  {
    frontend::CompileOptions compile_options = compile_options_of(options);
    Diagnostics diagnostics;
    d.diagnostic_sources.add(options.path.empty() ? "<buffer>" : options.path, text);
    d.program = frontend::compile(d.diagnostic_sources, kMainFile, compile_options, diagnostics);
    d.diagnostics = diagnostics.all();
  }
  {
    Diagnostics syntax;
    auto main = frontend::parse(d.sources, kMainFile, syntax);
    if (!main) {
      d.complete = false;
      main = parse_recovering(text, d.recovered_sources);
    }
    d.files.push_back(std::move(main));
    d.module_names.emplace_back();
  }
  if (d.files[kMainFile]) load_modules(d, *d.files[kMainFile], 0);
  load_library(d);
  build_index(d);
}

Analysis::~Analysis() = default;
Analysis::Analysis(Analysis&&) noexcept = default;
Analysis& Analysis::operator=(Analysis&&) noexcept = default;

const SourceManager& Analysis::sources() const {
  return data_->sources;
}
const std::vector<Diagnostic>& Analysis::diagnostics() const {
  return data_->diagnostics;
}
const SourceManager& Analysis::diagnostic_sources() const {
  return data_->diagnostic_sources;
}
const ir::Program* Analysis::program() const {
  return data_->program ? &*data_->program : nullptr;
}
bool Analysis::complete() const {
  return data_->complete;
}
const std::vector<Entity>& Analysis::entities() const {
  return data_->entities;
}
const std::vector<Occurrence>& Analysis::occurrences() const {
  return data_->occurrences;
}

const Occurrence* Analysis::occurrence_at(FileId file, std::uint32_t offset) const {
  const auto& occ = data_->occurrences;
  auto it = std::lower_bound(occ.begin(), occ.end(), std::pair{file, offset},
                             [](const Occurrence& o, std::pair<FileId, std::uint32_t> key) {
                               return std::pair{o.range.file, o.range.end} < key;
                             });
  if (it != occ.end() && it->range.file == file && it->range.begin <= offset &&
      offset <= it->range.end)
    return &*it;
  return nullptr;
}

Expected<std::string> Analysis::format() const {
  if (!data_->program)
    return make_error("the buffer has errors; 'mpgc fmt' formats only a grammar that checks");
  return ir::print_mpg(*data_->program);
}

std::string Analysis::module_name(FileId file) const {
  return file < data_->module_names.size() ? data_->module_names[file] : std::string();
}

std::optional<FileId> Analysis::module_file(std::string_view name) const {
  for (FileId i = 1; i < data_->module_names.size(); ++i)
    if (data_->module_names[i] == name) return i;
  return std::nullopt;
}

}  // namespace mpg::ide
