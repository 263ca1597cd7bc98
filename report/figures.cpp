// SPDX-License-Identifier: Apache-2.0
// mpg's data as figures (report/): the library, psi_vel, the overlap, the induction posteriors
// and a run's trajectory, built as report::Figure values; plot.cpp draws them.
#include "report/figures.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "runtime/executable.hpp"
#include "runtime/promp/categories.hpp"
#include "runtime/promp/promp.hpp"
#include "runtime/runtime.hpp"

namespace mpg::report {

namespace {

// Per primitive: the categories it is assigned to (Eq. 8).
std::vector<std::vector<int>> library_categories(const promp::Library& lib) {
  std::vector<std::vector<int>> out;
  for (const auto& p : lib.primitives)
    out.push_back(promp::assign_categories(promp::psi_vel(p), lib.categories));
  return out;
}

// One DOF's panel: mean ± 2σ over phase of the primitives `members` (library indices).
Axes dof_panel(const promp::Library& lib, int dof, const std::vector<int>& members,
               const std::string& group) {
  Axes a;
  a.title = fmt::format("{} ({})", lib.dof_names[static_cast<size_t>(dof)], group);
  a.x_label = "phase z (1)";
  a.y_label = "position (DOF units)";
  a.x_range = std::pair{0.0, 1.0};
  for (int m : members) {
    const promp::ProMP& p = lib.primitives[static_cast<size_t>(m)];
    Series band{SeriesKind::band, "", m, {}, {}, {}, false, 1.0};
    Series mean{SeriesKind::line, p.name, m, {}, {}, {}, m >= 7, 1.6};  // 7 colours, then dashed
    for (int i = 0; i < kLibraryPhases; ++i) {
      const double z = static_cast<double>(i) / (kLibraryPhases - 1);
      const promp::Gaussian g = promp::position_distribution(p, z);
      const double mu = g.mean(dof), sd = std::sqrt(std::max(0.0, g.cov(dof, dof)));
      mean.x.push_back(z);
      mean.y.push_back(mu);
      band.x.push_back(z);
      band.y.push_back(mu + 2 * sd);
      band.y_low.push_back(mu - 2 * sd);
    }
    a.series.push_back(std::move(band));
    a.series.push_back(std::move(mean));
  }
  return a;
}

}  // namespace

Figure library_figure(const promp::Library& lib, const std::string& title) {
  Figure fig;
  fig.title = title;
  fig.panel_width = 220;
  fig.panel_height = 150;
  const auto cats = library_categories(lib);
  int widest = 1;
  for (size_t c = 0; c < lib.categories.size(); ++c) {
    std::vector<int> members;
    for (size_t p = 0; p < cats.size(); ++p)
      if (std::find(cats[p].begin(), cats[p].end(), static_cast<int>(c)) != cats[p].end())
        members.push_back(static_cast<int>(p));
    for (int d : lib.categories[c].dofs)
      fig.axes.push_back(dof_panel(lib, d, members, lib.categories[c].name));
    widest = std::max(widest, static_cast<int>(lib.categories[c].dofs.size()));
  }
  std::vector<int> loose;
  for (size_t p = 0; p < cats.size(); ++p)
    if (cats[p].empty()) loose.push_back(static_cast<int>(p));
  if (!loose.empty())
    for (int d = 0; d < static_cast<int>(lib.dof_names.size()); ++d)
      fig.axes.push_back(dof_panel(lib, d, loose, "no category"));
  fig.columns = std::min(widest, 4);
  return fig;
}

Figure psi_vel_figure(const promp::Library& lib, const std::string& title) {
  Figure fig;
  fig.title = title;
  fig.panel_height = 180;
  const int P = static_cast<int>(lib.primitives.size());
  std::vector<Eigen::VectorXd> psi;
  for (const auto& p : lib.primitives) psi.push_back(promp::psi_vel(p));
  for (const auto& c : lib.categories) {
    Axes a;
    a.title = fmt::format("category {}: threshold {:g} units/s", c.name, c.threshold);
    a.y_label = "psi_vel (units/s, Eq. 7)";
    a.x_label = "DOF";
    for (int d : c.dofs) a.x_categories.push_back(lib.dof_names[static_cast<size_t>(d)]);
    const double bar = 0.8 / P;
    for (int p = 0; p < P; ++p) {
      Series s{
          SeriesKind::bars, lib.primitives[static_cast<size_t>(p)].name, p, {}, {}, {}, false, bar};
      for (size_t k = 0; k < c.dofs.size(); ++k) {
        s.x.push_back(static_cast<double>(k) - 0.4 + bar * (p + 0.5));
        s.y.push_back(psi[static_cast<size_t>(p)](c.dofs[k]));
      }
      a.series.push_back(std::move(s));
    }
    a.series.push_back(
        {SeriesKind::hline, "threshold epsilon (Eq. 8)", -1, {}, {c.threshold}, {}, true, 1.5});
    fig.panel_width = std::max(fig.panel_width, 60.0 * c.dofs.size());
    fig.axes.push_back(std::move(a));
  }
  return fig;
}

Figure overlap_figure(const promp::Connectivity& rel, const std::vector<std::vector<int>>& demos,
                      const std::string& title) {
  Figure fig;
  fig.title = title;
  fig.columns = 2;
  const auto pairs = promp::demonstrated_pairs(demos, rel.categories);
  size_t widest = 1;
  for (size_t c = 0; c < rel.category_names.size(); ++c) {
    std::vector<int> members;
    for (size_t i = 0; i < rel.primitives.size(); ++i)
      if (std::find(rel.categories[i].begin(), rel.categories[i].end(), static_cast<int>(c)) !=
          rel.categories[i].end())
        members.push_back(static_cast<int>(i));
    if (members.empty()) continue;
    widest = std::max(widest, members.size());
    Heatmap m;
    m.rows = m.cols = static_cast<int>(members.size());
    m.value_label = "overlap (1)";
    m.mark = rel.epsilon;
    m.mark_label = fmt::format("epsilon {:.2f}", rel.epsilon);
    for (int i : members) {
      m.row_labels.push_back(rel.primitives[static_cast<size_t>(i)]);
      m.col_labels.push_back(rel.primitives[static_cast<size_t>(i)]);
      for (int j : members) {
        m.values.push_back(rel.overlap(i, j));
        m.outlined.push_back(std::find(pairs.begin(), pairs.end(), std::pair{i, j}) != pairs.end());
      }
    }
    Axes a;
    a.title = fmt::format("{}: from (rows) to (columns)", rel.category_names[c]);
    a.y_label = "";
    a.x_label = "outlined: demonstrated pairs";
    a.heatmap = std::move(m);
    fig.axes.push_back(std::move(a));
  }
  fig.panel_width = fig.panel_height = std::max(160.0, 48.0 * static_cast<double>(widest));
  fig.columns = std::max<int>(1, std::min<int>(2, static_cast<int>(fig.axes.size())));
  return fig;
}

Figure posterior_figure(const induce::InduceResult& result, induce::PriorKind prior,
                        const std::string& title) {
  using induce::PriorKind;
  Figure fig;
  fig.title = title;
  fig.columns = 2;
  fig.panel_width = 300;
  fig.panel_height = 140;
  const PriorKind order[] = {
      PriorKind::Description,      PriorKind::Marginal, PriorKind::GrammarPoisson,
      PriorKind::GeometricPoisson, PriorKind::Mdl,      PriorKind::PoissonMdl,
      PriorKind::AvgPoisson};
  const auto pi = static_cast<size_t>(prior);
  for (int panel = 0; panel <= static_cast<int>(std::size(order)); ++panel) {
    const bool lik = panel == static_cast<int>(std::size(order));
    Axes a;
    a.title = lik ? std::string("likelihood ln p(D|G)")
                  : fmt::format("posterior under {}", induce::prior_name(order[panel]));
    a.x_label = "accepted grammar (index in its chain)";
    a.y_label = lik ? "ln p(D|G) (nats)" : "ln p(D|G) + ln p(G) (nats)";
    Series best{SeriesKind::markers,
                fmt::format("best under {}", induce::prior_name(prior)),
                5,
                {},
                {},
                {},
                false,
                4.0};
    for (size_t c = 0; c < result.chains.size(); ++c) {
      const bool chosen = static_cast<int>(c) == result.best_chain;
      Series s{SeriesKind::line,
               fmt::format("chain {}{}", c, chosen ? " (chosen)" : ""),
               static_cast<int>(c) % 7 == 5 ? 6 : static_cast<int>(c),
               {},
               {},
               {},
               false,
               chosen ? 2.2 : 1.0};
      double top = -INFINITY;
      for (const induce::TraceRow& r : result.chains[c].trace) {
        if (!r.accepted || !r.valid || r.phase != induce::TracePhase::Mcmc) continue;
        const double y =
            r.log_likelihood + (lik ? 0.0 : r.log_priors[static_cast<size_t>(order[panel])]);
        s.x.push_back(static_cast<double>(s.x.size()));
        s.y.push_back(y);
        const double score = r.log_likelihood + r.log_priors[pi];
        if (chosen && score > top) {
          top = score;
          best.x = {s.x.back()};
          best.y = {y};
        }
      }
      a.series.push_back(std::move(s));
    }
    if (!best.x.empty()) a.series.push_back(std::move(best));
    fig.axes.push_back(std::move(a));
  }
  return fig;
}

Figure run_figure(const runtime::Executable& exe, const runtime::TreeNode& tree,
                  const runtime::Trajectory& traj, const std::string& title) {
  Figure fig;
  fig.title = title;
  fig.columns = 2;
  fig.panel_width = 360;
  fig.panel_height = 150;
  const std::vector<const runtime::TreeNode*> seq = runtime::leaves(tree);
  const auto D = static_cast<int>(exe.dof_names.size());
  for (int d = 0; d < D; ++d) {
    Axes a;
    a.title = exe.dof_names[static_cast<size_t>(d)];
    a.x_label = "time t (s)";
    a.y_label = "position (DOF units)";
    for (size_t k = 0; k < seq.size(); ++k) {
      const std::string& name = exe.symbols[seq[k]->symbol].name;
      const int colour = exe.library ? exe.library->index_of(name) : static_cast<int>(k);
      Series band{SeriesKind::band, "", colour, {}, {}, {}, false, 1.0};
      Series mean{SeriesKind::line, name, colour, {}, {}, {}, colour >= 7, 1.6};
      for (size_t i = 0; i < traj.t.size(); ++i) {
        if (traj.segment[i] != static_cast<int>(k)) continue;
        const auto r = static_cast<Eigen::Index>(i);
        mean.x.push_back(traj.t[i]);
        mean.y.push_back(traj.mean(r, d));
        band.x.push_back(traj.t[i]);
        band.y.push_back(traj.mean(r, d) + 2 * traj.sigma(r, d));
        band.y_low.push_back(traj.mean(r, d) - 2 * traj.sigma(r, d));
      }
      a.series.push_back(std::move(band));
      a.series.push_back(std::move(mean));
    }
    Series marks{SeriesKind::markers, "target / via point", -1, {}, {}, {}, false, 3.5};
    for (size_t k = 0; k < seq.size() && k < traj.segment_start.size(); ++k) {
      const runtime::TerminalState& ts = seq[k]->terminal;
      const std::vector<int>& driven = exe.symbols[seq[k]->symbol].dofs;
      if (!driven.empty() && std::find(driven.begin(), driven.end(), d) == driven.end()) continue;
      const double duration = ts.promp ? ts.promp->duration : 0.0;
      for (const runtime::Conditioning& c : ts.conditionings) {
        if (c.label == "transition" || c.label == "transition_velocity" || c.point.size() <= d)
          continue;
        marks.x.push_back(traj.segment_start[k] + (c.phase - ts.phase0) * duration);
        marks.y.push_back(c.point(d));
      }
    }
    if (!marks.x.empty()) a.series.push_back(std::move(marks));
    Series cuts{SeriesKind::vline, "transition", -1, {}, {}, {}, true, 1.0};
    for (size_t k = 1; k < traj.segment_start.size(); ++k) cuts.x.push_back(traj.segment_start[k]);
    if (!cuts.x.empty()) a.series.push_back(std::move(cuts));
    a.x_range = std::pair{0.0, std::max(traj.duration, 1e-9)};
    fig.axes.push_back(std::move(a));
  }
  return fig;
}

}  // namespace mpg::report
