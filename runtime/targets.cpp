// SPDX-License-Identifier: Apache-2.0
// Targets as a contract (runtime/): keyword look-ups for `mpgc run`'s usage check, and the
// static count of keyword terminals behind "5 screw targets given, the grammar hands over at
// most 4" in the exit-3 explanation.
#include "runtime/targets.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <string_view>

namespace mpg::runtime {

namespace {

bool has_keyword(const SymbolInfo& info, const std::string& key) {
  if (!info.terminal || info.keywords_slot < 0) return false;
  const Value& kw = info.initial[static_cast<std::size_t>(info.keywords_slot)];
  return std::any_of(kw.list.begin(), kw.list.end(), [&](const Value& k) { return k.text == key; });
}

/// The number of keywords of a terminal.
std::int64_t keyword_count(const SymbolInfo& info) {
  if (!info.terminal || info.keywords_slot < 0) return 0;
  return info.initial[static_cast<std::size_t>(info.keywords_slot)].size();
}

}  // namespace

std::vector<std::string> all_keywords(const Executable& exe) {
  std::vector<std::string> out;
  for (const SymbolInfo& info : exe.symbols)
    if (info.terminal && info.keywords_slot >= 0)
      for (const Value& k : info.initial[static_cast<std::size_t>(info.keywords_slot)].list)
        out.push_back(k.text);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::string> unknown_target_keys(const Executable& exe, const Value& targets) {
  std::vector<std::string> out;
  for (const auto& entry : targets.map)
    if (std::none_of(exe.symbols.begin(), exe.symbols.end(),
                     [&](const SymbolInfo& s) { return has_keyword(s, entry.first); }))
      out.push_back(entry.first);
  return out;
}

std::optional<UnknownTargetKey> first_unknown_target_key(const Executable& exe,
                                                         const Value& targets) {
  std::vector<std::string> unknown = unknown_target_keys(exe, targets);
  if (unknown.empty()) return std::nullopt;
  std::vector<std::string> known = all_keywords(exe);
  return UnknownTargetKey{
      unknown[0],
      fmt::format("no terminal has keyword '{}', so no sequence can traverse it ({})", unknown[0],
                  known.empty() ? std::string("no terminal has keywords")
                                : fmt::format("keywords: '{}'", fmt::join(known, "', '")))};
}

namespace {

/// Per symbol, the fewest (`most` false) or the most terminals with keyword `key` in one
/// derivation (an empty `key`: the keywords of all its terminals, counted with repetition):
/// cap(terminal) = 1 if it has the keyword (its number of keywords), cap(A) = min or max over A's
/// productions of the sum over their right-hand sides (-1: not yet productive). For the most, a
/// value still growing after one round per symbol lies on a repeating cycle: kUnbounded.
std::vector<std::int64_t> keyword_counts(const Executable& exe, const std::string& key, bool most) {
  constexpr std::int64_t kUnbounded = TargetBounds::kUnbounded;
  std::size_t n = exe.symbols.size();
  std::vector<std::int64_t> cap(n, -1);
  for (std::size_t s = 0; s < n; ++s)
    if (exe.symbols[s].terminal)
      cap[s] = key.empty()                        ? keyword_count(exe.symbols[s])
               : has_keyword(exe.symbols[s], key) ? 1
                                                  : 0;
  for (std::size_t round = 0; round <= n + 1; ++round) {
    bool changed = false;
    for (std::size_t s = 0; s < n; ++s) {
      if (exe.symbols[s].terminal) continue;
      std::int64_t best = most ? cap[s] : -1;
      for (std::uint32_t cid : exe.symbols[s].productions) {
        const Code& c = exe.codes[cid];
        std::int64_t sum = 0;
        for (std::size_t i = 1; i < c.occurrences.size() && sum >= 0; ++i)
          sum = cap[c.occurrences[i]] < 0 ? -1 : std::min(kUnbounded, sum + cap[c.occurrences[i]]);
        if (sum >= 0) best = most || best < 0 ? std::max(best, sum) : std::min(best, sum);
      }
      if (best != cap[s]) {
        cap[s] = most && round > n ? kUnbounded : best;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return cap;
}

}  // namespace

std::optional<std::int64_t> keyword_capacity(const Executable& exe, const std::string& key) {
  if (exe.start_symbol == ir::kNoSymbol) return std::nullopt;
  std::int64_t c = keyword_counts(exe, key, true)[exe.start_symbol];
  if (c >= TargetBounds::kUnbounded) return std::nullopt;
  return std::max<std::int64_t>(c, 0);
}

namespace {

/// True when expression node `id` calls the builtin `name` somewhere.
bool calls(const Executable& exe, std::uint32_t id, std::string_view name) {
  std::vector<std::uint32_t> work{id};
  while (!work.empty()) {
    const Node& n = exe.nodes[work.back()];
    work.pop_back();
    if (n.op == Op::Call && exe.builtins[n.a].name == name) return true;
    work.insert(work.end(), n.args.begin(), n.args.end());
  }
  return false;
}

/// True when the start block asserts `empty_all(…)`: every target must be traversed.
bool start_requires_all_targets(const Executable& exe) {
  const Code& start = exe.codes[exe.start_code];
  return std::any_of(start.top.begin(), start.top.end(), [&](std::uint32_t i) {
    const Instr& in = exe.instrs[i];
    return in.op == InstrOp::Assert && calls(exe, in.value, "empty_all");
  });
}

}  // namespace

void compute_target_bounds(Executable& exe) {
  TargetBounds& tb = exe.target_bounds;
  const auto& modules = exe.program->modules;
  if (exe.start_symbol == ir::kNoSymbol ||
      std::find(modules.begin(), modules.end(), "sequencing") == modules.end() ||
      !start_requires_all_targets(exe))
    return;
  tb.keys = all_keywords(exe);
  std::vector<std::string> counted = tb.keys;
  counted.emplace_back();  // the total over all keys
  for (const std::string& key : counted) {
    tb.min.push_back(keyword_counts(exe, key, false));
    tb.max.push_back(keyword_counts(exe, key, true));
    auto& rmin = tb.rest_min.emplace_back(exe.codes.size());
    auto& rmax = tb.rest_max.emplace_back(exe.codes.size());
    for (std::size_t cid = 0; cid < exe.codes.size(); ++cid) {
      const Code& c = exe.codes[cid];
      rmin[cid].assign(c.top.size() + 1, 0);
      rmax[cid].assign(c.top.size() + 1, 0);
      for (std::size_t i = c.top.size(); i-- > 0;) {
        rmin[cid][i] = rmin[cid][i + 1];
        rmax[cid][i] = rmax[cid][i + 1];
        const Instr& in = exe.instrs[c.top[i]];
        if (in.op != InstrOp::Eval) continue;
        ir::SymbolId s = c.occurrences[in.index];
        rmin[cid][i] += std::max<std::int64_t>(tb.min.back()[s], 0);
        rmax[cid][i] = std::min(TargetBounds::kUnbounded, rmax[cid][i] + tb.max.back()[s]);
      }
    }
  }
}

std::vector<std::string> target_count_conflicts(const Executable& exe, const RunOptions& options) {
  const int i = exe.param_index("targets");
  if (i < 0 || exe.start_symbol == ir::kNoSymbol) return {};
  const auto at = static_cast<std::size_t>(i);
  // The targets given, else the parameter's default.
  const std::optional<Value>& given_targets = at < options.params.size() && options.params[at]
                                                  ? options.params[at]
                                                  : exe.param_defaults[at];
  if (!given_targets || given_targets->kind != Value::Kind::Map) return {};
  const Value& targets = *given_targets;
  std::vector<std::string> notes;
  std::int64_t total = 0;
  // Re-planning: the executed primitives are in every sequence and take no target.
  auto executed = [&](const std::string& key) {
    std::int64_t n = 0;
    for (const std::string& name : options.promp.done)
      for (const SymbolInfo& info : exe.symbols)
        if (info.terminal && info.name == name)
          n += key.empty() ? keyword_count(info) : (has_keyword(info, key) ? 1 : 0);
    return n;
  };
  // Every keyword of the terminals, given or not (a key not given has 0 targets).
  for (const std::string& key : all_keywords(exe)) {
    auto it = std::find_if(targets.map.begin(), targets.map.end(),
                           [&](const auto& entry) { return entry.first == key; });
    const auto given = it == targets.map.end() ? std::int64_t{0}
                                               : static_cast<std::int64_t>(it->second.list.size());
    total += given;
    const std::int64_t skipped = executed(key);
    const std::int64_t least = keyword_counts(exe, key, false)[exe.start_symbol] - skipped;
    if (given == 0 && least > 0)
      notes.push_back(
          fmt::format("no '{}' target given, but every sequence of the grammar has at "
                      "least {} terminal{} with keyword '{}', each of which takes one",
                      key, least, least == 1 ? "" : "s", key));
    else if (least > given)
      notes.push_back(
          fmt::format("{} '{}' target{} given, but every sequence of the grammar hands "
                      "over at least {} (it has at least {} terminal{} with keyword "
                      "'{}')",
                      given, key, given == 1 ? "" : "s", least, least, least == 1 ? "" : "s", key));
    auto cap = keyword_capacity(exe, key);
    if (cap) *cap -= skipped;
    if (!cap || *cap >= given) continue;
    notes.push_back(
        fmt::format("{} '{}' target{} given, but the grammar hands over at most {} "
                    "(no sequence has more than {} terminal{} with keyword '{}')",
                    given, key, given == 1 ? "" : "s", *cap, *cap, *cap == 1 ? "" : "s", key));
  }
  // Each terminal with keywords takes one target of each of its keys.
  const std::int64_t least = keyword_counts(exe, "", false)[exe.start_symbol] - executed("");
  if (notes.empty() && least > total)
    notes.push_back(
        fmt::format("{} target{} given, but every sequence of the grammar has at least "
                    "{} terminals with keywords, each of which takes one",
                    total, total == 1 ? "" : "s", least));
  return notes;
}

void add_target_notes(const Executable& exe, const RunOptions& options, Explanation& why) {
  std::vector<std::string> notes = target_count_conflicts(exe, options);
  why.notes.insert(why.notes.begin(), notes.begin(), notes.end());
}

}  // namespace mpg::runtime
