// SPDX-License-Identifier: Apache-2.0
// segmentation.json read back (runtime/promp/): the format of segmentation_to_json, checked
// field by field against the recordings and the library; errors name the JSON path.
#include "runtime/promp/segmentation_read.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "runtime/promp/library.hpp"
#include "util/files.hpp"

namespace mpg::promp {

namespace {

using SegmentationJson = nlohmann::json;

std::string recording_file_name(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

/// One recording's entry of "recordings"; false and `error` set on the first bad field.
bool read_recording_entry(const SegmentationJson& o, const std::string& where, const Segment& rec,
                          const Library& library, RecordingSegmentation& out, std::string& error) {
  auto bad = [&](const std::string& field, const std::string& what) {
    error = fmt::format("{}.{}: {}", where, field, what);
    return false;
  };
  if (!o.is_object()) {
    error = where + ": expected an object {recording, boundaries, labels, log_likelihood}";
    return false;
  }
  for (const char* key : {"recording", "boundaries", "labels", "log_likelihood"})
    if (!o.contains(key)) return bad(key, "missing");
  if (!o["recording"].is_string()) return bad("recording", "expected a file name");
  const std::string made_from = o["recording"].get<std::string>();
  if (recording_file_name(made_from) != recording_file_name(rec.source))
    return bad("recording", fmt::format("made from '{}', but the recording given at this place "
                                        "is '{}'",
                                        made_from, rec.source));
  const SegmentationJson& b = o["boundaries"];
  const auto T = static_cast<Eigen::Index>(rec.demo.time.size());
  if (!b.is_array() || b.size() < 2)
    return bad("boundaries", "expected at least two sample indices");
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (!b[i].is_number_unsigned())
      return bad(fmt::format("boundaries[{}]", i), "expected a sample index (an integer >= 0)");
    const auto v = static_cast<Eigen::Index>(b[i].get<std::uint64_t>());
    if (i == 0 && v != 0) return bad("boundaries[0]", fmt::format("is {}, not 0", v));
    if (i > 0 && v <= out.boundaries.back())
      return bad(fmt::format("boundaries[{}]", i),
                 fmt::format("{} does not increase (after {})", v, out.boundaries.back()));
    out.boundaries.push_back(v);
  }
  if (out.boundaries.back() != T - 1)
    return bad(fmt::format("boundaries[{}]", b.size() - 1),
               fmt::format("ends at sample {}, but {} has samples 0 to {}", out.boundaries.back(),
                           rec.source, T - 1));
  const SegmentationJson& labels = o["labels"];
  const SegmentationJson& ll = o["log_likelihood"];
  if (!labels.is_array() || labels.size() + 1 != b.size())
    return bad("labels", fmt::format("expected {} primitive names, one per segment", b.size() - 1));
  if (!ll.is_array() || ll.size() != labels.size())
    return bad("log_likelihood",
               fmt::format("expected {} numbers, one per segment", labels.size()));
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const std::string field = fmt::format("labels[{}]", i);
    if (!labels[i].is_string()) return bad(field, "expected a primitive name");
    const int k = library.index_of(labels[i].get<std::string>());
    if (k < 0)
      return bad(field, fmt::format("'{}' is not a primitive of the library",
                                    labels[i].get<std::string>()));
    out.labels.push_back(k);
    if (!ll[i].is_number()) return bad(fmt::format("log_likelihood[{}]", i), "expected a number");
    out.log_likelihood.push_back(ll[i].get<double>());
  }
  return true;
}

/// "scores": [{K, log_likelihood, bic, segments}, ...], each with the optional
/// exact_log_likelihood, tied_log_likelihood, evidence, effective_parameters and composite_bic;
/// false and `error` set when malformed.
bool read_k_scores(const SegmentationJson& scores, std::vector<KScore>& out, std::string& error) {
  if (!scores.is_array()) {
    error = "scores: expected an array";
    return false;
  }
  for (std::size_t i = 0; i < scores.size(); ++i) {
    const SegmentationJson& s = scores[i];
    if (!s.is_object() || !s.contains("K") || !s["K"].is_number_integer() ||
        !s.contains("log_likelihood") || !s["log_likelihood"].is_number() || !s.contains("bic") ||
        !s["bic"].is_number() || !s.contains("segments") || !s["segments"].is_number_integer()) {
      error = fmt::format("scores[{}]: expected {{K, log_likelihood, bic, segments}}", i);
      return false;
    }
    KScore score;
    score.K = s["K"].get<int>();
    score.log_likelihood = s["log_likelihood"].get<double>();
    score.bic = s["bic"].get<double>();
    score.segments = s["segments"].get<int>();
    for (const auto& [key, field] : {std::pair{"exact_log_likelihood", &score.exact_log_likelihood},
                                     std::pair{"tied_log_likelihood", &score.tied_log_likelihood},
                                     std::pair{"evidence", &score.evidence},
                                     std::pair{"effective_parameters", &score.effective_parameters},
                                     std::pair{"composite_bic", &score.composite_bic}}) {
      if (!s.contains(key)) continue;
      if (!s[key].is_number()) {
        error = fmt::format("scores[{}]: {} is not a number", i, key);
        return false;
      }
      *field = s[key].get<double>();
    }
    out.push_back(score);
  }
  return true;
}

}  // namespace

Expected<Segmentation> parse_segmentation_json(std::string_view text, std::string_view filename,
                                               const std::vector<Segment>& recordings,
                                               Library library) {
  Expected<SegmentationJson> parsed = parse_json_text(text, filename);
  if (!parsed) return make_error(parsed.error());
  SegmentationJson root = std::move(*parsed);
  auto fail = [&](const std::string& what) {
    return make_error(fmt::format("{}: {}", filename, what));
  };
  if (!root.is_object()) return fail("expected an object (a segmentation.json of mpgc segment)");
  if (root.value("format", std::string()) != "mpg.segmentation" || !root.contains("version") ||
      root["version"] != 1)
    return fail(
        "not a segmentation of this version (expected \"format\": \"mpg.segmentation\", "
        "\"version\": 1)");
  if (!root.contains("K") || !root["K"].is_number_unsigned() ||
      root["K"].get<std::uint64_t>() > library.primitives.size())
    return fail(fmt::format("K: expected the number of primitives (at most the library's {})",
                            library.primitives.size()));
  if (!root.contains("recordings") || !root["recordings"].is_array())
    return fail("recordings: expected an array");
  const SegmentationJson& recs = root["recordings"];
  if (recs.size() != recordings.size())
    return fail(fmt::format("recordings: it segments {} recordings, {} were given", recs.size(),
                            recordings.size()));
  Segmentation out;
  out.K = root["K"].get<int>();
  std::string error;
  for (std::size_t r = 0; r < recs.size(); ++r) {
    if (recordings[r].dof_names != library.dof_names)
      return fail(fmt::format("the library's DOFs ({}) are not those of {} ({})",
                              fmt::join(library.dof_names, ", "), recordings[r].source,
                              fmt::join(recordings[r].dof_names, ", ")));
    RecordingSegmentation rs;
    if (!read_recording_entry(recs[r], fmt::format("recordings[{}]", r), recordings[r], library, rs,
                              error))
      return fail(error);
    out.recordings.push_back(std::move(rs));
  }
  if (root.contains("scores") && !read_k_scores(root["scores"], out.scores, error))
    return fail(error);
  out.library = std::move(library);
  return out;
}

Expected<Segmentation> read_segmentation_json(const std::string& path,
                                              const std::vector<Segment>& recordings,
                                              Library library) {
  std::string error;
  auto text = read_file(path, error);
  if (!text) return make_error(error);
  return parse_segmentation_json(*text, path, recordings, std::move(library));
}

}  // namespace mpg::promp
