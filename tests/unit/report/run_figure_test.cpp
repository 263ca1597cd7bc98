// SPDX-License-Identifier: Apache-2.0
// Unit tests of report::run_figure: a tic-tac-toe run drawn and read back from the SVG, one
// curve and band per primitive of the sequence on every DOF, a dashed line per transition and a
// marker per traversed target on the DOFs its primitive drives.
#include <catch2/catch.hpp>

#include "../runtime/helpers.hpp"
#include "report/figures.hpp"
#include "svg_readback.hpp"

using namespace mpg;
using svg_readback::frame_of;
using svg_readback::Path;
using svg_readback::same;

TEST_CASE("run figure: every primitive on every DOF, transitions and targets", "[report]") {
  auto c = test::compile(test::read_example("examples/tictactoe/tictactoe.mpg"),
                         std::string(MPG_SOURCE_DIR) + "/examples/tictactoe/tictactoe.promp.json");
  REQUIRE(c->exe);
  auto mean_at = [&](const char* p, double z) {
    return promp::position_distribution(*c->library->find(p), z).mean;
  };
  runtime::Value tg = runtime::Value::make_map();
  tg.at_key("stone").list.push_back(runtime::Value::make_point(mean_at("pick_far", 1.0)));
  tg.at_key("field").list.push_back(runtime::Value::make_point(mean_at("place_left", 1.0)));
  runtime::RunOptions o;
  o.seed = 3;
  o.sources = &c->sources;
  o.params.resize(c->exe->param_names.size());
  o.params[static_cast<std::size_t>(c->exe->param_index("initial"))] =
      runtime::Value::make_point(mean_at("home", 1.0));
  o.params[static_cast<std::size_t>(c->exe->param_index("targets"))] = tg;
  const runtime::RunResult r = runtime::run(*c->exe, o);
  REQUIRE(r.ok);
  const auto seq = runtime::leaves(*r.tree);
  REQUIRE(runtime::format_sequence(*c->exe, *r.tree) == "pick_far close place_left open home");
  const runtime::Trajectory traj = runtime::build_trajectory(*c->exe, *r.tree, 0.02);
  const report::Figure fig = report::run_figure(*c->exe, *r.tree, traj, "run");
  const std::vector<Path> paths =
      svg_readback::read_paths(report::render(fig, report::ImageFormat::svg));
  const size_t D = c->exe->dof_names.size();
  REQUIRE(fig.axes.size() == D);
  const std::vector<Path> fr = svg_readback::frames(paths, fig);
  REQUIRE(fr.size() == D);
  auto inside = [&](const Path& p) {
    return frame_of(fr, p.points[0].first, p.points[0].second) != nullptr;
  };
  for (const runtime::TreeNode* leaf : seq) {
    const int colour = c->library->index_of(c->exe->symbols[leaf->symbol].name);
    int lines = 0, bands = 0;
    for (const Path& p : paths) {
      lines += same(p.stroke, report::palette(colour)) && p.stroke_width == 1.6 && inside(p);
      bands += same(p.fill, report::palette(colour)) && p.fill_opacity < 0.5 && inside(p);
    }
    INFO(c->exe->symbols[leaf->symbol].name);
    CHECK(lines == static_cast<int>(D));
    // A band only where the primitive drives the DOF: a held DOF's band has zero width.
    CHECK(bands == static_cast<int>(c->exe->symbols[leaf->symbol].dofs.size()));
  }
  // Transitions: one dashed grey path per panel with a vertical segment per transition.
  int vline_panels = 0;
  size_t markers = 0;
  const report::Rgb grey = report::palette(-1);
  for (const Path& p : paths) {
    if (same(p.stroke, grey) && p.subpaths == static_cast<int>(seq.size()) - 1) ++vline_panels;
    if (same(p.fill, grey) && inside(p)) markers += static_cast<size_t>(p.subpaths);
  }
  CHECK(vline_panels == static_cast<int>(D));
  // Markers: every target, via point and kept goal (not the transition point or velocity),
  // once per DOF its primitive drives.
  size_t expected = 0;
  for (const runtime::TreeNode* leaf : seq)
    for (const runtime::Conditioning& k : leaf->terminal.conditionings)
      if (k.is_traversed() || k.label == "goal")
        expected += c->exe->symbols[leaf->symbol].dofs.size();
  CHECK(expected > 0);
  CHECK(markers == expected);
}
