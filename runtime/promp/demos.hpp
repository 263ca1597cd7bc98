// Demonstration files (runtime/promp/): one demonstration per line, terminal names separated by
// whitespace, '#' starts a comment. Used for the connectivity threshold (Sec. 6) and by mpgc.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "runtime/promp/expected.hpp"

namespace mpg::promp {

/// One terminal occurrence with its 1-based position in the file.
struct DemoToken {
  std::string name;
  int line = 1;
  int column = 1;
};

/// One demonstration: a sequence of terminals.
using DemoSequence = std::vector<DemoToken>;

/// Splits a demonstration file into sequences (blank and comment-only lines are skipped).
std::vector<DemoSequence> parse_demos(std::string_view text);

/// Maps every terminal to its index in `names`; an unknown one is an Error
/// "FILE:LINE:COL: unknown primitive 'x' in demonstration N".
Expected<std::vector<std::vector<int>>> resolve_demos(const std::vector<DemoSequence>& demos,
                                                      const std::vector<std::string>& names,
                                                      std::string_view filename);

}  // namespace mpg::promp
