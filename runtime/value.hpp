// SPDX-License-Identifier: Apache-2.0
// Runtime values of the attribute interpreter (runtime/): the tagged Value that every frame slot,
// local and builtin argument holds. Lowering (lower.hpp) turns constants into Values ahead of time.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace mpg::runtime {

/// A dynamically tagged value. The checker has typed every expression, so the interpreter only
/// reads the tag to pick arithmetic (int or number) and to report internal inconsistencies.
struct Value {
  enum class Kind : std::uint8_t { None, Number, Int, Bool, String, Point, List, Map };
  Kind kind = Kind::None;
  double number = 0.0;       ///< Number
  std::int64_t integer = 0;  ///< Int; Bool (0/1)
  std::string text;          ///< String
  Eigen::VectorXd point;     ///< Point: one entry per DOF, in joint units
  std::vector<Value> list;   ///< List elements
  /// Map entries, sorted by key (so iteration and printing are deterministic).
  std::vector<std::pair<std::string, Value>> map;

  static Value make_number(double x);
  static Value make_int(std::int64_t i);
  static Value make_bool(bool b);
  static Value make_string(std::string s);
  static Value make_point(Eigen::VectorXd p);
  static Value make_list(std::vector<Value> elements = {});
  static Value make_map();

  [[nodiscard]] bool truthy() const { return integer != 0; }
  /// Number or Int as a double.
  [[nodiscard]] double as_double() const {
    return kind == Kind::Int ? static_cast<double>(integer) : number;
  }
  /// The entry of `key` in a map, or nullptr.
  [[nodiscard]] const Value* find(const std::string& key) const;
  /// The entry of `key` in a map, inserted (as None) when missing.
  Value& at_key(const std::string& key);
  /// Number of elements of a list, map, string or point.
  [[nodiscard]] std::int64_t size() const;
};

/// Deep equality (Int and Number compare numerically; points element-wise, exactly).
bool operator==(const Value& a, const Value& b);

/// Readable form for trees, logs and explanations: `3`, `0.5`, `"s"`, `[0.1, 0.2]`, `{"k": …}`.
/// Points and numbers print with `digits` significant digits.
std::string to_string(const Value& v, int digits = 4);

/// Appends a canonical byte encoding of `v` to `out` (the memo key of incoming attribute sets).
void encode(const Value& v, std::string& out);

}  // namespace mpg::runtime
