// SPDX-License-Identifier: Apache-2.0
// Attribute types of the .mpg language (ir/): number, int, bool, string, point, list<T>,
// map<T> (string keys), plus the symbol types that only builtin parameters use.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mpg::ir {

enum class TypeKind : std::uint8_t {
  Error,  ///< the type of an expression that failed to check; compatible with everything
  Void,
  Number,  ///< double
  Int,     ///< 64-bit signed
  Bool,
  String,
  Point,  ///< a vector in the primitive state space (one entry per DOF)
  List,   ///< list<elem>
  Map,    ///< map<elem>, keys are strings
  Terminal,
  NonTerminal,
  EmptyList,  ///< the type of `[]`, assignable to any list
  EmptyMap,   ///< the type of `{}`, assignable to any map
};

/// Index into a TypeTable. The scalar types have fixed ids.
using TypeId = std::uint32_t;
inline constexpr TypeId kErrorType = 0, kVoidType = 1, kNumberType = 2, kIntType = 3, kBoolType = 4,
                        kStringType = 5, kPointType = 6, kTerminalType = 7, kNonTerminalType = 8,
                        kEmptyListType = 9, kEmptyMapType = 10;

/// Interns composite types so that equal types have equal ids.
class TypeTable {
 public:
  TypeTable();
  TypeId list_of(TypeId elem);
  TypeId map_of(TypeId elem);
  [[nodiscard]] TypeKind kind(TypeId t) const { return entries_[t].kind; }
  [[nodiscard]] TypeId elem(TypeId t) const { return entries_[t].elem; }
  /// Spelling as in source: `list<point>`, `map<list<point>>`.
  [[nodiscard]] std::string name(TypeId t) const;
  /// Whether a value of type `from` can be stored where `to` is expected (int widens to number,
  /// `[]` and `{}` fit any list or map, Error fits everything).
  [[nodiscard]] bool assignable(TypeId from, TypeId to) const;
  [[nodiscard]] bool is_numeric(TypeId t) const {
    return kind(t) == TypeKind::Number || kind(t) == TypeKind::Int;
  }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    TypeKind kind;
    TypeId elem;
  };
  TypeId intern(TypeKind kind, TypeId elem);
  std::vector<Entry> entries_;
};

}  // namespace mpg::ir
