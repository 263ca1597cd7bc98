// SPDX-License-Identifier: Apache-2.0
// The segmentation's results (runtime/promp/): naming the primitives, the segments and library,
// the names file, segmentation.json, demos.txt and writing the output folder.
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>

#include "runtime/promp/segmentation_model.hpp"
#include "util/files.hpp"

namespace mpg::promp {

namespace segmentation_detail {

namespace {

// Sum over the samples and DOFs of ln N(tau_{t,d}; Eq. 5 marginal at z = (t - t_a)/(t_b - t_a)).
double segment_log_likelihood(const ProMP& p, const Demonstration& demo, Eigen::Index a,
                              Eigen::Index b) {
  Workspace ws(p.basis, p.n_dofs);
  Gaussian g;
  double ll = 0.0;
  const double span = demo.time(b) - demo.time(a);
  for (Eigen::Index t = a; t <= b; ++t) {
    position_distribution(p, (demo.time(t) - demo.time(a)) / span, ws, g);
    const Eigen::ArrayXd var = g.cov.diagonal().array().max(1e-12);
    const Eigen::ArrayXd r = demo.positions.row(t).transpose() - g.mean;
    ll += (-0.5 * (2.0 * std::numbers::pi * var).log() - 0.5 * r.square() / var).sum();
  }
  return ll;
}

// Primitive names: labels renumbered by first appearance; user names from options.names, the
// rest p<rank>. Errors when two names pick one primitive or one name picks two.
Expected<std::vector<std::string>> label_names(const Context& ctx,
                                               const std::vector<Segment>& recordings,
                                               const std::vector<std::vector<Eigen::Index>>& bounds,
                                               const std::vector<std::vector<int>>& labels, int K) {
  std::vector<std::string> names(static_cast<size_t>(K));
  for (const NamedExample& n : ctx.options->names) {
    if (n.recording >= recordings.size())
      return make_error(fmt::format("names: '{}': recording {} out of range ({} recordings)",
                                    n.name, n.recording, recordings.size()));
    const Demonstration& d = recordings[n.recording].demo;
    const auto& b = bounds[n.recording];
    double best = 0.0;
    int pick = -1;
    for (size_t i = 0; i + 1 < b.size(); ++i) {
      const double overlap = std::min(n.t1, d.time(b[i + 1])) - std::max(n.t0, d.time(b[i]));
      if (overlap > best) {
        best = overlap;
        pick = labels[n.recording][i];
      }
    }
    if (pick < 0)
      return make_error(fmt::format("names: '{}': [{:g}, {:g}] s lies outside {}", n.name, n.t0,
                                    n.t1, recordings[n.recording].source));
    std::string& slot = names[static_cast<size_t>(pick)];
    if (!slot.empty() && slot != n.name)
      return make_error(fmt::format("names: '{}' and '{}' name the same primitive", slot, n.name));
    for (const std::string& other : names)
      if (other == n.name && &other != &slot)
        return make_error(fmt::format("names: '{}' names two different primitives", n.name));
    slot = n.name;
  }
  for (int k = 0; k < K; ++k) {
    std::string& slot = names[static_cast<size_t>(k)];
    if (!slot.empty()) continue;
    slot = fmt::format("p{}", k + 1);
    if (std::count(names.begin(), names.end(), slot) > 1)
      return make_error(
          fmt::format("names: '{}' is a user name and the default name of another "
                      "primitive; choose another name",
                      slot));
  }
  return names;
}

}  // namespace

Expected<Segmentation> finish(const Context& ctx, const std::vector<Segment>& recordings,
                              const std::vector<std::vector<Eigen::Index>>& bounds,
                              const std::vector<std::vector<int>>& labels,
                              std::vector<KScore> scores) {
  // Renumber by first appearance, so names do not depend on the EM's label order.
  std::map<int, int> order;
  std::vector<std::vector<int>> renumbered = labels;
  for (auto& row : renumbered)
    for (int& l : row) l = order.try_emplace(l, static_cast<int>(order.size())).first->second;
  const int K = static_cast<int>(order.size());
  auto names = label_names(ctx, recordings, bounds, renumbered, K);
  if (!names) return make_error(names.error());
  Segmentation out;
  out.K = K;
  out.scores = std::move(scores);
  std::vector<int> count(static_cast<size_t>(K), 0);
  for (size_t r = 0; r < recordings.size(); ++r) {
    RecordingSegmentation rs;
    rs.boundaries = bounds[r];
    rs.labels = renumbered[r];
    for (size_t i = 0; i < rs.labels.size(); ++i) {
      const auto k = static_cast<size_t>(rs.labels[i]);
      Segment s;
      s.primitive = (*names)[k];
      s.dof_names = recordings[r].dof_names;
      s.demo = slice(recordings[r].demo, bounds[r][i], bounds[r][i + 1]);
      s.source = fmt::format("segments/{}_{:02}.csv", s.primitive, ++count[k]);
      out.segments.push_back(std::move(s));
    }
    out.recordings.push_back(std::move(rs));
  }
  std::vector<Category> categories = ctx.options->categories;
  if (categories.empty()) categories = all_dofs_category(static_cast<int>(ctx.D));
  auto lib = learn_library(out.segments, ctx.options->learn, std::move(categories));
  if (!lib) return make_error(lib.error());
  out.library = std::move(lib).value();
  // The library is in first-seen order of the segments, which is label order.
  for (size_t r = 0; r < recordings.size(); ++r) {
    RecordingSegmentation& rs = out.recordings[r];
    for (size_t i = 0; i < rs.labels.size(); ++i)
      rs.log_likelihood.push_back(
          segment_log_likelihood(out.library.primitives[static_cast<size_t>(rs.labels[i])],
                                 recordings[r].demo, rs.boundaries[i], rs.boundaries[i + 1]));
  }
  return out;
}

}  // namespace segmentation_detail

namespace {

// The keys of the top-level object of valid JSON `text` with the byte offsets of their opening
// quotes, in order. Keys with escapes are left out (they are then named without a position).
std::vector<std::pair<std::string, size_t>> top_level_keys(std::string_view text) {
  std::vector<std::pair<std::string, size_t>> keys;
  int depth = 0;
  bool expect_key = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') {
      size_t end = i + 1;
      bool escaped = false;
      while (end < text.size() && text[end] != '"') {
        if (text[end] == '\\') {
          escaped = true;
          ++end;
        }
        ++end;
      }
      if (depth == 1 && expect_key && !escaped)
        keys.emplace_back(std::string(text.substr(i + 1, end - i - 1)), i);
      expect_key = false;
      i = end;
    } else if (c == '{' || c == '[') {
      ++depth;
      expect_key = c == '{' && depth == 1;
    } else if (c == '}' || c == ']') {
      --depth;
    } else if (c == ',' && depth == 1) {
      expect_key = true;
    }
  }
  return keys;
}

}  // namespace

Expected<std::vector<NamedExample>> parse_segment_names(
    std::string_view json_text, std::string_view filename,
    const std::vector<std::string>& recording_sources) {
  Expected<nlohmann::json> parsed = parse_json_text(json_text, filename);
  if (!parsed) return make_error(parsed.error());
  nlohmann::json j = std::move(*parsed);
  if (!j.is_object())
    return make_error(fmt::format("{}:{}: expected an object {{\"NAME\": {{recording, t0, t1}}}}",
                                  filename,
                                  line_col(json_text, json_text.find_first_not_of(" \t\r\n"))));
  const std::vector<std::pair<std::string, size_t>> keys = top_level_keys(json_text);
  std::vector<NamedExample> out;
  for (const auto& item : j.items()) {
    // Named references, not a structured binding: clang's lambdas cannot capture one.
    const std::string& name = item.key();
    const nlohmann::json& v = item.value();
    auto bad = [&](const std::string& what) {
      // At the name's last occurrence as a key (nlohmann keeps the last of duplicates).
      size_t at = std::string_view::npos;
      for (const auto& [key, offset] : keys)
        if (key == name) at = offset;
      if (at == std::string_view::npos)
        return make_error(fmt::format("{}: '{}': {}", filename, name, what));
      return make_error(
          fmt::format("{}:{}: '{}': {}", filename, line_col(json_text, at), name, what));
    };
    if (name.empty()) return bad("empty primitive name");
    if (!v.is_object() || !v.contains("recording") || !v.contains("t0") || !v.contains("t1"))
      return bad("expected {\"recording\": FILE or index, \"t0\": s, \"t1\": s}");
    NamedExample n;
    n.name = name;
    const auto& rec = v["recording"];
    if (rec.is_number_unsigned()) {
      n.recording = rec.get<std::size_t>();
      if (n.recording >= recording_sources.size())
        return bad(fmt::format("recording {} out of range (0..{})", n.recording,
                               recording_sources.size() - 1));
    } else if (rec.is_string()) {
      const std::string s = rec.get<std::string>();
      auto it = std::find(recording_sources.begin(), recording_sources.end(), s);
      if (it == recording_sources.end()) {
        it = std::find_if(recording_sources.begin(), recording_sources.end(), [&](const auto& p) {
          return std::filesystem::path(p).filename() == std::filesystem::path(s).filename();
        });
      }
      if (it == recording_sources.end()) return bad(fmt::format("'{}' is not a recording", s));
      n.recording = static_cast<std::size_t>(it - recording_sources.begin());
    } else {
      return bad("'recording' must be a file name or an index");
    }
    if (!v["t0"].is_number() || !v["t1"].is_number()) return bad("'t0' and 't1' must be numbers");
    n.t0 = v["t0"].get<double>();
    n.t1 = v["t1"].get<double>();
    if (!std::isfinite(n.t0) || !std::isfinite(n.t1) || !(n.t1 > n.t0))
      return bad(fmt::format("need t0 < t1, got {:g} and {:g}", n.t0, n.t1));
    out.push_back(std::move(n));
  }
  return out;
}

std::string segmentation_demos_text(const Segmentation& segmentation) {
  std::string out;
  for (const RecordingSegmentation& r : segmentation.recordings) {
    for (size_t i = 0; i < r.labels.size(); ++i)
      out +=
          (i ? " " : "") + segmentation.library.primitives[static_cast<size_t>(r.labels[i])].name;
    out += '\n';
  }
  return out;
}

std::string segmentation_to_json(const Segmentation& segmentation,
                                 const std::vector<Segment>& recordings) {
  nlohmann::ordered_json j;
  j["format"] = "mpg.segmentation";
  j["version"] = 1;
  j["K"] = segmentation.K;
  j["primitives"] = segmentation.library.names();
  nlohmann::ordered_json recs = nlohmann::ordered_json::array();
  for (size_t r = 0; r < segmentation.recordings.size(); ++r) {
    const RecordingSegmentation& rs = segmentation.recordings[r];
    nlohmann::ordered_json o;
    o["recording"] = recordings[r].source;
    o["boundaries"] = rs.boundaries;
    std::vector<double> times;
    for (Eigen::Index b : rs.boundaries) times.push_back(recordings[r].demo.time(b));
    o["boundary_times"] = times;
    std::vector<std::string> labels;
    for (int l : rs.labels)
      labels.push_back(segmentation.library.primitives[static_cast<size_t>(l)].name);
    o["labels"] = labels;
    o["log_likelihood"] = rs.log_likelihood;
    recs.push_back(std::move(o));
  }
  j["recordings"] = std::move(recs);
  nlohmann::ordered_json scores = nlohmann::ordered_json::array();
  for (const KScore& s : segmentation.scores) {
    nlohmann::ordered_json k{{"K", s.K},
                             {"log_likelihood", s.log_likelihood},
                             {"exact_log_likelihood", s.exact_log_likelihood},
                             {"tied_log_likelihood", s.tied_log_likelihood},
                             {"evidence", s.evidence}};
    // Computed only when the composite BIC picks K (d* >= 3 per label, so never 0 then).
    if (s.effective_parameters > 0.0) {
      k["effective_parameters"] = s.effective_parameters;
      k["composite_bic"] = s.composite_bic;
    }
    k["bic"] = s.bic;
    k["segments"] = s.segments;
    scores.push_back(std::move(k));
  }
  j["scores"] = std::move(scores);
  return j.dump(2) + "\n";
}

std::vector<std::pair<std::string, std::string>> segmentation_files(
    const Segmentation& segmentation, const std::vector<Segment>& recordings, int digits) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const Segment& s : segmentation.segments) files.emplace_back(s.source, segment_to_csv(s));
  files.emplace_back("library.promp.json", library_to_json(segmentation.library, digits));
  files.emplace_back("demos.txt", segmentation_demos_text(segmentation));
  files.emplace_back("segmentation.json", segmentation_to_json(segmentation, recordings));
  return files;
}

bool write_segmentation(const std::string& dir, const Segmentation& segmentation,
                        const std::vector<Segment>& recordings, std::string& error, int digits) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "segments", ec);
  if (ec) {
    error = fmt::format("{}: cannot create the folder: {}", dir, ec.message());
    return false;
  }
  for (const auto& [rel, text] : segmentation_files(segmentation, recordings, digits))
    if (!write_file_atomic((fs::path(dir) / rel).string(), text, error)) return false;
  return true;
}

}  // namespace mpg::promp
