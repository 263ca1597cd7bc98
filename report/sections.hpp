// SPDX-License-Identifier: Apache-2.0
// The sections of the HTML report other than the grammar and the run (report/, internal to
// report/html*.cpp): the library, the demonstrations and the induction, each as one <details>.
#pragma once

#include <map>
#include <string>

#include "report/html.hpp"
#include "report/html_parts.hpp"

namespace mpg::report::html {

/// Fig. 5/10, ψ^vel (Eq. 7-8), the categories' thresholds and, with demonstrations, the
/// overlap heat map of Fig. 6 with ε_overlap; false and `error` set when the connectivity
/// cannot be computed from the demonstrations.
bool library_section(const LibraryPart& part, std::string& out, std::string& error);

/// Counts, lengths, the distinct demonstrations with their counts and ln p(d|G), the failed
/// parses at their position and the Viterbi tree of the chosen one (its non-terminals added to
/// `links`); the counts and ln p(D|G) added to `summary`. False and `error` set when the chosen
/// demonstration is not in the language or its tree cannot be drawn.
bool demos_section(const DemosPart& part, std::map<std::string, std::string>& links,
                   Summary& summary, std::string& out, std::string& error);

/// The posterior trace (Fig. 8/11), the chosen grammar, ln p(D|G) and ln p(G) under every prior.
std::string induction_section(const InductionPart& part);

}  // namespace mpg::report::html
