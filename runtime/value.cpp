// SPDX-License-Identifier: Apache-2.0
// Runtime values (runtime/): constructors, equality, printing and the memo-key encoding.
#include "runtime/value.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cstring>

namespace mpg::runtime {

Value Value::make_number(double x) {
  Value v;
  v.kind = Kind::Number;
  v.number = x;
  return v;
}
Value Value::make_int(std::int64_t i) {
  Value v;
  v.kind = Kind::Int;
  v.integer = i;
  return v;
}
Value Value::make_bool(bool b) {
  Value v;
  v.kind = Kind::Bool;
  v.integer = b ? 1 : 0;
  return v;
}
Value Value::make_string(std::string s) {
  Value v;
  v.kind = Kind::String;
  v.text = std::move(s);
  return v;
}
Value Value::make_point(Eigen::VectorXd p) {
  Value v;
  v.kind = Kind::Point;
  v.point = std::move(p);
  return v;
}
Value Value::make_list(std::vector<Value> elements) {
  Value v;
  v.kind = Kind::List;
  v.list = std::move(elements);
  return v;
}
Value Value::make_map() {
  Value v;
  v.kind = Kind::Map;
  return v;
}

const Value* Value::find(const std::string& key) const {
  auto it = std::lower_bound(map.begin(), map.end(), key,
                             [](const auto& e, const std::string& k) { return e.first < k; });
  return it != map.end() && it->first == key ? &it->second : nullptr;
}

Value& Value::at_key(const std::string& key) {
  auto it = std::lower_bound(map.begin(), map.end(), key,
                             [](const auto& e, const std::string& k) { return e.first < k; });
  if (it == map.end() || it->first != key) it = map.emplace(it, key, Value{});
  return it->second;
}

std::int64_t Value::size() const {
  switch (kind) {
    case Kind::List:
      return static_cast<std::int64_t>(list.size());
    case Kind::Map:
      return static_cast<std::int64_t>(map.size());
    case Kind::String:
      return static_cast<std::int64_t>(text.size());
    case Kind::Point:
      return static_cast<std::int64_t>(point.size());
    default:
      return 0;
  }
}

bool operator==(const Value& a, const Value& b) {
  using K = Value::Kind;
  bool an = a.kind == K::Number || a.kind == K::Int, bn = b.kind == K::Number || b.kind == K::Int;
  if (an && bn) {
    if (a.kind == K::Int && b.kind == K::Int) return a.integer == b.integer;
    return a.as_double() == b.as_double();
  }
  if (a.kind != b.kind) return false;
  switch (a.kind) {
    case K::None:
      return true;
    case K::Bool:
      return a.integer == b.integer;
    case K::String:
      return a.text == b.text;
    case K::Point:
      return a.point.size() == b.point.size() && a.point == b.point;
    case K::List:
      return a.list == b.list;
    case K::Map:
      return a.map == b.map;
    default:
      return false;
  }
}

std::string to_string(const Value& v, int digits) {
  using K = Value::Kind;
  switch (v.kind) {
    case K::None:
      return "none";
    case K::Number:
      return fmt::format("{:.{}g}", v.number, digits);
    case K::Int:
      return fmt::format("{}", v.integer);
    case K::Bool:
      return v.integer ? "true" : "false";
    case K::String:
      return fmt::format("\"{}\"", v.text);
    case K::Point: {
      std::string s = "(";
      for (Eigen::Index i = 0; i < v.point.size(); ++i)
        s += fmt::format("{}{:.{}g}", i ? ", " : "", v.point[i], digits);
      return s + ")";
    }
    case K::List: {
      std::string s = "[";
      for (std::size_t i = 0; i < v.list.size(); ++i)
        s += (i ? ", " : "") + to_string(v.list[i], digits);
      return s + "]";
    }
    case K::Map: {
      std::string s = "{";
      for (std::size_t i = 0; i < v.map.size(); ++i)
        s += fmt::format("{}\"{}\": {}", i ? ", " : "", v.map[i].first,
                         to_string(v.map[i].second, digits));
      return s + "}";
    }
  }
  return "?";
}

namespace {
template <class T>
void put(std::string& out, const T& x) {
  char buf[sizeof(T)];
  std::memcpy(buf, &x, sizeof(T));
  out.append(buf, sizeof(T));
}
}  // namespace

void encode(const Value& v, std::string& out) {
  out.push_back(static_cast<char>(v.kind));
  using K = Value::Kind;
  switch (v.kind) {
    case K::None:
      break;
    case K::Number:
      put(out, v.number);
      break;
    case K::Int:
    case K::Bool:
      put(out, v.integer);
      break;
    case K::String:
      put(out, v.text.size());
      out += v.text;
      break;
    case K::Point:
      put(out, v.point.size());
      out.append(reinterpret_cast<const char*>(v.point.data()),
                 static_cast<std::size_t>(v.point.size()) * sizeof(double));
      break;
    case K::List:
      put(out, v.list.size());
      for (const Value& e : v.list) encode(e, out);
      break;
    case K::Map:
      put(out, v.map.size());
      for (const auto& [k, e] : v.map) {
        put(out, k.size());
        out += k;
        encode(e, out);
      }
      break;
  }
}

}  // namespace mpg::runtime
