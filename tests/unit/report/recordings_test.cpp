// SPDX-License-Identifier: Apache-2.0
// Unit tests of the report's recordings (report/recordings.hpp) and of reading segmentation.json
// back (runtime/promp/segmentation_read.hpp): recordings synthesised from the tic-tac-toe library
// with known boundaries and labels, drawn as one band per true segment in its primitive's colour
// (the Figure and the SVG read back), and the file written then read with its errors.
#include <fmt/format.h>
#include <algorithm>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <tuple>

#include "report/recordings.hpp"
#include "runtime/promp/segmentation_read.hpp"
#include "runtime/promp/synthesize.hpp"
#include "svg_readback.hpp"

using namespace mpg;
using svg_readback::frame_of;
using svg_readback::Path;
using svg_readback::same;

namespace {

const promp::Library& tictactoe() {
  static const promp::Library kLibrary = [] {
    auto l = promp::load_library(std::string(MPG_SOURCE_DIR) +
                                 "/examples/tictactoe/tictactoe.promp.json");
    REQUIRE(l.ok());
    return std::move(l).value();
  }();
  return kLibrary;
}

/// Two turns of examples/tictactoe/demos.txt, drawn with their truth.
std::vector<promp::SyntheticRecording> turns() {
  const promp::Library& lib = tictactoe();
  std::mt19937_64 rng(11);
  std::vector<promp::SyntheticRecording> out;
  for (const auto& turn : std::vector<std::vector<std::string>>{
           {"pick_far", "close", "place_right", "open", "home"},
           {"pick_near", "close", "place_left", "open", "home", "pick_far"}}) {
    std::vector<int> seq(turn.size());
    std::transform(turn.begin(), turn.end(), seq.begin(),
                   [&](const std::string& n) { return lib.index_of(n); });
    out.push_back(promp::synthesize_recording(lib, seq, {}, rng));
    out.back().recording.source = fmt::format("dir/turn_{}.csv", out.size());
  }
  return out;
}

/// The truth as a Segmentation of `lib` (log-likelihoods: -i, distinct and exact in JSON).
promp::Segmentation truth_of(const std::vector<promp::SyntheticRecording>& recs) {
  promp::Segmentation s;
  s.library = tictactoe();
  s.K = 7;
  for (const auto& r : recs) {
    promp::RecordingSegmentation rs;
    rs.boundaries = r.boundaries;
    rs.labels = r.labels;
    for (std::size_t i = 0; i < r.labels.size(); ++i)
      rs.log_likelihood.push_back(-static_cast<double>(i));
    s.recordings.push_back(std::move(rs));
  }
  for (const auto& [k, ll, bic] : {std::tuple{6, -120.5, 300.25}, std::tuple{7, -100.5, 280.75}}) {
    promp::KScore score;
    score.K = k;
    score.log_likelihood = ll;
    score.bic = bic;
    score.segments = 11;
    score.exact_log_likelihood = 2.0 * ll;
    score.tied_log_likelihood = 3.0 * ll;
    score.evidence = 0.5 * ll;
    score.effective_parameters = 0.25 * bic;
    score.composite_bic = 4.0 * ll;
    s.scores.push_back(score);
  }
  return s;
}

std::vector<promp::Segment> inputs_of(const std::vector<promp::SyntheticRecording>& recs) {
  std::vector<promp::Segment> out(recs.size());
  std::transform(recs.begin(), recs.end(), out.begin(),
                 [](const promp::SyntheticRecording& r) { return r.recording; });
  return out;
}

}  // namespace

TEST_CASE("recording figure: one band per true segment, its primitive's colour and name",
          "[report][segment]") {
  const promp::Library& lib = tictactoe();
  for (const promp::SyntheticRecording& r : turns()) {
    promp::RecordingSegmentation seg;
    seg.boundaries = r.boundaries;
    seg.labels = r.labels;
    const report::Figure fig = report::recording_figure(r.recording, seg, lib, "turn");
    const std::size_t D = lib.dof_names.size();
    REQUIRE(fig.axes.size() == D);
    const Eigen::VectorXd& t = r.recording.demo.time;
    for (const report::Axes& a : fig.axes) {
      std::vector<const report::Series*> bands;
      const report::Series* cuts = nullptr;
      for (const report::Series& s : a.series) {
        if (s.kind == report::SeriesKind::band) bands.push_back(&s);
        if (s.kind == report::SeriesKind::vline) cuts = &s;
      }
      REQUIRE(bands.size() == r.labels.size());
      for (std::size_t i = 0; i < bands.size(); ++i) {
        INFO(a.title << " segment " << i);
        CHECK(bands[i]->colour == r.labels[i]);
        CHECK(bands[i]->label == lib.primitives[static_cast<std::size_t>(r.labels[i])].name);
        CHECK(bands[i]->x == std::vector<double>{t(r.boundaries[i]), t(r.boundaries[i + 1])});
        // Across the whole panel.
        CHECK(bands[i]->y == std::vector<double>(2, a.y_range->second));
        CHECK(bands[i]->y_low == std::vector<double>(2, a.y_range->first));
      }
      REQUIRE(cuts != nullptr);
      std::vector<double> interior;
      for (std::size_t i = 1; i + 1 < r.boundaries.size(); ++i)
        interior.push_back(t(r.boundaries[i]));
      CHECK(cuts->x == interior);
    }
    // Read back from the SVG: per primitive, its segments' translucent fills in every panel,
    // each as wide (pt) as its segment's time span is in the panel's scale.
    const std::vector<Path> paths =
        svg_readback::read_paths(report::render(fig, report::ImageFormat::svg));
    const std::vector<Path> fr = svg_readback::frames(paths, fig);
    REQUIRE(fr.size() == D);
    const double span = t(t.size() - 1) - t(0);
    for (int k = 0; k < static_cast<int>(lib.primitives.size()); ++k) {
      std::vector<double> expected, drawn;
      for (std::size_t i = 0; i < r.labels.size(); ++i)
        if (r.labels[i] == k)
          expected.push_back((t(r.boundaries[i + 1]) - t(r.boundaries[i])) / span);
      for (const Path& p : paths) {
        const Path* f = frame_of(fr, p.points[0].first, p.points[0].second);
        if (f && same(p.fill, report::palette(k)) && p.fill_opacity < 0.5)
          drawn.push_back((p.max_x() - p.min_x()) / (f->max_x() - f->min_x()));
      }
      INFO(lib.primitives[static_cast<std::size_t>(k)].name);
      REQUIRE(drawn.size() == expected.size() * D);
      for (std::size_t j = 0; j < drawn.size(); ++j)
        CHECK(drawn[j] == Approx(expected[j % expected.size()]).margin(1e-3));
    }
  }
}

TEST_CASE("segmentation.json reads back what segmentation_to_json wrote", "[report][segment]") {
  const auto recs = turns();
  const auto inputs = inputs_of(recs);
  const promp::Segmentation truth = truth_of(recs);
  const std::string text = promp::segmentation_to_json(truth, inputs);
  auto back = promp::parse_segmentation_json(text, "s.json", inputs, tictactoe());
  REQUIRE(back.ok());
  CHECK(back->K == 7);
  REQUIRE(back->recordings.size() == recs.size());
  for (std::size_t r = 0; r < recs.size(); ++r) {
    CHECK(back->recordings[r].boundaries == recs[r].boundaries);
    CHECK(back->recordings[r].labels == recs[r].labels);
    CHECK(back->recordings[r].log_likelihood == truth.recordings[r].log_likelihood);
  }
  REQUIRE(back->scores.size() == 2);
  CHECK(back->scores[1].K == 7);
  CHECK(back->scores[1].bic == 280.75);
  CHECK(back->scores[1].exact_log_likelihood == -201.0);
  CHECK(back->scores[1].tied_log_likelihood == -301.5);
  CHECK(back->scores[1].evidence == -50.25);
  CHECK(back->scores[1].effective_parameters == 70.1875);
  CHECK(back->scores[1].composite_bic == -402.0);
  CHECK(back->library.names() == tictactoe().names());
}

TEST_CASE("segmentation.json errors name the position", "[report][segment]") {
  const auto recs = turns();
  const auto inputs = inputs_of(recs);
  const nlohmann::json good =
      nlohmann::json::parse(promp::segmentation_to_json(truth_of(recs), inputs));
  auto error_of = [&](const nlohmann::json& j, const std::vector<promp::Segment>& in) {
    auto r = promp::parse_segmentation_json(j.dump(1), "s.json", in, tictactoe());
    REQUIRE_FALSE(r.ok());
    return r.error();
  };
  // Syntax: the unexpected '}' is the first byte of line 3.
  auto syntax = promp::parse_segmentation_json("{\n  \"K\":\n}\n", "s.json", inputs, tictactoe());
  REQUIRE_FALSE(syntax.ok());
  CHECK(syntax.error().rfind("s.json:3:1: invalid JSON", 0) == 0);
  auto overflow = promp::parse_segmentation_json("{\"K\": 1e999}", "s.json", inputs, tictactoe());
  REQUIRE_FALSE(overflow.ok());
  CHECK(overflow.error() == "s.json: invalid JSON: number overflow parsing '1e999'");
  const auto samples = recs[1].recording.demo.time.size();
  nlohmann::json j = good;
  j["recordings"][1]["boundaries"].back() = samples;
  CHECK(error_of(j, inputs) ==
        fmt::format("s.json: recordings[1].boundaries[6]: ends at sample {}, but dir/turn_2.csv "
                    "has samples 0 to {}",
                    samples, samples - 1));
  j = good;
  j["recordings"][0]["boundaries"][2] = j["recordings"][0]["boundaries"][1];
  CHECK(error_of(j, inputs).find("recordings[0].boundaries[2]:") != std::string::npos);
  j = good;
  j["recordings"][0]["labels"][3] = "nope";
  CHECK(error_of(j, inputs) ==
        "s.json: recordings[0].labels[3]: 'nope' is not a primitive of the library");
  j = good;
  j["recordings"][1]["recording"] = "other.csv";
  CHECK(error_of(j, inputs).find("recordings[1].recording: made from 'other.csv'") !=
        std::string::npos);
  CHECK(error_of(good, {inputs[0]}) ==
        "s.json: recordings: it segments 2 recordings, 1 were given");
  j = good;
  j["format"] = "mpg.library";
  CHECK(error_of(j, inputs).find("not a segmentation of this version") != std::string::npos);
}
