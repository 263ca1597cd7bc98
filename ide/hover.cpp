// SPDX-License-Identifier: Apache-2.0
// Hover cards (ide/): productions with probabilities for a non-terminal, keywords and the ProMP
// library's category, DOFs and duration for a terminal, kind, type and declaration for an
// attribute, signature and doc comment for a builtin.
#include <fmt/format.h>

#include "ide/analysis_data.hpp"
#include "runtime/promp/categories.hpp"

namespace mpg::ide {

namespace {

std::string code(std::string_view text) {
  return fmt::format("```mpg\n{}\n```", text);
}

// `declared in module sequencing` or `declared on line 12`.
std::string where(const AnalysisData& d, SourceRange r) {
  if (!r.valid()) return "built in";
  if (r.file != kMainFile) return fmt::format("declared in module `{}`", d.module_names[r.file]);
  return fmt::format("declared on line {}", d.sources.file(r.file).line_column(r.begin).line);
}

std::string with_doc(std::string card, const Entity& e) {
  if (!e.doc.empty()) card += "\n\n" + e.doc;
  return card;
}

/// A right-hand side as written, repetitions and groups included, on one line.
std::string rhs_text(const AnalysisData& d, const frontend::ast::Alternative& alt) {
  if (alt.items.empty()) return {};
  const SourceRange first = alt.items.front().range;
  std::string out;
  for (char c : d.slice({first.file, first.begin, alt.items.back().range.end})) {
    const bool space = c == ' ' || c == '\n' || c == '\t' || c == '\r';
    if (!space)
      out += c;
    else if (!out.empty() && out.back() != ' ')
      out += ' ';
  }
  return out;
}

std::string nonterminal_card(const AnalysisData& d, std::uint32_t id) {
  const Entity& e = d.entities[id];
  std::string text;
  for (const auto& [entity, rule] : d.rules) {
    if (entity != id) continue;
    std::string indent(e.name.size() + 1, ' ');
    for (std::size_t i = 0; i < rule->alternatives.size(); ++i) {
      const frontend::ast::Alternative& alt = rule->alternatives[i];
      std::string line = i == 0 ? e.name + " ->" : indent + "|";
      line += " " + rhs_text(d, alt);
      if (alt.probability) line += fmt::format(" ({})", d.slice(alt.probability_range));
      text += (text.empty() ? "" : "\n") + line;
    }
  }
  if (text.empty()) text = e.name + " (no productions)";
  return with_doc(code(text) + "\n\nnon-terminal, " + where(d, e.declaration), e);
}

std::string library_lines(const AnalysisData& d, const std::string& name) {
  if (!d.library) {
    if (!d.library_error.empty()) return "\n\nlibrary not loaded: " + d.library_error;
    return "";
  }
  const promp::Library& lib = *d.library;
  const promp::ProMP* p = lib.find(name);
  if (!p) return fmt::format("\n\nno primitive `{}` in the library `{}`", name, d.library_path);
  std::string categories;
  for (int c : promp::assign_categories(promp::psi_vel(*p), lib.categories))
    categories +=
        (categories.empty() ? "" : ", ") + lib.categories[static_cast<std::size_t>(c)].name;
  std::string dofs;
  for (const std::string& n : lib.dof_names) dofs += (dofs.empty() ? "" : ", ") + n;
  return fmt::format(
      "\n\n**primitive** from `{}`:\n- category: {}\n- DOFs: {} ({})\n"
      "- duration: {:.3f} s\n- learned from {} demonstrations",
      d.library_path, categories.empty() ? "none (it does not move)" : categories, p->n_dofs, dofs,
      p->duration, p->n_demos);
}

std::string terminal_card(const AnalysisData& d, std::uint32_t id) {
  const Entity& e = d.entities[id];
  std::string text = "terminal " + e.name;
  std::string values;
  for (const auto& [entity, decl] : d.terminal_decls) {
    if (entity != id) continue;
    for (const auto& [name, value] : decl->values)
      values +=
          fmt::format("{}{} = {}", values.empty() ? "" : ", ", name.text, d.slice(value->range));
  }
  if (!values.empty()) text += " { " + values + " }";
  return with_doc(
      code(text) + "\n\nterminal, " + where(d, e.declaration) + library_lines(d, e.name), e);
}

std::string attribute_card(const AnalysisData& d, const Entity& e) {
  std::string text = fmt::format("{} {}: {}", attr_kind_text(e), e.name, e.type);
  return with_doc(
      code(text) + fmt::format("\n\nattribute of {}, {}", e.detail, where(d, e.declaration)), e);
}

std::string card(const AnalysisData& d, std::uint32_t id) {
  const Entity& e = d.entities[id];
  switch (e.kind) {
    case EntityKind::NonTerminal:
      return nonterminal_card(d, id);
    case EntityKind::Terminal:
      return terminal_card(d, id);
    case EntityKind::Attribute:
      return attribute_card(d, e);
    case EntityKind::Builtin:
      return with_doc(code(e.detail) + "\n\nbuiltin, " + where(d, e.declaration), e);
    case EntityKind::Module:
      return with_doc(code("module " + e.name), e);
    case EntityKind::Parameter:
      return code(e.detail) + "\n\nparameter";
    case EntityKind::Local:
      return code(e.name) + "\n\nlocal variable";
    case EntityKind::SchemeVariable:
      return code(fmt::format("{}: {}", e.name, e.type)) + "\n\nscheme variable";
  }
  return {};
}

}  // namespace

std::optional<Hover> Analysis::hover(FileId file, std::uint32_t offset) const {
  const Occurrence* o = occurrence_at(file, offset);
  if (!o) return std::nullopt;
  return Hover{o->range, card(*data_, o->entity)};
}

}  // namespace mpg::ide
