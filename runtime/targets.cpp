// SPDX-License-Identifier: Apache-2.0
// Targets as a contract (runtime/): keyword look-ups for `mpgc run`'s usage check, and the
// static count of keyword terminals behind "5 screw targets given, the grammar hands over at
// most 4" in the exit-3 explanation.
#include "runtime/targets.hpp"

#include <fmt/format.h>
#include <algorithm>

namespace mpg::runtime {

namespace {

bool has_keyword(const SymbolInfo& info, const std::string& key) {
  if (!info.terminal || info.keywords_slot < 0) return false;
  const Value& kw = info.initial[static_cast<std::size_t>(info.keywords_slot)];
  return std::any_of(kw.list.begin(), kw.list.end(), [&](const Value& k) { return k.text == key; });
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

std::optional<std::int64_t> keyword_capacity(const Executable& exe, const std::string& key) {
  // Longest-path fixpoint: cap(terminal) = 1 if it has the keyword, cap(A) = max over A's
  // productions of the sum over their right-hand sides (-1: not yet productive). A value still
  // growing after one round per symbol lies on a repeating cycle: unbounded.
  constexpr std::int64_t kUnbounded = INT64_MAX / 4;
  std::size_t n = exe.symbols.size();
  std::vector<std::int64_t> cap(n, -1);
  for (std::size_t s = 0; s < n; ++s)
    if (exe.symbols[s].terminal) cap[s] = has_keyword(exe.symbols[s], key) ? 1 : 0;
  for (std::size_t round = 0; round <= n + 1; ++round) {
    bool changed = false;
    for (std::size_t s = 0; s < n; ++s) {
      if (exe.symbols[s].terminal) continue;
      std::int64_t best = cap[s];
      for (std::uint32_t cid : exe.symbols[s].productions) {
        const Code& c = exe.codes[cid];
        std::int64_t sum = 0;
        for (std::size_t i = 1; i < c.occurrences.size() && sum >= 0; ++i)
          sum = cap[c.occurrences[i]] < 0 ? -1 : std::min(kUnbounded, sum + cap[c.occurrences[i]]);
        best = std::max(best, sum);
      }
      if (best != cap[s]) {
        cap[s] = round > n ? kUnbounded : best;
        changed = true;
      }
    }
    if (!changed) break;
  }
  if (exe.start_symbol == ir::kNoSymbol) return std::nullopt;
  std::int64_t c = cap[exe.start_symbol];
  if (c >= kUnbounded) return std::nullopt;
  return std::max<std::int64_t>(c, 0);
}

void add_target_notes(const Executable& exe, const RunOptions& options, Explanation& why) {
  int i = exe.param_index("targets");
  if (i < 0 || static_cast<std::size_t>(i) >= options.params.size() || !options.params[i]) return;
  std::vector<std::string> notes;
  for (const auto& [key, points] : options.params[static_cast<std::size_t>(i)]->map) {
    auto cap = keyword_capacity(exe, key);
    auto given = static_cast<std::int64_t>(points.list.size());
    if (!cap || *cap >= given) continue;
    notes.push_back(
        fmt::format("{} '{}' target{} given, but the grammar hands over at most {} "
                    "(no sequence has more than {} terminal{} with keyword '{}')",
                    given, key, given == 1 ? "" : "s", *cap, *cap, *cap == 1 ? "" : "s", key));
  }
  why.notes.insert(why.notes.begin(), notes.begin(), notes.end());
}

}  // namespace mpg::runtime
