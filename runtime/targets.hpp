// SPDX-License-Identifier: Apache-2.0
// Targets as a contract (runtime/): which target keys the terminals have as keywords, and how
// many targets of a key any sequence of the grammar can hand over at most.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "runtime/runtime.hpp"

namespace mpg::runtime {

/// The keys of `targets` (a map of point lists) that no terminal has as a keyword: no sequence
/// can traverse them, whatever the seed.
std::vector<std::string> unknown_target_keys(const Executable& exe, const Value& targets);

/// The first key of `targets` that no terminal has as a keyword, with why that is an error in
/// one line ("no terminal has keyword 'K', so no sequence can traverse it (keywords: …)"), for
/// `mpgc run --target` (exit 2) and Python's run (ValueError); nullopt when every key is known.
struct UnknownTargetKey {
  std::string key;
  std::string reason;
};
std::optional<UnknownTargetKey> first_unknown_target_key(const Executable& exe,
                                                         const Value& targets);

/// Every keyword of the terminals, sorted and without duplicates.
std::vector<std::string> all_keywords(const Executable& exe);

/// The most terminals with keyword `key` in one sequence of the start symbol; nullopt when it
/// is unbounded (a recursive rule repeats them).
std::optional<std::int64_t> keyword_capacity(const Executable& exe, const std::string& key);

/// Fills exe.target_bounds when the program makes targets a contract: it uses `sequencing`
/// (every terminal with a keyword traverses one target of that key, or fails) and its start
/// block asserts `empty_all` (every target is traversed).
void compute_target_bounds(Executable& exe);

/// One line per way the targets of `options` cannot be met by their counts alone: a keyword
/// whose targets are fewer than every sequence's terminals with it (none given included), or
/// more than any sequence has; else, all targets together fewer than every sequence's keyword
/// terminals. Empty when the counts leave the search something to try.
std::vector<std::string> target_count_conflicts(const Executable& exe, const RunOptions& options);

/// Adds to `why` the target_count_conflicts lines, first.
void add_target_notes(const Executable& exe, const RunOptions& options, Explanation& why);

}  // namespace mpg::runtime
