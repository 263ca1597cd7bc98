// SPDX-License-Identifier: Apache-2.0
// The search of the probabilistic segmentation (runtime/promp/): k-means++ starts on segment
// features, the hard EM (M-step from cached Eq. 2 fits, exactly pruned Viterbi E-step) and the
// split-merge moves that leave its local optima.
#include "runtime/promp/segmentation_em.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "util/threads.hpp"

namespace mpg::promp {

namespace seg = segmentation_detail;

namespace segmentation_detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kKmeansStarts = 10;  // k-means++ runs per EM start, the lowest inertia kept

// k-means++ seeding and Lloyd iterations on the rows of X; labels in 0..K-1.
std::vector<int> kmeans(const Eigen::MatrixXd& X, int K, std::mt19937_64& rng, double& inertia) {
  const Eigen::Index N = X.rows();
  Eigen::MatrixXd C(K, X.cols());
  C.row(0) = X.row(static_cast<Eigen::Index>(uniform01(rng) * static_cast<double>(N)));
  Eigen::VectorXd d2 = (X.rowwise() - C.row(0)).rowwise().squaredNorm();
  for (int k = 1; k < K; ++k) {
    const double total = d2.sum();
    Eigen::Index pick = N - 1;
    if (total > 0.0) {
      double u = uniform01(rng) * total;
      for (Eigen::Index i = 0; i < N; ++i) {
        u -= d2(i);
        if (u < 0.0) {
          pick = i;
          break;
        }
      }
    } else {
      pick = static_cast<Eigen::Index>(uniform01(rng) * static_cast<double>(N));
    }
    C.row(k) = X.row(pick);
    d2 = d2.cwiseMin((X.rowwise() - C.row(k)).rowwise().squaredNorm());
  }
  std::vector<int> label(static_cast<size_t>(N), 0);
  for (int iter = 0; iter < 50; ++iter) {
    bool changed = false;
    inertia = 0.0;
    for (Eigen::Index i = 0; i < N; ++i) {
      Eigen::Index best = 0;
      const double d = (C.rowwise() - X.row(i)).rowwise().squaredNorm().minCoeff(&best);
      inertia += d;
      if (label[static_cast<size_t>(i)] != static_cast<int>(best)) changed = true;
      label[static_cast<size_t>(i)] = static_cast<int>(best);
    }
    if (!changed && iter > 0) break;
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(K, X.cols());
    Eigen::VectorXd count = Eigen::VectorXd::Zero(K);
    for (Eigen::Index i = 0; i < N; ++i) {
      sum.row(label[static_cast<size_t>(i)]) += X.row(i);
      count(label[static_cast<size_t>(i)]) += 1.0;
    }
    for (int k = 0; k < K; ++k)
      if (count(k) > 0) C.row(k) = sum.row(k) / count(k);
  }
  return label;
}

// Clustering features of a segment, each DOF divided by its scale: the positions at phases
// 0.85, 0.925 and 1 (where a primitive is going, not where the previous one left it) and the
// displacement from its start (what it moves: close and open differ only there).
Eigen::RowVectorXd features(const seg::Prepared& rec, Eigen::Index a, Eigen::Index b,
                            const Eigen::VectorXd& scale) {
  const Eigen::Index D = rec.demo->positions.cols();
  Eigen::RowVectorXd f(4 * D);
  const double zs[3] = {0.85, 0.925, 1.0};
  for (int i = 0; i < 3; ++i) {
    const Eigen::RowVectorXd q = seg::interpolate(*rec.demo, a, b, zs[i]);
    f.segment(i * D, D) = q.array() / scale.transpose().array();
  }
  const Eigen::RowVectorXd move = rec.demo->positions.row(b) - rec.demo->positions.row(a);
  f.segment(3 * D, D) = move.array() / scale.transpose().array();
  return f;
}

// The best segmentation of recording r over its candidates given the models (Viterbi over
// boundaries and labels). Scores are pruned exactly (bounded_score): ties keep the first
// (span, label) in the loop's order, as without pruning.
void best_path(const seg::Context& ctx, const std::vector<seg::Model>& models, size_t r,
               std::vector<Eigen::Index>& b, std::vector<int>& l, double& log_likelihood) {
  const size_t S = static_cast<size_t>(ctx.options->max_span);
  const seg::Prepared& rec = ctx.recs[r];
  const size_t C = rec.cand.size();
  std::vector<double> best(C, -kInf);
  std::vector<size_t> from(C, 0);
  std::vector<int> lab(C, 0);
  best[0] = 0.0;
  for (size_t j = 1; j < C; ++j) {
    for (size_t i = j - 1, span = 1; span <= S; --i, ++span) {
      const double dur = rec.demo->time(rec.cand[j]) - rec.demo->time(rec.cand[i]);
      if (span > 1 && dur > ctx.options->max_duration) break;
      if (best[i] > -kInf) {
        for (size_t k = 0; k < models.size(); ++k) {
          const double v =
              best[i] + seg::bounded_score(ctx, models[k], r, i, span, best[i], best[j]);
          if (v > best[j]) {
            best[j] = v;
            from[j] = i;
            lab[j] = static_cast<int>(k);
          }
        }
      }
      if (i == 0) break;
    }
  }
  b = {rec.cand[C - 1]};
  l.clear();
  for (size_t j = C - 1; j > 0; j = from[j]) {
    b.push_back(rec.cand[from[j]]);
    l.push_back(lab[j]);
  }
  std::reverse(b.begin(), b.end());
  std::reverse(l.begin(), l.end());
  log_likelihood = best[C - 1];
}

}  // namespace

double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// The initial segmentation (deep minima) labelled by k-means on the features.
Solution initial_solution(const seg::Context& ctx, int K, std::mt19937_64& rng) {
  Solution s;
  std::vector<Eigen::RowVectorXd> rows;
  for (const seg::Prepared& rec : ctx.recs) {
    std::vector<Eigen::Index> b;
    for (size_t c = 0; c < rec.cand.size(); ++c)
      if (rec.deep[c]) b.push_back(rec.cand[c]);
    for (size_t i = 0; i + 1 < b.size(); ++i)
      rows.push_back(features(rec, b[i], b[i + 1], ctx.scale));
    s.bounds.push_back(std::move(b));
  }
  Eigen::MatrixXd X(static_cast<Eigen::Index>(rows.size()), rows.front().size());
  for (size_t i = 0; i < rows.size(); ++i) X.row(static_cast<Eigen::Index>(i)) = rows[i];
  // The best of kKmeansStarts k-means++ runs by inertia.
  std::vector<int> lab;
  double best_inertia = kInf;
  for (int run = 0; run < kKmeansStarts; ++run) {
    double inertia = 0.0;
    std::vector<int> l = kmeans(X, K, rng, inertia);
    if (inertia < best_inertia) {
      best_inertia = inertia;
      lab = std::move(l);
    }
  }
  size_t at = 0;
  for (const auto& b : s.bounds) {
    std::vector<int> l;
    for (size_t i = 0; i + 1 < b.size(); ++i) l.push_back(lab[at++]);
    s.labels.push_back(std::move(l));
  }
  s.segments = static_cast<int>(at);
  return s;
}

// A start for K labels from the solution for K - 1: label `victim` split in two by 2-means on
// the clustering features of its segments.
Solution split_solution(const seg::Context& ctx, const Solution& prev, int victim, int K,
                        std::mt19937_64& rng) {
  Solution s = prev;
  std::vector<std::pair<size_t, size_t>> mem;
  std::vector<Eigen::RowVectorXd> rows;
  for (size_t r = 0; r < s.labels.size(); ++r)
    for (size_t i = 0; i < s.labels[r].size(); ++i)
      if (s.labels[r][i] == victim) {
        mem.emplace_back(r, i);
        rows.push_back(features(ctx.recs[r], s.bounds[r][i], s.bounds[r][i + 1], ctx.scale));
      }
  Eigen::MatrixXd X(static_cast<Eigen::Index>(rows.size()), rows.front().size());
  for (size_t i = 0; i < rows.size(); ++i) X.row(static_cast<Eigen::Index>(i)) = rows[i];
  double inertia = 0.0;
  const std::vector<int> lab = kmeans(X, 2, rng, inertia);
  for (size_t j = 0; j < mem.size(); ++j)
    if (lab[j] == 1) s.labels[mem[j].first][mem[j].second] = K - 1;
  return s;
}

// The labels of `s` with at least two segments, worst explained first (mean score per sample
// under their own model).
std::vector<int> split_victims(const seg::Context& ctx, const Solution& s,
                               const std::vector<seg::Model>& models) {
  const size_t K = models.size();
  std::vector<double> score(K, 0.0), samples(K, 0.0);
  std::vector<int> count(K, 0);
  for (size_t r = 0; r < s.labels.size(); ++r)
    for (size_t i = 0; i < s.labels[r].size(); ++i) {
      const auto k = static_cast<size_t>(s.labels[r][i]);
      score[k] += seg::segment_score(ctx, models[k], r, s.bounds[r][i], s.bounds[r][i + 1], false);
      samples[k] += static_cast<double>(s.bounds[r][i + 1] - s.bounds[r][i]);
      ++count[k];
    }
  std::vector<int> order;
  for (size_t k = 0; k < K; ++k)
    if (count[k] >= 2) order.push_back(static_cast<int>(k));
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return score[static_cast<size_t>(a)] / samples[static_cast<size_t>(a)] <
           score[static_cast<size_t>(b)] / samples[static_cast<size_t>(b)];
  });
  return order;
}

// The Eq. 2 fit of segment i of recording r of `s`. The EM's boundaries are always candidates:
// a segment within max_span candidates (and max_duration) has its fit cached; a longer one (an
// initial deep-minimum segment may span more) is fitted here, into `own`.
const DemoFit& segment_fit(const seg::Context& ctx, const Solution& s, size_t r, size_t i,
                           DemoFit& own) {
  const seg::Prepared& rec = ctx.recs[r];
  const auto first = std::lower_bound(rec.cand.begin(), rec.cand.end(), s.bounds[r][i]);
  const auto last = std::lower_bound(first, rec.cand.end(), s.bounds[r][i + 1]);
  const auto c = static_cast<size_t>(first - rec.cand.begin());
  const auto span = static_cast<size_t>(last - first);
  const auto S = static_cast<size_t>(ctx.options->max_span);
  if (span <= S && rec.fits[c * S + span - 1].samples > 0) return rec.fits[c * S + span - 1];
  own = fit_demonstration(seg::slice(*rec.demo, s.bounds[r][i], s.bounds[r][i + 1]),
                          ctx.options->learn);
  return own;
}

// The M-step: one model per label from the segments of `s`. An empty label takes the segment
// that its current model explains worst (deterministic). False when no label can spare one.
bool m_step(const seg::Context& ctx, Solution& s, int K, std::vector<seg::Model>& models) {
  std::vector<std::vector<std::pair<size_t, size_t>>> members(static_cast<size_t>(K));
  for (size_t r = 0; r < s.labels.size(); ++r)
    for (size_t i = 0; i < s.labels[r].size(); ++i)
      members[static_cast<size_t>(s.labels[r][i])].emplace_back(r, i);
  for (int k = 0; k < K; ++k) {
    if (!members[static_cast<size_t>(k)].empty()) continue;
    // Steal the worst-explained segment from a label with more than one member.
    double worst = kInf;
    std::pair<size_t, size_t> pick{0, 0};
    bool found = false;
    for (size_t r = 0; r < s.labels.size(); ++r) {
      for (size_t i = 0; i < s.labels[r].size(); ++i) {
        const int l = s.labels[r][i];
        if (members[static_cast<size_t>(l)].size() < 2) continue;
        const double v = models.empty()
                             ? 0.0
                             : seg::segment_score(ctx, models[static_cast<size_t>(l)], r,
                                                  s.bounds[r][i], s.bounds[r][i + 1], false);
        if (v < worst) {
          worst = v;
          pick = {r, i};
          found = true;
        }
      }
    }
    if (!found) return false;
    auto& from = members[static_cast<size_t>(s.labels[pick.first][pick.second])];
    from.erase(std::find(from.begin(), from.end(), pick));
    s.labels[pick.first][pick.second] = k;
    members[static_cast<size_t>(k)].push_back(pick);
  }
  models.assign(static_cast<size_t>(K), {});
  parallel_for(static_cast<unsigned>(K), [&](unsigned k) {
    std::vector<DemoFit> own(members[k].size());
    std::vector<const DemoFit*> fits;
    fits.reserve(members[k].size());
    for (size_t j = 0; j < members[k].size(); ++j)
      fits.push_back(&segment_fit(ctx, s, members[k][j].first, members[k][j].second, own[j]));
    seg::fit_model(ctx, fits, static_cast<double>(fits.size()) / s.segments, models[k]);
  });
  return true;
}

// The E-step: every recording's best segmentation (one task per recording), the total summed in
// recording order.
Solution e_step(const seg::Context& ctx, const std::vector<seg::Model>& models) {
  Solution s;
  const size_t R = ctx.recs.size();
  s.bounds.resize(R);
  s.labels.resize(R);
  std::vector<double> ll(R, 0.0);
  parallel_for(static_cast<unsigned>(R),
               [&](unsigned r) { best_path(ctx, models, r, s.bounds[r], s.labels[r], ll[r]); });
  s.log_likelihood = 0.0;
  for (size_t r = 0; r < R; ++r) {
    s.log_likelihood += ll[r];
    s.segments += static_cast<int>(s.labels[r].size());
  }
  return s;
}

// Hard EM from `s` until the segmentation repeats; returns the last E-step's solution.
Solution hard_em(const seg::Context& ctx, Solution s, int K, std::vector<seg::Model>& models) {
  models.clear();
  for (int it = 0; it < ctx.options->iterations; ++it) {
    if (!m_step(ctx, s, K, models)) return Solution{};
    Solution next = e_step(ctx, models);
    const bool same = next == s;
    s = std::move(next);
    if (same) break;
  }
  return s;
}

// Moves every interior boundary within +-radius samples to where its two segments, with their

namespace {

// The score of the segment a..b of recording r under `model` without ln pi: the cached
// resampled candidate segment when a and b are candidates within max_span, else resampled here.
double segment_fit_score(const seg::Context& ctx, const seg::Model& model, size_t r, Eigen::Index a,
                         Eigen::Index b) {
  const seg::Prepared& rec = ctx.recs[r];
  const auto first = std::lower_bound(rec.cand.begin(), rec.cand.end(), a);
  const auto last = std::lower_bound(first, rec.cand.end(), b);
  const auto c = static_cast<size_t>(first - rec.cand.begin());
  const auto span = static_cast<size_t>(last - first);
  const auto S = static_cast<size_t>(ctx.options->max_span);
  if (last != rec.cand.end() && *first == a && *last == b && span >= 1 && span <= S &&
      rec.resampled[c * S + span - 1].size() > 0)
    return seg::bounded_score(ctx, model, r, c, span, 0.0, -kInf) - model.log_pi;
  return seg::segment_score(ctx, model, r, a, b, false);
}

// Every segment of `s` (in recording order) scored under every model, without ln pi: N_seg x K.
Eigen::MatrixXd cross_scores(const seg::Context& ctx, const Solution& s,
                             const std::vector<seg::Model>& models) {
  std::vector<size_t> offset(s.labels.size() + 1, 0);
  for (size_t r = 0; r < s.labels.size(); ++r) offset[r + 1] = offset[r] + s.labels[r].size();
  Eigen::MatrixXd score(static_cast<Eigen::Index>(offset.back()),
                        static_cast<Eigen::Index>(models.size()));
  parallel_for(static_cast<unsigned>(s.labels.size()), [&](unsigned r) {
    for (size_t i = 0; i < s.labels[r].size(); ++i)
      for (size_t k = 0; k < models.size(); ++k)
        score(static_cast<Eigen::Index>(offset[r] + i), static_cast<Eigen::Index>(k)) =
            segment_fit_score(ctx, models[k], r, s.bounds[r][i], s.bounds[r][i + 1]);
  });
  return score;
}

// A proposed split of one label: which of its segments (in recording order) go to the new
// half, and the predicted gain of the split.
struct SplitProposal {
  int label = 0;
  std::vector<char> moves;  // per segment of the label: 1 = to the new label
  double gain = -kInf;      // nats
};

// The split of label k by 2-means on its segments' features (the best of kKmeansStarts runs),
// and its predicted gain: the halves' models (M-step on each) score their segments, against the
// label's own model. -inf when a half has fewer than two segments.
SplitProposal propose_split(const seg::Context& ctx, const Solution& s, int k,
                            const Eigen::MatrixXd& score, std::mt19937_64& rng) {
  SplitProposal p;
  p.label = k;
  std::vector<std::pair<size_t, size_t>> mem;
  std::vector<Eigen::Index> rows;
  std::vector<Eigen::RowVectorXd> f;
  Eigen::Index at = 0;
  for (size_t r = 0; r < s.labels.size(); ++r)
    for (size_t i = 0; i < s.labels[r].size(); ++i, ++at)
      if (s.labels[r][i] == k) {
        mem.emplace_back(r, i);
        rows.push_back(at);
        f.push_back(features(ctx.recs[r], s.bounds[r][i], s.bounds[r][i + 1], ctx.scale));
      }
  if (mem.size() < 4) return p;
  Eigen::MatrixXd X(static_cast<Eigen::Index>(f.size()), f.front().size());
  for (size_t i = 0; i < f.size(); ++i) X.row(static_cast<Eigen::Index>(i)) = f[i];
  std::vector<int> lab;
  double best_inertia = kInf;
  for (int run = 0; run < kKmeansStarts; ++run) {
    double inertia = 0.0;
    std::vector<int> l = kmeans(X, 2, rng, inertia);
    if (inertia < best_inertia) {
      best_inertia = inertia;
      lab = std::move(l);
    }
  }
  p.moves.assign(lab.begin(), lab.end());
  double own = 0.0;
  std::vector<const DemoFit*> half[2];
  std::vector<DemoFit> keep(mem.size());
  for (size_t j = 0; j < mem.size(); ++j) {
    own += score(rows[j], k);
    half[lab[j]].push_back(&segment_fit(ctx, s, mem[j].first, mem[j].second, keep[j]));
  }
  if (half[0].size() < 2 || half[1].size() < 2) return p;
  seg::Model m[2];
  for (int h = 0; h < 2; ++h) seg::fit_model(ctx, half[h], 1.0, m[h]);
  double split = 0.0;
  for (size_t j = 0; j < mem.size(); ++j)
    split += segment_fit_score(ctx, m[lab[j]], mem[j].first, s.bounds[mem[j].first][mem[j].second],
                               s.bounds[mem[j].first][mem[j].second + 1]);
  p.gain = split - own;
  return p;
}

// The predicted loss of merging labels i and j (nats, >= 0 when each model explains its own
// segments best): the cheaper of scoring j's segments by i's model and i's by j's.
double merge_cost(const Solution& s, const Eigen::MatrixXd& score, int i, int j) {
  double i_takes = 0.0, j_takes = 0.0;
  Eigen::Index at = 0;
  for (const auto& row : s.labels)
    for (int l : row) {
      if (l == j) i_takes += score(at, j) - score(at, i);
      if (l == i) j_takes += score(at, i) - score(at, j);
      ++at;
    }
  return std::min(i_takes, j_takes);
}

// A split-merge proposal: merge labels i and j (into i), split label k (its moved half into j).
struct Move {
  int i = 0, j = 0;
  const SplitProposal* split = nullptr;
  double gain = 0.0;  // predicted, nats
};

// The start of a move: the labels of `s` with i and j merged and k split into k and j.
Solution apply_move(const Solution& s, const Move& m) {
  Solution t = s;
  size_t at = 0;
  for (auto& row : t.labels)
    for (int& l : row)
      if (l == m.j) l = m.i;
  for (auto& row : t.labels)
    for (int& l : row)
      if (l == m.split->label && m.split->moves[at++]) l = m.j;
  t.log_likelihood = -kInf;
  return t;
}

// The moves to try on `s`, best predicted gain first: every pair of the `kMerges` cheapest
// merges and the `kSplits` best splits (of a third label), at most `candidates`.
std::vector<Move> moves_of(const std::vector<SplitProposal>& splits,
                           const std::vector<std::pair<double, std::pair<int, int>>>& merges,
                           int candidates) {
  constexpr size_t kMerges = 4, kSplits = 4;
  std::vector<Move> out;
  for (size_t a = 0; a < merges.size() && a < kMerges; ++a)
    for (size_t b = 0, used = 0; b < splits.size() && used < kSplits; ++b) {
      const SplitProposal& sp = splits[b];
      if (!(sp.gain > -kInf)) break;
      const auto [i, j] = merges[a].second;
      if (sp.label == i || sp.label == j) continue;
      ++used;
      out.push_back({i, j, &sp, sp.gain - merges[a].first});
    }
  std::stable_sort(out.begin(), out.end(),
                   [](const Move& x, const Move& y) { return x.gain > y.gain; });
  if (out.size() > static_cast<size_t>(candidates)) out.resize(static_cast<size_t>(candidates));
  return out;
}

}  // namespace

double solution_log_likelihood(const Context& ctx, const Solution& s,
                               const std::vector<Model>& models) {
  std::vector<double> ll(s.labels.size(), 0.0);
  parallel_for(static_cast<unsigned>(s.labels.size()), [&](unsigned r) {
    for (size_t i = 0; i < s.labels[r].size(); ++i) {
      const Model& m = models[static_cast<size_t>(s.labels[r][i])];
      ll[r] += segment_fit_score(ctx, m, r, s.bounds[r][i], s.bounds[r][i + 1]) + m.log_pi;
    }
  });
  double sum = 0.0;
  for (double v : ll) sum += v;
  return sum;
}

Solution best_merge(const Context& ctx, const Solution& s, const std::vector<Model>& models,
                    int candidates, std::vector<Model>& out_models) {
  const int K = static_cast<int>(models.size()) - 1;
  out_models.clear();
  Solution best;
  if (K < 1) return best;
  const Eigen::MatrixXd score = cross_scores(ctx, s, models);
  std::vector<std::pair<double, std::pair<int, int>>> merges;
  for (int i = 0; i <= K; ++i)
    for (int j = i + 1; j <= K; ++j) merges.push_back({merge_cost(s, score, i, j), {i, j}});
  std::stable_sort(merges.begin(), merges.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t c = 0; c < merges.size() && c < static_cast<size_t>(candidates); ++c) {
    const auto [i, j] = merges[c].second;
    Solution start = s;
    for (auto& row : start.labels)
      for (int& l : row) l = l == j ? i : l > j ? l - 1 : l;
    std::vector<Model> m;
    Solution t = hard_em(ctx, std::move(start), K, m);
    if (!m.empty() && t.log_likelihood > best.log_likelihood) {
      best = std::move(t);
      out_models = std::move(m);
    }
  }
  return best;
}

int split_merge(const Context& ctx, Solution& s, std::vector<Model>& models, int K, int candidates,
                int rounds, std::mt19937_64& rng) {
  if (K < 3 || candidates < 1) return 0;
  int accepted = 0;
  while (accepted < rounds) {
    const Eigen::MatrixXd score = cross_scores(ctx, s, models);
    std::vector<SplitProposal> splits;
    splits.reserve(static_cast<size_t>(K));
    for (int k = 0; k < K; ++k) splits.push_back(propose_split(ctx, s, k, score, rng));
    std::stable_sort(
        splits.begin(), splits.end(),
        [](const SplitProposal& a, const SplitProposal& b) { return a.gain > b.gain; });
    std::vector<std::pair<double, std::pair<int, int>>> merges;
    for (int i = 0; i < K; ++i)
      for (int j = i + 1; j < K; ++j) merges.push_back({merge_cost(s, score, i, j), {i, j}});
    std::stable_sort(merges.begin(), merges.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    bool improved = false;
    for (const Move& m : moves_of(splits, merges, candidates)) {
      std::vector<Model> t_models;
      Solution t = hard_em(ctx, apply_move(s, m), K, t_models);
      if (!t_models.empty() && t.log_likelihood > s.log_likelihood) {
        s = std::move(t);
        models = std::move(t_models);
        improved = true;
        break;
      }
    }
    if (!improved) break;
    ++accepted;
  }
  return accepted;
}

}  // namespace segmentation_detail

}  // namespace mpg::promp
