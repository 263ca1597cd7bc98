// SPDX-License-Identifier: Apache-2.0
// Start parameters from outside (runtime/): points and scalars as the command line writes them,
// lists and maps as JSON, every value checked against its parameter's declared type. Shared by
// `mpgc run` (tools/mpgc/cmd_run.cpp) and Python's Program.run (python/src/run.cpp).
#include "runtime/params.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "runtime/promp/library.hpp"
#include "runtime/promp/promp.hpp"
#include "runtime/targets.hpp"

namespace mpg::runtime {

namespace {

using Json = nlohmann::json;

// A type's name with its indefinite article: "an int", "a number", "a list<int>".
std::string with_article(const std::string& name) {
  const bool vowel = !name.empty() && std::string_view("aeiou").find(name[0]) != std::string::npos;
  return (vowel ? "an " : "a ") + name;
}

ParamInput from_json(const Json& j) {
  ParamInput in;
  using K = ParamInput::Kind;
  if (j.is_boolean()) {
    in.kind = K::Bool;
    in.boolean = j.get<bool>();
  } else if (j.is_number_integer() &&
             !(j.is_number_unsigned() && j.get<std::uint64_t>() > INT64_MAX)) {
    in.kind = K::Int;
    in.integer = j.get<std::int64_t>();
  } else if (j.is_number()) {  // a fraction, or beyond an int: "not an int" where one is expected
    in.kind = K::Number;
    in.number = j.get<double>();
  } else if (j.is_string()) {
    in.kind = K::String;
    in.text = j.get<std::string>();
  } else if (j.is_array()) {
    in.kind = K::List;
    for (const Json& e : j) in.list.push_back(from_json(e));
  } else if (j.is_object()) {
    in.kind = K::Map;
    for (const auto& [k, v] : j.items()) {
      in.keys.push_back(k);
      in.list.push_back(from_json(v));
    }
  }
  return in;
}

/// The 1-based column of byte `offset` of a one-line text, counting UTF-8 characters.
std::size_t column_of(std::string_view text, std::size_t offset) {
  std::size_t column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i)
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) ++column;
  return column;
}

Value point_value(const ParamInput& in, const Executable& exe, const std::string& what) {
  if (in.kind == ParamInput::Kind::String)  // a primitive's name, or numbers as text
    return Value::make_point(parse_point(in.text, what, exe));
  if (in.kind != ParamInput::Kind::List)
    throw ParamError{what + ": expected a 1-D array of numbers"};
  Eigen::VectorXd p(static_cast<Eigen::Index>(in.list.size()));
  for (std::size_t k = 0; k < in.list.size(); ++k) {
    const ParamInput& e = in.list[k];
    if (e.kind != ParamInput::Kind::Int && e.kind != ParamInput::Kind::Number)
      throw ParamError{what + ": expected a 1-D array of numbers"};
    p[static_cast<Eigen::Index>(k)] =
        e.kind == ParamInput::Kind::Int ? static_cast<double>(e.integer) : e.number;
  }
  if (exe.library && p.size() != exe.n_dofs)
    throw ParamError{what + ": expected " + std::to_string(exe.n_dofs) +
                     " values (the library's DOFs), got " + std::to_string(p.size())};
  return Value::make_point(std::move(p));
}

}  // namespace

Eigen::VectorXd parse_point(const std::string& text, const std::string& what,
                            const Executable& exe) {
  std::string t = text;
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.pop_back();
  if (!t.empty() && (std::isalpha(static_cast<unsigned char>(t[0])) || t[0] == '_')) {
    std::string name = t, phase = "1";
    if (auto at = t.find('@'); at != std::string::npos) {
      name = t.substr(0, at);
      phase = t.substr(at + 1);
    }
    const promp::ProMP* p = exe.library ? exe.library->find(name) : nullptr;
    if (!p)
      throw ParamError{
          fmt::format("{}: '{}' is neither numbers nor a library primitive", what, name)};
    double z = 0;
    try {
      z = std::stod(phase);
    } catch (...) {
      throw ParamError{fmt::format("{}: bad phase '{}'", what, phase)};
    }
    if (!(z >= 0 && z <= 1))
      throw ParamError{fmt::format("{}: phase {} outside [0, 1]", what, phase)};
    return promp::position_distribution(*p, z).mean;
  }
  std::vector<double> xs;
  std::size_t i = 0;
  while (i < t.size()) {
    while (i < t.size() && (t[i] == ',' || std::isspace(static_cast<unsigned char>(t[i])))) ++i;
    if (i >= t.size()) break;
    std::size_t end = i;
    while (end < t.size() && t[end] != ',' && !std::isspace(static_cast<unsigned char>(t[end])))
      ++end;
    std::string element = t.substr(i, end - i);
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(element, &used);
    } catch (...) {
      used = 0;
    }
    if (used != element.size() || !std::isfinite(x))
      throw ParamError{fmt::format("{}: element {} '{}' is not a number (in '{}')", what,
                                   xs.size() + 1, element, text)};
    xs.push_back(x);
    i = end;
  }
  if (exe.library && static_cast<int>(xs.size()) != exe.n_dofs)
    throw ParamError{fmt::format("{}: expected {} values (the library's DOFs: {}), got {}", what,
                                 exe.n_dofs, fmt::join(exe.dof_names, ", "), xs.size())};
  Eigen::VectorXd p(static_cast<Eigen::Index>(xs.size()));
  for (std::size_t k = 0; k < xs.size(); ++k) p[static_cast<Eigen::Index>(k)] = xs[k];
  return p;
}

ParamInput parse_json(std::string_view text, const std::string& what) {
  try {
    return from_json(Json::parse(text));
  } catch (const Json::parse_error& e) {
    std::size_t at = e.byte == 0 ? 0 : e.byte - 1;
    throw ParamError{fmt::format("{}: invalid JSON at column {} of '{}': {}", what,
                                 column_of(text, at), text, promp::json_error_reason(e))};
  } catch (const Json::exception& e) {  // e.g. out_of_range.406: a number no double holds
    throw ParamError{
        fmt::format("{}: invalid JSON '{}': {}", what, text, promp::json_error_reason(e))};
  }
}

Value param_value(const ParamInput& in, ir::TypeId type, const Executable& exe,
                  const std::string& what) {
  const ir::TypeTable& types = exe.program->types;
  using K = ParamInput::Kind;
  auto mismatch = [&] { return ParamError{what + ": not " + with_article(types.name(type))}; };
  switch (types.kind(type)) {
    case ir::TypeKind::Int:
      if (in.kind != K::Int) throw mismatch();
      return Value::make_int(in.integer);
    case ir::TypeKind::Number:
      if (in.kind != K::Int && in.kind != K::Number) throw mismatch();
      return Value::make_number(in.kind == K::Int ? static_cast<double>(in.integer) : in.number);
    case ir::TypeKind::Bool:
      if (in.kind != K::Bool) throw mismatch();
      return Value::make_bool(in.boolean);
    case ir::TypeKind::String:
      if (in.kind != K::String) throw mismatch();
      return Value::make_string(in.text);
    case ir::TypeKind::Point:
      return point_value(in, exe, what);
    case ir::TypeKind::List: {
      if (in.kind != K::List) throw mismatch();
      Value l = Value::make_list();
      for (std::size_t k = 0; k < in.list.size(); ++k)
        l.list.push_back(
            param_value(in.list[k], types.elem(type), exe, fmt::format("{}[{}]", what, k)));
      return l;
    }
    case ir::TypeKind::Map: {
      if (in.kind != K::Map) throw mismatch();
      Value m = Value::make_map();
      for (std::size_t k = 0; k < in.keys.size(); ++k)
        m.at_key(in.keys[k]) =
            param_value(in.list[k], types.elem(type), exe, fmt::format("{}[{}]", what, in.keys[k]));
      return m;
    }
    default:
      break;
  }
  throw ParamError{what + ": parameters of type " + types.name(type) + " cannot be given"};
}

Value parse_param(const std::string& text, ir::TypeId type, const std::string& name,
                  const Executable& exe) {
  const ir::TypeTable& types = exe.program->types;
  std::string what = "--param " + name;
  try {
    switch (types.kind(type)) {
      case ir::TypeKind::Int: {
        std::size_t used = 0;
        long long v = std::stoll(text, &used);
        if (used != text.size()) break;
        return Value::make_int(v);
      }
      case ir::TypeKind::Number: {
        std::size_t used = 0;
        double v = std::stod(text, &used);
        if (used != text.size()) break;
        return Value::make_number(v);
      }
      case ir::TypeKind::Bool:
        if (text == "true" || text == "false") return Value::make_bool(text == "true");
        break;
      case ir::TypeKind::String:
        return Value::make_string(text);
      case ir::TypeKind::Point:
        return Value::make_point(parse_point(text, what, exe));
      case ir::TypeKind::List:
      case ir::TypeKind::Map:
        return param_value(parse_json(text, what), type, exe, what);
      default:
        throw ParamError{
            fmt::format("{}: parameters of type {} cannot be given on the command line", what,
                        types.name(type))};
    }
  } catch (const std::logic_error&) {
  }
  throw ParamError{fmt::format("{}: '{}' is not {}", what, text, with_article(types.name(type)))};
}

std::size_t param_slot(const Executable& exe, std::string_view name) {
  int i = exe.param_index(name);
  if (i < 0)
    throw ParamError{fmt::format("the start symbol has no parameter '{}' (it has: {})", name,
                                 fmt::join(exe.param_names, ", "))};
  return static_cast<std::size_t>(i);
}

std::optional<std::size_t> missing_param(const Executable& exe,
                                         const std::vector<std::optional<Value>>& params) {
  for (std::size_t i = 0; i < params.size(); ++i)
    if (!params[i] && !exe.param_defaults[i]) return i;
  return std::nullopt;
}

namespace {

/// How StartInputs' surface spells each input in an error.
struct InputNames {
  InputSurface surface;

  [[nodiscard]] bool cli() const { return surface == InputSurface::CommandLine; }
  [[nodiscard]] std::string start() const { return cli() ? "--start" : "start"; }
  [[nodiscard]] std::string targets() const { return cli() ? "--target" : "targets"; }
  [[nodiscard]] std::string viapoints() const { return cli() ? "--viapoint" : "viapoints"; }
  [[nodiscard]] std::string target(const std::string& key) const {
    return cli() ? "--target " + key : "targets['" + key + "']";
  }
  [[nodiscard]] std::string param(const std::string& name) const {
    return cli() ? "--param " + name : "params['" + name + "']";
  }
  /// What to give for parameter `name` that has no default.
  [[nodiscard]] std::string missing(const std::string& name) const {
    if (name == "initial")
      return cli() ? "no start state: give --start q1,…,qD (or PRIMITIVE[@PHASE], a primitive's "
                     "mean) or --start-file FILE"
                   : "no start state: give start=[q1, …, qD] (or 'PRIMITIVE[@PHASE]', a "
                     "primitive's mean)";
    return cli() ? fmt::format("the start parameter '{}' has no default: give --param {}=…", name,
                               name)
                 : fmt::format("the start parameter '{}' has no default: give params={{'{}': …}}",
                               name, name);
  }
};

/// The slot of `name`, which `what` (a flag or keyword) needs.
std::size_t needed_slot(const Executable& exe, const char* name, const std::string& what) {
  const int i = exe.param_index(name);
  if (i < 0)
    throw ParamError{fmt::format("{} needs a start parameter '{}' (use sequencing)", what, name)};
  return static_cast<std::size_t>(i);
}

/// Whether a target entry is one point rather than a list of them: a name, or numbers.
bool one_point(const ParamInput& in) {
  using K = ParamInput::Kind;
  if (in.kind != K::List) return true;
  return !in.list.empty() && std::all_of(in.list.begin(), in.list.end(), [](const ParamInput& e) {
    return e.kind == K::Int || e.kind == K::Number;
  });
}

/// Appends `given` to `list`: one point, or each point of a list of them.
void append_points(Value& list, const ParamInput& given, const Executable& exe,
                   const std::string& what) {
  if (one_point(given)) {
    list.list.push_back(point_value(given, exe, what));
    return;
  }
  for (std::size_t k = 0; k < given.list.size(); ++k)
    list.list.push_back(point_value(given.list[k], exe, fmt::format("{}[{}]", what, k)));
}

Value bind_targets(const Executable& exe, const StartInputs& in, const InputNames& names) {
  Value m = Value::make_map();
  for (const auto& [key, given] : in.targets) {
    Value& list = m.at_key(key);
    list.kind = Value::Kind::List;
    append_points(list, given, exe, names.target(key));
  }
  if (auto unknown = first_unknown_target_key(exe, m))
    throw ParamError{names.cli() ? fmt::format("--target {}=…: {}", unknown->key, unknown->reason)
                                 : fmt::format("targets['{}']: {}", unknown->key, unknown->reason)};
  return m;
}

}  // namespace

std::vector<std::optional<Value>> bind_start(const Executable& exe, const StartInputs& in) {
  const InputNames names{in.surface};
  std::vector<std::optional<Value>> params(exe.param_names.size());
  if (in.start) {
    const std::size_t i = needed_slot(exe, "initial", names.start());
    params[i] = point_value(*in.start, exe, names.start());
  }
  if (!in.targets.empty())
    params[needed_slot(exe, "targets", names.targets())] = bind_targets(exe, in, names);
  if (!in.viapoints.empty()) {
    const std::size_t i = needed_slot(exe, "viapoints", names.viapoints());
    Value l = Value::make_list();
    for (const ParamInput& given : in.viapoints) append_points(l, given, exe, names.viapoints());
    params[i] = std::move(l);
  }
  for (const auto& [name, given] : in.params) {
    std::size_t i = 0;
    try {
      i = param_slot(exe, name);
    } catch (const ParamError& e) {
      throw ParamError{names.cli() ? fmt::format("--param {}={}: {}", name, given.text, e.message)
                                   : e.message};
    }
    params[i] = names.cli() ? parse_param(given.text, exe.param_types[i], name, exe)
                            : param_value(given, exe.param_types[i], exe, names.param(name));
  }
  if (auto i = missing_param(exe, params)) throw ParamError{names.missing(exe.param_names[*i])};
  return params;
}

}  // namespace mpg::runtime
