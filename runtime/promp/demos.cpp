// Demonstration files (runtime/promp/): tokenising and resolving terminal names.
#include "runtime/promp/demos.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace mpg::promp {

std::vector<DemoSequence> parse_demos(std::string_view text) {
  std::vector<DemoSequence> out;
  int line = 1;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view row = text.substr(pos, end - pos);
    if (auto hash = row.find('#'); hash != std::string_view::npos) row = row.substr(0, hash);
    DemoSequence seq;
    size_t i = 0;
    auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
    while (i < row.size()) {
      while (i < row.size() && space(row[i])) ++i;
      const size_t start = i;
      while (i < row.size() && !space(row[i])) ++i;
      if (i > start) {
        seq.push_back(DemoToken{std::string(row.substr(start, i - start)), line,
                                static_cast<int>(start) + 1});
      }
    }
    if (!seq.empty()) out.push_back(std::move(seq));
    if (end == text.size()) break;
    pos = end + 1;
    ++line;
  }
  return out;
}

Expected<std::vector<std::vector<int>>> resolve_demos(const std::vector<DemoSequence>& demos,
                                                      const std::vector<std::string>& names,
                                                      std::string_view filename) {
  std::vector<std::vector<int>> out;
  for (size_t k = 0; k < demos.size(); ++k) {
    std::vector<int> seq;
    for (const DemoToken& t : demos[k]) {
      auto it = std::find(names.begin(), names.end(), t.name);
      if (it == names.end()) {
        return make_error(fmt::format("{}:{}:{}: unknown primitive '{}' in demonstration {}",
                                      filename, t.line, t.column, t.name, k + 1));
      }
      seq.push_back(static_cast<int>(it - names.begin()));
    }
    out.push_back(std::move(seq));
  }
  return out;
}

}  // namespace mpg::promp
