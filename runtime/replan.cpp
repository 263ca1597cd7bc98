// SPDX-License-Identifier: Apache-2.0
// Re-planning from a moving state (runtime/): reading --current and --done, and binding a run
// so that the derivation passes the executed primitives (skipped: no conditioning, no targets),
// continues the current one from its phase and plans the rest. The builtins (builtins.cpp) and
// the search (search.cpp) read the integer transition this binds; docs/runtime.md explains it.
#include "runtime/replan.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <charconv>
#include <cmath>

#include "runtime/params.hpp"
#include "runtime/targets.hpp"

namespace mpg::runtime {

namespace {

/// The symbol of terminal `name` bound to a library primitive, or an error naming `what`.
Expected<void> check_primitive(std::string_view name, const Executable& exe,
                               const std::string& what) {
  for (const SymbolInfo& info : exe.symbols)
    if (info.terminal && info.name == name) {
      if (!info.primitive)
        return make_error(fmt::format("{}: terminal '{}' has no library primitive", what, name));
      return {};
    }
  return make_error(fmt::format("{}: '{}' is not a terminal of the grammar", what, name));
}

bool named_has_keyword(const Executable& exe, const std::string& name, const std::string& key) {
  for (const SymbolInfo& info : exe.symbols) {
    if (!info.terminal || info.name != name || info.keywords_slot < 0) continue;
    const Value& kw = info.initial[static_cast<std::size_t>(info.keywords_slot)];
    return key.empty() ? !kw.list.empty()
                       : std::any_of(kw.list.begin(), kw.list.end(),
                                     [&](const Value& k) { return k.text == key; });
  }
  return false;
}

/// The number of keywords of terminal `name`.
std::int64_t named_keyword_count(const Executable& exe, const std::string& name) {
  for (const SymbolInfo& info : exe.symbols)
    if (info.terminal && info.name == name && info.keywords_slot >= 0)
      return info.initial[static_cast<std::size_t>(info.keywords_slot)].size();
  return 0;
}

}  // namespace

Expected<CurrentPrimitive> parse_current(std::string_view text, const Executable& exe) {
  CurrentPrimitive c;
  const auto at = text.find('@');
  c.name = std::string(text.substr(0, at));
  if (auto ok = check_primitive(c.name, exe, fmt::format("--current {}", text)); !ok)
    return make_error(ok.error());
  if (at == std::string_view::npos) return c;
  const std::string_view phase = text.substr(at + 1);
  auto [end, ec] = std::from_chars(phase.data(), phase.data() + phase.size(), c.phase);
  if (ec != std::errc() || end != phase.data() + phase.size() || !std::isfinite(c.phase))
    return make_error(fmt::format("--current {}: the phase '{}' is not a number", text, phase));
  if (c.phase < 0.0 || c.phase >= 1.0)
    return make_error(fmt::format("--current {}: the phase {} is outside [0, 1)", text, c.phase));
  return c;
}

Expected<void> check_done(const std::vector<std::string>& names, const Executable& exe) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (auto ok = check_primitive(names[i], exe, fmt::format("--done, primitive {}", i + 1)); !ok)
      return ok;
  return {};
}

Expected<std::vector<std::string>> parse_done(std::string_view text, const Executable& exe) {
  std::vector<std::string> names;
  std::size_t b = 0;
  while (b <= text.size()) {
    std::size_t e = std::min(text.find(',', b), text.size());
    std::string_view name = text.substr(b, e - b);
    while (!name.empty() && name.front() == ' ') name.remove_prefix(1);
    while (!name.empty() && name.back() == ' ') name.remove_suffix(1);
    if (name.empty())
      return make_error(fmt::format("--done {}: primitive {} is empty", text, names.size() + 1));
    names.emplace_back(name);
    b = e + 1;
  }
  if (auto ok = check_done(names, exe); !ok) return make_error(ok.error());
  return names;
}

Expected<void> apply_replan(const ReplanInput& in, const Executable& exe, RunSettings& settings) {
  for (const auto& [v, what] : {std::pair{&in.velocity, "--start-velocity"},
                                std::pair{&in.acceleration, "--start-acceleration"}}) {
    if (v->size() == 0) continue;
    if (v->size() != exe.n_dofs)
      return make_error(fmt::format("{}: expected {} values (the library's DOFs: {}), got {}", what,
                                    exe.n_dofs, fmt::join(exe.dof_names, ", "), v->size()));
    if (!v->allFinite()) return make_error(fmt::format("{}: the values must be finite", what));
  }
  settings.start_velocity = in.velocity;
  settings.start_acceleration = in.acceleration;
  settings.current.clear();
  settings.current_phase = 0.0;
  if (!in.current.empty()) {
    auto c = parse_current(in.current, exe);
    if (!c) return make_error(c.error());
    settings.current = c->name;
    settings.current_phase = c->phase;
  } else if (!in.done.empty()) {
    return make_error("--done needs --current: the primitive the robot is running");
  }
  if (auto ok = check_done(in.done, exe); !ok) return ok;
  settings.done = in.done;
  return {};
}

Expected<void> apply_replan(const ReplanText& text, const Executable& exe, RunSettings& settings) {
  ReplanInput in;
  in.current = text.current;
  try {
    if (!text.velocity.empty()) in.velocity = parse_point(text.velocity, "--start-velocity", exe);
    if (!text.acceleration.empty())
      in.acceleration = parse_point(text.acceleration, "--start-acceleration", exe);
  } catch (const ParamError& e) {
    return make_error(e.message);
  }
  if (!text.done.empty()) {
    auto done = parse_done(text.done, exe);
    if (!done) return make_error(done.error());
    in.done = std::move(*done);
  }
  return apply_replan(in, exe, settings);
}

bool prepare_replan(const Executable& exe, RunOptions& options, std::string& error) {
  PrompSettings& s = options.promp;
  if (s.current.empty()) {
    if (!s.done.empty()) {
      error = "--done needs --current: the primitive the robot is running";
      return false;
    }
    return true;
  }
  const int i = exe.param_index("initial");
  if (i < 0 || !exe.library) {
    error =
        "re-planning (--current) needs a ProMP library and the sequencing scheme's start "
        "parameter 'initial' (use sequencing)";
    return false;
  }
  if (auto ok = check_primitive(s.current, exe, "--current"); !ok) {
    error = ok.error();
    return false;
  }
  if (auto ok = check_done(s.done, exe); !ok) {
    error = ok.error();
    return false;
  }
  if (!(s.current_phase >= 0.0 && s.current_phase < 1.0)) {
    error = fmt::format("--current {}@{}: the phase is outside [0, 1)", s.current, s.current_phase);
    return false;
  }
  const auto at = static_cast<std::size_t>(i);
  options.params.resize(exe.param_names.size());
  const std::optional<Value>& q = options.params[at] ? options.params[at] : exe.param_defaults[at];
  if (!q || q->kind != Value::Kind::Point || q->point.size() != exe.n_dofs) {
    error = "re-planning (--current) needs the robot's position: give --start q1,…,qD";
    return false;
  }
  s.replan_position = q->point;
  options.params[at] = Value::make_int(0);
  // The executed primitives assert that their keys are targets: give every keyword a list.
  const int t = exe.param_index("targets");
  if (t >= 0) {
    const auto ti = static_cast<std::size_t>(t);
    Value targets = options.params[ti]       ? *options.params[ti]
                    : exe.param_defaults[ti] ? *exe.param_defaults[ti]
                                             : Value::make_map();
    for (const std::string& key : all_keywords(exe)) {
      Value& l = targets.at_key(key);
      if (l.kind == Value::Kind::None) l = Value::make_list();
    }
    options.params[ti] = std::move(targets);
  }
  return true;
}

std::vector<std::vector<std::int64_t>> done_keyword_counts(const Executable& exe,
                                                           const std::vector<std::string>& done) {
  const TargetBounds& tb = exe.target_bounds;
  std::vector<std::vector<std::int64_t>> out(tb.min.size(),
                                             std::vector<std::int64_t>(done.size() + 1, 0));
  for (std::size_t q = 0; q < tb.min.size(); ++q)
    for (std::size_t k = done.size(); k-- > 0;)
      out[q][k] = out[q][k + 1] + (q < tb.keys.size()
                                       ? (named_has_keyword(exe, done[k], tb.keys[q]) ? 1 : 0)
                                       : named_keyword_count(exe, done[k]));
  return out;
}

bool replan_placed(const TreeNode& tree) {
  const std::vector<const TreeNode*> seq = leaves(tree);
  return std::any_of(seq.begin(), seq.end(), [](const TreeNode* l) {
    return l->terminal.started && l->terminal.skipped < 0;
  });
}

}  // namespace mpg::runtime
