// SPDX-License-Identifier: Apache-2.0
// Type interning and assignability (ir/).
#include "ir/types.hpp"

namespace mpg::ir {

TypeTable::TypeTable() {
  for (TypeKind k : {TypeKind::Error, TypeKind::Void, TypeKind::Number, TypeKind::Int,
                     TypeKind::Bool, TypeKind::String, TypeKind::Point, TypeKind::Terminal,
                     TypeKind::NonTerminal, TypeKind::EmptyList, TypeKind::EmptyMap})
    entries_.push_back({k, kErrorType});
}

TypeId TypeTable::intern(TypeKind kind, TypeId elem) {
  for (TypeId i = 0; i < entries_.size(); ++i)
    if (entries_[i].kind == kind && entries_[i].elem == elem) return i;
  entries_.push_back({kind, elem});
  return static_cast<TypeId>(entries_.size() - 1);
}

TypeId TypeTable::list_of(TypeId elem) {
  return intern(TypeKind::List, elem);
}
TypeId TypeTable::map_of(TypeId elem) {
  return intern(TypeKind::Map, elem);
}

std::string TypeTable::name(TypeId t) const {
  switch (kind(t)) {
    case TypeKind::Error:
      return "<error>";
    case TypeKind::Void:
      return "void";
    case TypeKind::Number:
      return "number";
    case TypeKind::Int:
      return "int";
    case TypeKind::Bool:
      return "bool";
    case TypeKind::String:
      return "string";
    case TypeKind::Point:
      return "point";
    case TypeKind::List:
      return "list<" + name(elem(t)) + ">";
    case TypeKind::Map:
      return "map<" + name(elem(t)) + ">";
    case TypeKind::Terminal:
      return "terminal";
    case TypeKind::NonTerminal:
      return "nonterminal";
    case TypeKind::EmptyList:
      return "list<?>";
    case TypeKind::EmptyMap:
      return "map<?>";
  }
  return "?";
}

bool TypeTable::assignable(TypeId from, TypeId to) const {
  if (from == to || from == kErrorType || to == kErrorType) return true;
  TypeKind f = kind(from), k = kind(to);
  if (f == TypeKind::Int && k == TypeKind::Number) return true;
  if (f == TypeKind::EmptyList && k == TypeKind::List) return true;
  if (f == TypeKind::EmptyMap && k == TypeKind::Map) return true;
  if (f == k && (f == TypeKind::List || f == TypeKind::Map))
    return assignable(elem(from), elem(to));
  return false;
}

}  // namespace mpg::ir
