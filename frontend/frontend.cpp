// SPDX-License-Identifier: Apache-2.0
// The front end's entry point (frontend/): parse the main file, load the modules it uses (each
// once, in order of first use: NAME.mpg from the search path, else the built-in module), then
// check and lower everything into one ir::Program.
#include "frontend/frontend.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <system_error>

#include "frontend/checker.hpp"
#include "frontend/desugar.hpp"
#include "frontend/parser.hpp"
#include "util/files.hpp"

namespace mpg::frontend {

namespace {

namespace fs = std::filesystem;

bool is_module_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

/// The first NAME.mpg on the search path, or nullopt.
std::optional<std::string> user_module_file(std::string_view name, const CompileOptions& options) {
  for (const std::string& dir : options.module_path) {
    fs::path p = fs::path(dir.empty() ? "." : dir) / (std::string(name) + ".mpg");
    if (is_module_file(p)) return p.lexically_normal().string();
  }
  return std::nullopt;
}

/// `use`'s module as find_module_source finds it. Reports a file that cannot be read, or one
/// with a built-in module's name, at the `use`.
std::optional<ModuleSource> find_module_file(const ast::Name& use, const CompileOptions& options,
                                             Diagnostics& diagnostics) {
  std::optional<std::string> builtin;
  if (options.resolve_module) builtin = options.resolve_module(use.text);
  std::optional<std::string> file = user_module_file(use.text, options);
  if (!file) {
    if (!builtin) return std::nullopt;
    return ModuleSource{fmt::format("<stdlib>/{}.mpg", use.text), std::move(*builtin)};
  }
  if (builtin) {
    auto& e = diagnostics.error(
        use.range,
        fmt::format("module file '{}' has the name of the built-in module '{}'", *file, use.text));
    e.notes.push_back({{},
                       "built-in module names are reserved: rename the file and its `module` "
                       "line"});
    return std::nullopt;
  }
  std::string error;
  auto text = read_file(*file, error);
  if (!text) {
    diagnostics.error(use.range, error);
    return std::nullopt;
  }
  return ModuleSource{std::move(*file), std::move(*text)};
}

/// True when the file at `p` starts, after white space and comments, with `module STEM`, STEM
/// its file name without `.mpg`: a module that `use STEM` loads (not a grammar, nor a module
/// under another name).
bool declares_module(const fs::path& p) {
  std::string error;
  std::optional<std::string> text = read_file(p.string(), error);
  if (!text) return false;
  std::string_view t = *text;
  for (;;) {
    std::size_t start = t.find_first_not_of(" \t\r\n");
    if (start == std::string_view::npos) return false;
    t.remove_prefix(start);
    if (t.starts_with("//")) {
      std::size_t end = t.find('\n');
      t.remove_prefix(end == std::string_view::npos ? t.size() : end);
    } else if (t.starts_with("/*")) {
      std::size_t end = t.find("*/");
      if (end == std::string_view::npos) return false;
      t.remove_prefix(end + 2);
    } else {
      if (!t.starts_with("module") || t.size() <= 6 ||
          !std::isspace(static_cast<unsigned char>(t[6])))
        return false;
      t.remove_prefix(6);
      t.remove_prefix(std::min(t.size(), t.find_first_not_of(" \t\r\n")));
      const std::string stem = p.stem().string();
      return t.starts_with(stem) &&
             (t.size() == stem.size() ||
              !(std::isalnum(static_cast<unsigned char>(t[stem.size()])) || t[stem.size()] == '_'));
    }
  }
}

/// Every module `use` could load: the built-in ones and the module files on the search path.
std::vector<std::string> available_modules(const CompileOptions& options) {
  std::set<std::string> names(options.module_names.begin(), options.module_names.end());
  for (const std::string& dir : options.module_path) {
    std::error_code ec;
    for (fs::directory_iterator it(dir.empty() ? "." : dir, ec), end; !ec && it != end;
         it.increment(ec))
      if (it->path().extension() == ".mpg" && is_module_file(it->path()) &&
          declares_module(it->path()))
        names.insert(it->path().stem().string());
  }
  return {names.begin(), names.end()};
}

void report_unknown_module(const ast::Name& use, const CompileOptions& options,
                           Diagnostics& diagnostics) {
  std::vector<std::string> names = available_modules(options);
  std::string c = closest_name(use.text, names);
  auto& e =
      diagnostics.error(use.range, fmt::format("unknown module '{}'{}", use.text,
                                               c.empty() ? "" : "; did you mean '" + c + "'?"));
  std::string where = options.module_path.empty()
                          ? std::string("built in")
                          : fmt::format("searched {} and the built-in modules",
                                        fmt::join(options.module_path, ", "));
  e.notes.push_back({{},
                     names.empty()
                         ? fmt::format("no modules found ({})", where)
                         : fmt::format("modules found: {} ({})", fmt::join(names, ", "), where)});
}

// Loads `file`'s modules depth first; modules come before the files that use them.
void load_uses(SourceManager& sources, const ast::File& file, const CompileOptions& options,
               Diagnostics& diagnostics, std::vector<std::string>& active, ParsedProgram& parsed) {
  for (const ast::Use& use : file.uses) {
    const std::string& name = use.module.text;
    bool loaded = std::any_of(parsed.modules.begin(), parsed.modules.end(),
                              [&](const ast::File& m) { return m.name.text == name; });
    if (loaded) continue;
    if (std::find(active.begin(), active.end(), name) != active.end()) {
      diagnostics.error(use.module.range, fmt::format("module '{}' uses itself", name));
      continue;
    }
    std::size_t errors = diagnostics.error_count();
    std::optional<ModuleSource> found = find_module_file(use.module, options, diagnostics);
    if (!found) {
      if (diagnostics.error_count() == errors)
        report_unknown_module(use.module, options, diagnostics);
      continue;
    }
    FileId id = sources.add(std::move(found->path), std::move(found->text));
    auto module = parse(sources, id, diagnostics, options.max_nesting);
    if (!module) continue;
    if (!module->is_module || module->name.text != name) {
      diagnostics.error(
          module->name.range,
          fmt::format("module file for '{}' must start with 'module {}'", name, name));
      continue;
    }
    active.push_back(name);
    load_uses(sources, *module, options, diagnostics, active, parsed);
    active.pop_back();
    parsed.modules.push_back(std::move(*module));
  }
}

}  // namespace

std::vector<std::string> module_search_path(const std::string& grammar_path,
                                            const std::vector<std::string>& extra) {
  std::string folder = fs::path(grammar_path).parent_path().string();
  std::vector<std::string> path{folder.empty() ? "." : folder};
  path.insert(path.end(), extra.begin(), extra.end());
  if (const char* env = std::getenv("MPG_MODULE_PATH")) {
    std::string_view rest = env;
    while (!rest.empty()) {
      std::size_t colon = rest.find(':');
      std::string_view dir = rest.substr(0, colon);
      if (!dir.empty()) path.emplace_back(dir);
      rest = colon == std::string_view::npos ? std::string_view() : rest.substr(colon + 1);
    }
  }
  return path;
}

std::optional<ModuleSource> find_module_source(std::string_view name,
                                               const CompileOptions& options) {
  if (std::optional<std::string> file = user_module_file(name, options)) {
    std::string error;
    if (auto text = read_file(*file, error))
      return ModuleSource{std::move(*file), std::move(*text)};
    return std::nullopt;
  }
  if (!options.resolve_module) return std::nullopt;
  if (auto text = options.resolve_module(name))
    return ModuleSource{fmt::format("<stdlib>/{}.mpg", name), std::move(*text)};
  return std::nullopt;
}

std::optional<ir::Program> compile(SourceManager& sources, FileId file,
                                   const CompileOptions& options, Diagnostics& diagnostics) {
  auto main = parse(sources, file, diagnostics, options.max_nesting);
  if (!main) return std::nullopt;
  ParsedProgram parsed;
  std::vector<std::string> active;
  load_uses(sources, *main, options, diagnostics, active, parsed);
  if (diagnostics.has_errors()) return std::nullopt;
  parsed.main = std::move(*main);
  parsed.sugar = desugar(parsed, diagnostics);
  return check(parsed, options, diagnostics);
}

std::optional<ir::Program> compile_text(SourceManager& sources, std::string name, std::string text,
                                        const CompileOptions& options, Diagnostics& diagnostics) {
  FileId id = sources.add(std::move(name), std::move(text));
  return compile(sources, id, options, diagnostics);
}

}  // namespace mpg::frontend
