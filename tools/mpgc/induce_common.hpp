// SPDX-License-Identifier: Apache-2.0
// What `mpgc induce` and `mpgc report --induce` share (tools/, defined in cmd_induce.cpp): the
// ProMP library as the inducer's connectivity relation and the chosen grammar as a program.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "grammar/induce/induce.hpp"
#include "grammar/induce/induce_api.hpp"

namespace mpg::cli {

/// The library at `path` as the inducer's relation over `alphabet` (runtime/library_relation),
/// with a warning per terminal that the library lacks; nullopt after printing why not.
std::optional<induce::ConnectivityRelation> library_relation(
    std::string_view command, const std::string& path, const std::vector<std::string>& alphabet,
    const grammar::Corpus& corpus);

/// The `--keyword TERMINAL=KEY` flags as terminal -> keys; nullopt after printing why not (not
/// TERMINAL=KEY, a terminal not in `alphabet`, keywords without a library).
std::optional<std::map<std::string, std::vector<std::string>>> keyword_flags(
    std::string_view command, const std::vector<std::string>& flags,
    const std::vector<std::string>& alphabet, bool with_library);

/// An identifier from a file name that is not a keyword: "out/tic-tac.mpg" → "tic_tac",
/// "grammar.mpg" → "induced_grammar", "1x.mpg" → "induced_1x".
std::string grammar_name(const std::string& path);

/// The chosen grammar of `result` as a program written to `output`: readable names, the
/// re-estimated ρ and, with a library, `use sequencing`, the library's path relative to the
/// folder of `output`, and `keywords` (terminal -> keys); ρ printed with at most `digits`
/// significant digits (induce::rounded_log_probs).
std::string induced_program(const induce::InduceResult& result,
                            const std::vector<std::string>& alphabet, const std::string& output,
                            const std::string& library,
                            const std::map<std::string, std::vector<std::string>>& keywords,
                            int digits = induce::kDefaultDigits);

}  // namespace mpg::cli
