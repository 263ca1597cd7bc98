// SPDX-License-Identifier: Apache-2.0
// The connectivity table and JSON (runtime/promp/connectivity_output.hpp).
#include "runtime/promp/connectivity_output.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

namespace mpg::promp {
namespace {

/// The names of primitives `indices`.
std::vector<std::string> names_of(const Connectivity& rel, const std::vector<int>& indices) {
  std::vector<std::string> out;
  out.reserve(indices.size());
  for (int i : indices) out.push_back(rel.primitives[static_cast<size_t>(i)]);
  return out;
}

/// Primitive i's categories, comma-separated; "-" for none.
std::string category_list(const Connectivity& rel, size_t i) {
  std::string s;
  for (int c : rel.categories[i])
    s += (s.empty() ? "" : ",") + rel.category_names[static_cast<size_t>(c)];
  return s.empty() ? "-" : s;
}

}  // namespace

std::string connectivity_json(const Connectivity& rel, std::string_view library_path) {
  const size_t P = rel.primitives.size();
  nlohmann::json j;
  j["library"] = std::string(library_path);
  j["alpha"] = rel.alpha;
  j["n_std"] = rel.n_std;
  j["epsilon"] = rel.epsilon;
  j["primitives"] = rel.primitives;
  j["category_names"] = rel.category_names;
  if (rel.min_pair_from >= 0) {
    j["min_pair"] = {rel.primitives[static_cast<size_t>(rel.min_pair_from)],
                     rel.primitives[static_cast<size_t>(rel.min_pair_to)]};
  }
  nlohmann::json overlap = nlohmann::json::array();
  for (size_t i = 0; i < P; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (size_t k = 0; k < P; ++k) {
      const double v = rel.overlap(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k));
      row.push_back(std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v));
    }
    overlap.push_back(std::move(row));
  }
  j["overlap"] = std::move(overlap);
  for (size_t i = 0; i < P; ++i) {
    const std::string& n = rel.primitives[i];
    std::vector<std::string> cats;
    for (int c : rel.categories[i]) cats.push_back(rel.category_names[static_cast<size_t>(c)]);
    j["categories"][n] = cats;
    j["con_forward"][n] = names_of(rel, rel.con_forward[i]);
    j["con_backward"][n] = names_of(rel, rel.con_backward[i]);
  }
  return j.dump(2) + "\n";
}

std::string format_connectivity(const Connectivity& rel) {
  const size_t P = rel.primitives.size();
  std::string out;
  size_t width = 4;
  for (const auto& n : rel.primitives) width = std::max(width, n.size());
  out += fmt::format(
      "transition overlap, row -> column (n = {} std; '-' no shared category, "
      "'*' connectible):\n",
      rel.n_std);
  std::string header = fmt::format("  {:<{}}", "", width);
  for (const auto& n : rel.primitives)
    header += fmt::format(" {:>{}}", n, std::max<size_t>(6, n.size()));
  out += header + "\n";
  for (size_t i = 0; i < P; ++i) {
    std::string row = fmt::format("  {:<{}}", rel.primitives[i], width);
    for (size_t k = 0; k < P; ++k) {
      const size_t w = std::max<size_t>(6, rel.primitives[k].size());
      const double v = rel.overlap(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k));
      const bool con = rel.connectible(static_cast<int>(i), static_cast<int>(k));
      row += std::isnan(v) ? fmt::format(" {:>{}}", "-", w)
                           : fmt::format(" {:>{}}", fmt::format("{}{:.2f}", con ? "*" : "", v), w);
    }
    out += row + "\n";
  }
  if (rel.min_pair_from >= 0) {
    const double m = rel.overlap(rel.min_pair_from, rel.min_pair_to);
    out += fmt::format(
        "\nepsilon = alpha * min demonstrated overlap = {} * {:.4f} ({} -> {}) = {:.4f}\n",
        rel.alpha, m, rel.primitives[static_cast<size_t>(rel.min_pair_from)],
        rel.primitives[static_cast<size_t>(rel.min_pair_to)], rel.epsilon);
  } else {
    out += fmt::format("\nepsilon = {:.4f}\n", rel.epsilon);
  }
  out += "\ncategories and Con sets:\n";
  for (size_t i = 0; i < P; ++i) {
    out += fmt::format("  {:<{}} [{}]\n", rel.primitives[i], width, category_list(rel, i));
    out += fmt::format("  {:<{}}   Con-> {{{}}}\n", "", width,
                       fmt::join(names_of(rel, rel.con_forward[i]), ", "));
    out += fmt::format("  {:<{}}   Con<- {{{}}}\n", "", width,
                       fmt::join(names_of(rel, rel.con_backward[i]), ", "));
  }
  return out;
}

}  // namespace mpg::promp
