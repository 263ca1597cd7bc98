// SPDX-License-Identifier: Apache-2.0
// Unit tests of report/ (plot.hpp, figures.hpp): each figure is rendered to SVG and its drawn
// paths are read back (svg_readback.hpp) and checked against the input: how many curves, bands,
// cells, outlines and markers per series, and where they sit on the axes.
#include <algorithm>
#include <catch2/catch.hpp>
#include <map>
#include <set>
#include <sstream>

#include "report/figures.hpp"
#include "runtime/promp/demos.hpp"
#include "runtime/promp/promp.hpp"
#include "svg_readback.hpp"
#include "util/files.hpp"

using namespace mpg;
using report::palette;
using svg_readback::frame_of;
using svg_readback::frames;
using svg_readback::Path;
using svg_readback::same;

namespace {

const std::string kDir = std::string(MPG_SOURCE_DIR) + "/examples/tictactoe/";

promp::Library tictactoe_library() {
  auto lib = promp::load_library(kDir + "tictactoe.promp.json");
  REQUIRE(lib);
  return *lib;
}

// The polyline's y at x, interpolated (cairo drops collinear points).
double y_at(const Path& p, double x) {
  for (size_t i = 1; i < p.points.size(); ++i) {
    const auto [x0, y0] = p.points[i - 1];
    const auto [x1, y1] = p.points[i];
    if (x >= x0 - 1e-9 && x <= x1 + 1e-9)
      return x1 == x0 ? y0 : y0 + (y1 - y0) * (x - x0) / (x1 - x0);
  }
  return NAN;
}

// The tic-tac-toe library is designed (tools/gen_promp_data) with 7 arm DOFs moved by the arm
// primitives and 1 hand DOF moved by open and close.
bool is_hand_primitive(const std::string& name) {
  return name == "open" || name == "close";
}

}  // namespace

TEST_CASE("library figure: a mean and a 2-sigma band per primitive and DOF of its category",
          "[report]") {
  const promp::Library lib = tictactoe_library();
  const report::Figure fig = report::library_figure(lib, "tictactoe");
  const std::vector<Path> paths =
      svg_readback::read_paths(report::render(fig, report::ImageFormat::svg));
  const std::vector<Path> fr = frames(paths, fig);
  REQUIRE(fr.size() == 8);  // 7 arm DOFs + 1 hand DOF
  for (size_t p = 0; p < lib.primitives.size(); ++p) {
    const int expected = is_hand_primitive(lib.primitives[p].name) ? 1 : 7;
    const report::Rgb c = palette(static_cast<int>(p));
    int lines = 0, bands = 0;
    for (const Path& path : paths) {
      if (same(path.stroke, c) && path.stroke_width == 1.6 && path.points.size() > 2) {
        ++lines;
        // Phase 0..1 is the whole x axis: the curve starts and ends on the frame's sides.
        const Path* f = frame_of(fr, path.points.front().first, path.points.front().second);
        REQUIRE(f != nullptr);
        CHECK(path.min_x() == Approx(f->min_x()));
        CHECK(path.max_x() == Approx(f->max_x()));
      }
      if (same(path.fill, c) && path.fill_opacity < 0.5 && path.points.size() > 4) {
        ++bands;
        // The y axis holds the data padded by 4 % of its span: every band lies inside its frame.
        const Path* f = frame_of(fr, path.points.front().first, path.points.front().second);
        REQUIRE(f != nullptr);
        CHECK(path.min_y() >= f->min_y() - 1e-6);
        CHECK(path.max_y() <= f->max_y() + 1e-6);
      }
    }
    INFO(lib.primitives[p].name);
    CHECK(lines == expected);
    CHECK(bands == expected);
  }
  // Per panel, the highest band touches the top padding: 4 % of the span of 108 %.
  for (const Path& f : fr) {
    double top = INFINITY;
    for (const Path& path : paths)
      if (path.fill && path.fill_opacity < 0.5 &&
          frame_of(fr, path.points.front().first, path.points.front().second) == &f)
        top = std::min(top, path.min_y());
    CHECK(top - f.min_y() == Approx(fig.panel_height * 0.04 / 1.08).margin(1e-3));
  }
}

TEST_CASE("library figure: the drawn mean reads back as the ProMP's mean", "[report]") {
  const promp::Library lib = tictactoe_library();
  const report::Figure fig = report::library_figure(lib, "tictactoe");
  const std::vector<Path> paths =
      svg_readback::read_paths(report::render(fig, report::ImageFormat::svg));
  const std::vector<Path> fr = frames(paths, fig);
  REQUIRE(fr.size() == fig.axes.size());
  // Panel order is row by row; frames are drawn in panel order.
  const int open = lib.index_of("open");
  const size_t hand_panel = 7;
  const auto yr = report::axis_range(fig.axes[hand_panel], false);
  const Path& f = fr[hand_panel];
  int found = 0;
  for (const Path& path : paths) {
    if (!same(path.stroke, palette(open)) || path.stroke_width != 1.6 || path.points.size() <= 2)
      continue;
    ++found;
    for (double z : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      const double value = yr.first + (f.max_y() - y_at(path, f.min_x() + z * fig.panel_width)) /
                                          fig.panel_height * (yr.second - yr.first);
      const promp::Gaussian g =
          promp::position_distribution(lib.primitives[static_cast<size_t>(open)], z);
      CHECK(value == Approx(g.mean(7)).margin(1e-3 * (yr.second - yr.first)));
    }
  }
  CHECK(found == 1);
}

TEST_CASE("overlap figure: a cell per pair, the demonstrated pairs outlined", "[report]") {
  const promp::Library lib = tictactoe_library();
  std::string error;
  auto text = read_file(kDir + "demos.txt", error);
  REQUIRE(text);
  auto demos = promp::read_demos(*text, lib.names(), "demos.txt");
  REQUIRE(demos);
  auto rel = promp::compute_connectivity(lib, *demos);
  REQUIRE(rel);
  const report::Figure fig = report::overlap_figure(*rel, *demos, "tictactoe");
  const std::vector<Path> paths =
      svg_readback::read_paths(report::render(fig, report::ImageFormat::svg));
  // Brute force: per category, the consecutive members of that category in every demonstration.
  std::vector<std::set<std::pair<int, int>>> pairs(rel->category_names.size());
  std::vector<int> members(rel->category_names.size(), 0);
  for (size_t i = 0; i < rel->primitives.size(); ++i)
    for (int c : rel->categories[i]) ++members[static_cast<size_t>(c)];
  for (const auto& demo : *demos)
    for (size_t c = 0; c < pairs.size(); ++c) {
      int last = -1;
      for (int x : demo) {
        const auto& cs = rel->categories[static_cast<size_t>(x)];
        if (std::find(cs.begin(), cs.end(), static_cast<int>(c)) == cs.end()) continue;
        if (last >= 0) pairs[c].insert({last, x});
        last = x;
      }
    }
  // One outline path per panel (2.5 pt black), one rectangle per demonstrated pair.
  std::vector<int> outlines;
  for (const Path& p : paths)
    if (same(p.stroke, {0, 0, 0}) && p.stroke_width == 2.5) outlines.push_back(p.subpaths);
  REQUIRE(outlines.size() == pairs.size());
  for (size_t c = 0; c < pairs.size(); ++c) CHECK(outlines[c] == static_cast<int>(pairs[c].size()));
  // Cells: single filled squares of the cell size, white (overlap 0) to blue (1): red = 1 -
  // overlap.
  size_t cells = 0;
  std::vector<double> drawn, expected;
  for (const Path& p : paths) {
    if (!p.fill || p.stroke || p.subpaths != 1 || p.points.size() != 4 || p.fill_opacity < 1.0)
      continue;
    const double w = p.max_x() - p.min_x();
    bool cell = false;
    for (int m : members) cell |= m > 0 && std::abs(w - fig.panel_width / m) < 1e-6;
    if (!cell || std::abs(p.max_y() - p.min_y() - w) > 1e-6) continue;
    ++cells;
    drawn.push_back(1.0 - p.fill->r);
  }
  size_t n_cells = 0;
  for (size_t i = 0; i < rel->primitives.size(); ++i)
    for (size_t j = 0; j < rel->primitives.size(); ++j) {
      bool shared = false;
      for (int c : rel->categories[i])
        for (int d : rel->categories[j]) shared |= c == d;
      if (!shared) continue;
      ++n_cells;
      expected.push_back(std::clamp(
          rel->overlap(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)), 0.0, 1.0));
    }
  CHECK(cells == n_cells);
  REQUIRE(drawn.size() == expected.size());
  std::sort(drawn.begin(), drawn.end());
  std::sort(expected.begin(), expected.end());
  for (size_t i = 0; i < drawn.size(); ++i) CHECK(drawn[i] == Approx(expected[i]).margin(2e-3));
}

TEST_CASE("posterior figure: a line per chain in every panel, in nats, the best marked",
          "[report]") {
  induce::InduceResult r;
  r.best_chain = 1;
  r.chains.resize(2);
  // Chain c, step k: ln p(D|G) = -10 - k^2/10 - c, ln p(G) under prior q = -q - 0.5 k; every
  // other step rejected (left out of the plot).
  for (int c = 0; c < 2; ++c)
    for (int k = 0; k < 8; ++k) {
      induce::TraceRow row;
      row.chain = c;
      row.iteration = k;
      row.valid = true;
      row.accepted = k % 2 == 0;
      row.log_likelihood = -10.0 - 0.1 * k * k - c;
      for (size_t q = 0; q < induce::kPriorCount; ++q)
        row.log_priors[q] = -static_cast<double>(q) - 0.5 * k;
      r.chains[static_cast<size_t>(c)].trace.push_back(row);
    }
  const report::Figure fig = report::posterior_figure(r, induce::PriorKind::Mdl, "test");
  REQUIRE(fig.axes.size() == induce::kPriorCount + 1);
  const std::vector<Path> paths =
      svg_readback::read_paths(report::render(fig, report::ImageFormat::svg));
  const std::vector<Path> fr = frames(paths, fig);
  REQUIRE(fr.size() == fig.axes.size());
  std::vector<std::vector<const Path*>> lines(fig.axes.size());
  int markers = 0;
  for (const Path& p : paths) {
    if (p.stroke && p.points.size() >= 2 && p.stroke_width >= 1.0 &&
        (same(p.stroke, palette(0)) || same(p.stroke, palette(1)))) {
      for (size_t k = 0; k < fr.size(); ++k)
        if (&fr[k] == frame_of(fr, p.points[0].first, p.points[0].second)) lines[k].push_back(&p);
    }
    if (same(p.fill, palette(5)) && p.subpaths == 1 &&
        frame_of(fr, p.points[0].first, p.points[0].second))
      ++markers;
  }
  CHECK(markers == static_cast<int>(fig.axes.size()));
  const induce::PriorKind order[] = {induce::PriorKind::Description,
                                     induce::PriorKind::Marginal,
                                     induce::PriorKind::GrammarPoisson,
                                     induce::PriorKind::GeometricPoisson,
                                     induce::PriorKind::Mdl,
                                     induce::PriorKind::PoissonMdl,
                                     induce::PriorKind::AvgPoisson};
  constexpr size_t kPriors = std::size(order);
  for (size_t k = 0; k < fig.axes.size(); ++k) {
    REQUIRE(lines[k].size() == 2);
    const auto yr = report::axis_range(fig.axes[k], false);
    const Path& f = fr[k];
    for (int c = 0; c < 2; ++c) {
      // The accepted steps are k = 0, 2, 4, 6: the first point is step 0, the last step 6.
      const Path& line = *lines[k][static_cast<size_t>(c)];
      const double q = k < kPriors ? static_cast<double>(order[k]) : 0.0;
      const double prior0 = k < kPriors ? -q : 0.0, prior6 = k < kPriors ? -q - 3.0 : 0.0;
      auto nats = [&](double py) {
        return yr.first + (f.max_y() - py) / fig.panel_height * (yr.second - yr.first);
      };
      CHECK(nats(line.points.front().second) == Approx(-10.0 - c + prior0).margin(1e-3));
      CHECK(nats(line.points.back().second) == Approx(-13.6 - c + prior6).margin(1e-3));
    }
  }
}

TEST_CASE("figures: the format follows the extension, PNG is a PNG", "[report]") {
  CHECK(report::format_for_path("a/b.svg") == report::ImageFormat::svg);
  CHECK(report::format_for_path("b.png") == report::ImageFormat::png);
  CHECK_FALSE(report::format_for_path("b.pdf"));
  CHECK_FALSE(report::format_for_path(".svg.txt"));
  std::string error;
  CHECK_FALSE(report::write_figure(report::Figure{}, "out.pdf", error));
  CHECK(error == "out.pdf: unknown figure format, use .svg or .png");
  const std::string png =
      report::render(report::library_figure(tictactoe_library(), "t"), report::ImageFormat::png);
  REQUIRE(png.size() > 8);
  CHECK(png.substr(1, 3) == "PNG");
}
