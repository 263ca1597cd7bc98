// SPDX-License-Identifier: Apache-2.0
// Assembling an emitted program from a grammar structure (ir/).
#include "ir/build.hpp"

namespace mpg::ir {

Program make_program(const SymbolTable& symbols, const Grammar& grammar,
                     const ProgramSkeleton& skeleton) {
  Program p;
  p.name = skeleton.name;
  for (const std::string& u : skeleton.uses) p.uses.push_back({u, {}});
  p.modules = skeleton.uses;
  p.library = skeleton.library;
  p.symbols = symbols;
  p.grammar = grammar;
  for (Rule& r : p.grammar.rules)
    for (Production& pr : r.productions) pr.block = kNoBlock;
  AttrId keywords_attr = 0;
  if (!skeleton.keywords.empty()) {
    AttrDecl decl;
    decl.name = "keywords";
    decl.type = p.types.list_of(kStringType);
    decl.origin = 1;  // declared by a used module, so not printed
    p.attributes.push_back(decl);
  }
  // One declaration per distinct keyword set, in order of first appearance.
  std::vector<std::vector<std::string>> sets;
  std::vector<std::vector<SymbolId>> members;
  for (SymbolId s = 0; s < symbols.size(); ++s) {
    if (!symbols.is_terminal(s)) continue;
    auto it = skeleton.keywords.find(symbols.name(s));
    std::vector<std::string> set =
        it == skeleton.keywords.end() ? std::vector<std::string>{} : it->second;
    std::size_t k = 0;
    while (k < sets.size() && sets[k] != set) ++k;
    if (k == sets.size()) {
      sets.push_back(set);
      members.emplace_back();
    }
    members[k].push_back(s);
  }
  for (std::size_t k = 0; k < sets.size(); ++k) {
    TerminalDecl decl;
    decl.symbols = members[k];
    if (!sets[k].empty()) {
      Expr list;
      list.kind = ExprKind::List;
      list.type = p.types.list_of(kStringType);
      for (const std::string& key : sets[k]) {
        Expr e;
        e.kind = ExprKind::String;
        e.type = kStringType;
        e.text = key;
        list.args.push_back(p.add(std::move(e)));
      }
      decl.values.emplace_back(keywords_attr, p.add(std::move(list)));
    }
    p.terminal_decls.push_back(std::move(decl));
  }
  return p;
}

std::map<std::string, std::vector<std::string>> terminal_keywords(const Program& program) {
  std::map<std::string, std::vector<std::string>> out;
  for (const TerminalDecl& decl : program.terminal_decls)
    for (const auto& [attr, value] : decl.values) {
      if (attr >= program.attributes.size() || program.attributes[attr].name != "keywords" ||
          value >= program.exprs.size() || program.exprs[value].kind != ExprKind::List)
        continue;
      for (SymbolId t : decl.symbols)
        for (ExprId k : program.exprs[value].args)
          if (k < program.exprs.size() && program.exprs[k].kind == ExprKind::String)
            out[program.symbols.name(t)].push_back(program.exprs[k].text);
    }
  return out;
}

}  // namespace mpg::ir
