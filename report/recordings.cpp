// SPDX-License-Identifier: Apache-2.0
// The report's recordings (report/): loading them with their segmentation, one figure per
// recording (DOFs over time, a band per segment coloured by primitive, the boundaries) and the
// "Recordings" section that shows them.
#include "report/recordings.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <filesystem>

#include "report/html_parts.hpp"
#include "runtime/promp/library.hpp"
#include "runtime/promp/segmentation_read.hpp"
#include "runtime/promp/segments.hpp"

namespace mpg::report {

namespace {

using html::escape;

/// The sample indices drawn: every `stride`-th one and every boundary, ascending.
std::vector<Eigen::Index> drawn_samples(Eigen::Index T,
                                        const std::vector<Eigen::Index>& boundaries) {
  const auto stride =
      std::max<Eigen::Index>(1, (T + static_cast<Eigen::Index>(kMaxRecordingPoints) - 1) /
                                    static_cast<Eigen::Index>(kMaxRecordingPoints));
  std::vector<Eigen::Index> out;
  for (Eigen::Index t = 0; t < T; t += stride) out.push_back(t);
  out.insert(out.end(), boundaries.begin(), boundaries.end());
  out.push_back(T - 1);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

/// The BIC of every K tried, the chosen one marked.
std::string scores_table(const promp::Segmentation& seg) {
  if (seg.scores.empty()) return {};
  std::string rows;
  for (const promp::KScore& s : seg.scores)
    rows += fmt::format(
        "<tr><td class=\"n\">{}{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>"
        "<td class=\"n\">{}</td></tr>\n",
        s.K, s.K == seg.K ? " (chosen)" : "", s.segments, html::number(s.log_likelihood, 2),
        html::number(s.bic, 2));
  return "<table><tr><th>K</th><th>segments</th><th>ln L (nats)</th><th>BIC</th></tr>\n" + rows +
         "</table>\n";
}

}  // namespace

bool load_recordings(const RecordingsRequest& request, RecordingsData& out, std::string& error) {
  for (const std::string& path : request.paths) {
    auto r = promp::read_recording_csv(path);
    if (!r) {
      error = r.error();
      return false;
    }
    out.recordings.push_back(std::move(r).value());
  }
  if (out.recordings.empty()) {
    error = "no recordings";
    return false;
  }
  if (request.segmentation.empty()) {
    auto seg = promp::segment_recordings(out.recordings, promp::SegmentationOptions{});
    if (!seg) {
      error = seg.error();
      return false;
    }
    out.segmentation = std::move(seg).value();
    out.made_by =
        "Segmented here by promp::segment_recordings with the defaults of mpgc segment "
        "(seed 1); the library below is the one it learned.";
    return true;
  }
  out.library_path =
      !request.library.empty()
          ? request.library
          : (std::filesystem::path(request.segmentation).parent_path() / "library.promp.json")
                .string();
  auto lib = promp::load_library(out.library_path);
  if (!lib) {
    error = lib.error();
    return false;
  }
  auto seg =
      promp::read_segmentation_json(request.segmentation, out.recordings, std::move(lib).value());
  if (!seg) {
    error = seg.error();
    return false;
  }
  out.segmentation = std::move(seg).value();
  out.made_by =
      fmt::format("Read from {}, its primitives from {}.", request.segmentation, out.library_path);
  return true;
}

Figure recording_figure(const promp::Segment& rec, const promp::RecordingSegmentation& seg,
                        const promp::Library& library, const std::string& title) {
  Figure fig;
  fig.title = title;
  const auto D = static_cast<Eigen::Index>(rec.dof_names.size());
  fig.columns = D > 1 ? 2 : 1;
  fig.panel_width = 360;
  fig.panel_height = 120;
  const Eigen::VectorXd& t = rec.demo.time;
  const Eigen::Index T = t.size();
  const std::vector<Eigen::Index> drawn = drawn_samples(T, seg.boundaries);
  for (Eigen::Index d = 0; d < D; ++d) {
    Axes a;
    a.title = rec.dof_names[static_cast<std::size_t>(d)];
    a.x_label = "time t (s)";
    a.y_label = "position (DOF units)";
    double lo = rec.demo.positions.col(d).minCoeff(), hi = rec.demo.positions.col(d).maxCoeff();
    const double pad = hi > lo ? 0.04 * (hi - lo) : std::max(1e-6, 0.04 * std::abs(hi) + 1e-3);
    lo -= pad;
    hi += pad;
    a.y_range = std::pair{lo, hi};
    a.x_range = std::pair{t(0), t(T - 1)};
    for (std::size_t i = 0; i + 1 < seg.boundaries.size(); ++i) {
      const Eigen::Index b0 = seg.boundaries[i], b1 = seg.boundaries[i + 1];
      const int k = seg.labels[i];
      const std::string& name = library.primitives[static_cast<std::size_t>(k)].name;
      a.series.push_back(
          {SeriesKind::band, name, k, {t(b0), t(b1)}, {hi, hi}, {lo, lo}, false, 1.0});
      Series line{SeriesKind::line, "", k, {}, {}, {}, k >= 7, 1.2};
      for (auto it = std::lower_bound(drawn.begin(), drawn.end(), b0);
           it != drawn.end() && *it <= b1; ++it) {
        line.x.push_back(t(*it));
        line.y.push_back(rec.demo.positions(*it, d));
      }
      a.series.push_back(std::move(line));
    }
    Series cuts{SeriesKind::vline, "boundary", -1, {}, {}, {}, true, 1.0};
    for (std::size_t i = 1; i + 1 < seg.boundaries.size(); ++i)
      cuts.x.push_back(t(seg.boundaries[i]));
    if (!cuts.x.empty()) a.series.push_back(std::move(cuts));
    fig.axes.push_back(std::move(a));
  }
  return fig;
}

std::string recordings_section(const RecordingsData& data) {
  const promp::Segmentation& seg = data.segmentation;
  const promp::Library& lib = seg.library;
  std::string rows, figures;
  for (std::size_t r = 0; r < data.recordings.size(); ++r) {
    const promp::Segment& rec = data.recordings[r];
    const promp::RecordingSegmentation& rs = seg.recordings[r];
    std::string sequence;
    for (int k : rs.labels)
      sequence += (sequence.empty() ? "" : " ") + lib.primitives[static_cast<std::size_t>(k)].name;
    const Eigen::Index T = rec.demo.time.size();
    rows += fmt::format(
        "<tr><td class=\"n\">{}</td><td>{}</td><td class=\"n\">{:.3f}</td><td class=\"n\">{}</td>"
        "<td class=\"n\">{}</td><td>{}</td></tr>\n",
        r + 1, escape(rec.source), rec.demo.time(T - 1) - rec.demo.time(0), T, rs.labels.size(),
        escape(sequence));
    if (r < kMaxRecordingFigures)
      figures += html::figure(
          render(recording_figure(rec, rs, lib, rec.source), ImageFormat::svg),
          fmt::format("rec{}-", r + 1),
          fmt::format("Recording {} ({}): every DOF over time, one band per segment in its "
                      "primitive's colour, the boundaries dashed",
                      r + 1, escape(rec.source)));
  }
  const std::string more = data.recordings.size() > kMaxRecordingFigures
                               ? fmt::format("<p>The first {} of {} recordings are drawn.</p>\n",
                                             kMaxRecordingFigures, data.recordings.size())
                               : std::string();
  const std::string body = fmt::format(
      "<p>{}</p>\n<p>{} recordings, {} primitives (K = {}).</p>\n{}<table><tr><th>#</th>"
      "<th>recording</th><th>duration (s)</th><th>samples</th><th>segments</th>"
      "<th>primitives</th></tr>\n{}</table>\n{}{}",
      escape(data.made_by), data.recordings.size(), lib.primitives.size(), seg.K, scores_table(seg),
      rows, more, figures);
  return html::section("recordings", "Recordings", body);
}

}  // namespace mpg::report
