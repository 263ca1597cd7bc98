// SPDX-License-Identifier: Apache-2.0
// Probabilistic segmentation (runtime/promp/): speed-minimum candidates, hard EM over boundaries
// and labels with ProMP likelihoods (Eq. 5) per K, the K criteria (BIC on the tempered, the exact
// or the tied density, or the NIW evidence), local boundary refinement.
#include "runtime/promp/segmentation.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "runtime/promp/segmentation_model.hpp"
#include "util/threads.hpp"

namespace mpg::promp {

namespace seg = segmentation_detail;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kKmeansStarts = 10;  // k-means++ runs per EM start, the lowest inertia kept

// One segmentation of every recording: boundaries (sample indices) and labels.
struct Solution {
  std::vector<std::vector<Eigen::Index>> bounds;
  std::vector<std::vector<int>> labels;
  double log_likelihood = -kInf;
  int segments = 0;
  friend bool operator==(const Solution& a, const Solution& b) {
    return a.bounds == b.bounds && a.labels == b.labels;
  }
};

// Uniform in [0, 1) from 53 bits of one output: the same on every standard library.
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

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
// labels, score best (two sweeps).
void refine(const seg::Context& ctx, Solution& s, const std::vector<seg::Model>& models) {
  for (int sweep = 0; sweep < 2; ++sweep) {
    for (size_t r = 0; r < s.bounds.size(); ++r) {
      auto& b = s.bounds[r];
      const Eigen::Index R = ctx.recs[r].radius;
      for (size_t i = 1; i + 1 < b.size(); ++i) {
        const seg::Model& left = models[static_cast<size_t>(s.labels[r][i - 1])];
        const seg::Model& right = models[static_cast<size_t>(s.labels[r][i])];
        Eigen::Index best_at = b[i];
        double best = -kInf;
        for (Eigen::Index x = std::max(b[i - 1] + 2, b[i] - R);
             x <= std::min(b[i + 1] - 2, b[i] + R); ++x) {
          const double v = seg::segment_score(ctx, left, r, b[i - 1], x, true) +
                           seg::segment_score(ctx, right, r, x, b[i + 1], true);
          if (v > best) {
            best = v;
            best_at = x;
          }
        }
        b[i] = best_at;
      }
    }
  }
}

// The exact log-likelihoods of `s` under `models` and under `tied` (exact_score): every segment's
// statistics computed once and scored under both (one task per recording, summed in recording
// order).
std::pair<double, double> exact_log_likelihoods(const seg::Context& ctx, const Solution& s,
                                                const std::vector<seg::Model>& models,
                                                const std::vector<seg::Model>& tied) {
  std::vector<std::pair<double, double>> ll(s.labels.size(), {0.0, 0.0});
  parallel_for(static_cast<unsigned>(s.labels.size()), [&](unsigned r) {
    for (size_t i = 0; i < s.labels[r].size(); ++i) {
      const seg::SegmentStats st = seg::segment_stats(*ctx.recs[r].demo, s.bounds[r][i],
                                                      s.bounds[r][i + 1], ctx.options->learn.basis);
      const auto k = static_cast<size_t>(s.labels[r][i]);
      ll[r].first += seg::exact_score(ctx, models[k], st);
      ll[r].second += seg::exact_score(ctx, tied[k], st);
    }
  });
  std::pair<double, double> sum{0.0, 0.0};
  for (const auto& v : ll) {
    sum.first += v.first;
    sum.second += v.second;
  }
  return sum;
}

// The models of `models` with one covariance for all labels: per DOF the count-weighted mean
// of the labels' Sigma_w,dd and Sigma_obs,dd; each label keeps its mean, duration and weight.
std::vector<seg::Model> tied_models(const Solution& s, const std::vector<seg::Model>& models) {
  std::vector<double> count(models.size(), 0.0);
  double total = 0.0;
  for (const auto& row : s.labels)
    for (int l : row) {
      count[static_cast<size_t>(l)] += 1.0;
      total += 1.0;
    }
  const size_t D = models.front().chol_w.size();
  std::vector<Eigen::MatrixXd> pooled(D);
  Eigen::VectorXd obs = Eigen::VectorXd::Zero(models.front().sigma_obs.size());
  for (size_t d = 0; d < D; ++d) {
    pooled[d] =
        Eigen::MatrixXd::Zero(models.front().chol_w[d].rows(), models.front().chol_w[d].cols());
    for (size_t k = 0; k < models.size(); ++k)
      pooled[d] += count[k] / total * models[k].chol_w[d] * models[k].chol_w[d].transpose();
  }
  for (size_t k = 0; k < models.size(); ++k) obs += count[k] / total * models[k].sigma_obs;
  std::vector<seg::Model> tied = models;
  for (size_t d = 0; d < D; ++d) {
    const Eigen::MatrixXd L = pooled[d].llt().matrixL().toDenseMatrix();
    for (seg::Model& m : tied) m.chol_w[d] = L;
  }
  for (seg::Model& m : tied) m.sigma_obs = obs;
  return tied;
}

// BIC = -2 ln L + p K ln N_seg, N_seg segments, p the parameters of one label: with the tempered
// likelihood p = D n + D n (D n + 1) / 2 + 3 (mu_w, the full Sigma_w, the duration's mean and
// spread, pi); with the exact density per DOF block p = D (n + n (n + 1) / 2 + 1) + 3 (mu_w,d,
// Sigma_w,dd and Sigma_obs,dd per DOF); tied p = D n + 3 (the shared covariance is the same
// count for every K).
double bic(const seg::Context& ctx, SegmentationOptions::KCriterion criterion,
           double log_likelihood, int segments, int K) {
  using C = SegmentationOptions::KCriterion;
  const double D = static_cast<double>(ctx.D), n = ctx.options->learn.basis.n;
  const double p = criterion == C::TemperedBic ? D * n + D * n * (D * n + 1.0) / 2.0 + 3.0
                   : criterion == C::TiedBic   ? D * n + 3.0
                                               : D * (n + n * (n + 1.0) / 2.0 + 1.0) + 3.0;
  return -2.0 * log_likelihood + p * K * std::log(static_cast<double>(std::max(segments, 2)));
}

// The hyperparameters of the evidence, per DOF d (docs/segmentation.md, "Choosing K"): the
// mean mu0_d and covariance Psi0_d of the Eq. 2 weights of every initial (deep-minimum) segment,
// so the same for every K; nu0 = n + 2 (E[Sigma] = Lambda0 = prior_scale Psi0_d), kappa0 = 0.01.
struct EvidencePrior {
  std::vector<Eigen::VectorXd> mu0;
  std::vector<Eigen::MatrixXd> Lambda0;
  Eigen::VectorXd phi0;  // the basis at phase 0: the start tau_0,d = phi0^T w_d
  double dur_mu0 = 1.0, dur_Lambda0 = 1.0;
};

constexpr double kKappa0 = 0.01;

// The fits of the segments of `s`, by label, and their durations.
void label_fits(const seg::Context& ctx, const Solution& s, int K,
                std::vector<std::vector<DemoFit>>& fits) {
  fits.assign(static_cast<size_t>(K), {});
  for (size_t r = 0; r < s.labels.size(); ++r)
    for (size_t i = 0; i < s.labels[r].size(); ++i) {
      DemoFit own;
      fits[static_cast<size_t>(s.labels[r][i])].push_back(segment_fit(ctx, s, r, i, own));
    }
}

EvidencePrior evidence_prior(const seg::Context& ctx) {
  Solution s;
  for (const seg::Prepared& rec : ctx.recs) {
    std::vector<Eigen::Index> b;
    for (size_t c = 0; c < rec.cand.size(); ++c)
      if (rec.deep[c]) b.push_back(rec.cand[c]);
    s.labels.emplace_back(b.size() - 1, 0);
    s.bounds.push_back(std::move(b));
  }
  std::vector<std::vector<DemoFit>> fits;
  label_fits(ctx, s, 1, fits);
  const std::vector<DemoFit>& all = fits.front();
  const Eigen::Index n = ctx.options->learn.basis.n, N = static_cast<Eigen::Index>(all.size());
  EvidencePrior p;
  p.phi0.resize(n);
  basis_values(ctx.options->learn.basis, 0.0, p.phi0);
  Eigen::VectorXd dur(N);
  for (Eigen::Index i = 0; i < N; ++i) dur(i) = all[static_cast<size_t>(i)].duration;
  p.dur_mu0 = dur.mean();
  p.dur_Lambda0 = std::max((dur.array() - p.dur_mu0).square().sum() / static_cast<double>(N), 1e-6);
  for (Eigen::Index d = 0; d < ctx.D; ++d) {
    Eigen::MatrixXd X(n, N);
    for (Eigen::Index i = 0; i < N; ++i) X.col(i) = all[static_cast<size_t>(i)].w.segment(d * n, n);
    const Eigen::VectorXd mu0 = X.rowwise().mean();
    const Eigen::MatrixXd c = X.colwise() - mu0;
    Eigen::MatrixXd Psi_0 = c * c.transpose() / static_cast<double>(std::max<Eigen::Index>(N, 1));
    Psi_0.diagonal().array() += 1e-6 * Psi_0.trace() / static_cast<double>(n) + 1e-12;
    p.mu0.push_back(mu0);
    p.Lambda0.push_back(ctx.options->prior_scale * Psi_0);
  }
  return p;
}

// The evidence ln p(segments | K) of the solution `s` (docs/segmentation.md, "Choosing K"):
// per label and DOF the NIW marginal of its segments' weights given their starts (the joint
// marginal minus the marginal of the starts phi0^T w, whose prior is the projected NIW with
// nu0 - n + 1), the NIW marginal of the durations, and the partition's Dirichlet-multinomial
// (alpha = 1) times the K! labelings of one partition.
double evidence(const seg::Context& ctx, const EvidencePrior& prior, const Solution& s, int K) {
  std::vector<std::vector<DemoFit>> fits;
  label_fits(ctx, s, K, fits);
  const Eigen::Index n = ctx.options->learn.basis.n;
  const double nu0 = static_cast<double>(n) + 2.0;
  double ev = std::lgamma(K + 1.0) + std::lgamma(static_cast<double>(K)) -
              std::lgamma(static_cast<double>(s.segments + K));
  for (const auto& f : fits) {
    const auto N = static_cast<Eigen::Index>(f.size());
    ev += std::lgamma(static_cast<double>(N) + 1.0);
    Eigen::MatrixXd dur(1, N);
    for (Eigen::Index i = 0; i < N; ++i) dur(0, i) = f[static_cast<size_t>(i)].duration;
    ev += seg::niw_log_marginal(dur, Eigen::VectorXd::Constant(1, prior.dur_mu0), kKappa0,
                                Eigen::MatrixXd::Constant(1, 1, prior.dur_Lambda0), 3.0);
    for (Eigen::Index d = 0; d < ctx.D; ++d) {
      Eigen::MatrixXd X(n, N);
      for (Eigen::Index i = 0; i < N; ++i) X.col(i) = f[static_cast<size_t>(i)].w.segment(d * n, n);
      const auto ds = static_cast<size_t>(d);
      const Eigen::MatrixXd starts = prior.phi0.transpose() * X;
      ev += seg::niw_log_marginal(X, prior.mu0[ds], kKappa0, prior.Lambda0[ds], nu0) -
            seg::niw_log_marginal(
                starts, Eigen::VectorXd::Constant(1, prior.phi0.dot(prior.mu0[ds])), kKappa0,
                Eigen::MatrixXd::Constant(1, 1, prior.phi0.dot(prior.Lambda0[ds] * prior.phi0)),
                nu0 - static_cast<double>(n) + 1.0);
    }
  }
  return ev;
}

// Every criterion of the solution `s` for K; `bic` is the one options.criterion picks K by.
KScore score_k(const seg::Context& ctx, const EvidencePrior& prior, const Solution& s,
               const std::vector<seg::Model>& models, int K) {
  using C = SegmentationOptions::KCriterion;
  const C criterion = ctx.options->criterion;
  const auto [exact, tied] = exact_log_likelihoods(ctx, s, models, tied_models(s, models));
  KScore score{K, s.log_likelihood, exact, tied, evidence(ctx, prior, s, K), 0.0, s.segments};
  const double ll = criterion == C::TemperedBic ? score.log_likelihood
                    : criterion == C::TiedBic   ? score.tied_log_likelihood
                                                : score.exact_log_likelihood;
  score.bic =
      criterion == C::Evidence ? -2.0 * score.evidence : bic(ctx, criterion, ll, s.segments, K);
  return score;
}

}  // namespace

Expected<Segmentation> segment_recordings(const std::vector<Segment>& recordings,
                                          const SegmentationOptions& options) {
  auto ctx = seg::prepare(recordings, options);
  if (!ctx) return make_error(ctx.error());
  const EvidencePrior prior = evidence_prior(*ctx);
  std::mt19937_64 rng(options.seed);
  Solution best;
  std::vector<seg::Model> best_models;
  double best_bic = kInf;
  std::vector<KScore> scores;
  int worse = 0;
  const int k_hi = std::min(options.k_max, ctx->initial_segments);
  Solution prev;
  std::vector<seg::Model> prev_models;
  for (int K = std::max(1, options.k_min); K <= k_hi && worse < std::max(1, options.patience);
       ++K) {
    Solution k_best;
    std::vector<seg::Model> k_models;
    auto consider = [&](Solution start) {
      std::vector<seg::Model> models;
      Solution s = hard_em(*ctx, std::move(start), K, models);
      if (s.log_likelihood > k_best.log_likelihood) {
        k_best = std::move(s);
        k_models = std::move(models);
      }
    };
    for (int start = 0; start < (K == 1 ? 1 : std::max(1, options.restarts)); ++start)
      consider(initial_solution(*ctx, K, rng));
    if (!prev_models.empty() && static_cast<int>(prev_models.size()) == K - 1) {
      const std::vector<int> victims = split_victims(*ctx, prev, prev_models);
      for (size_t v = 0; v < victims.size() && v < 3; ++v)
        consider(split_solution(*ctx, prev, victims[v], K, rng));
    }
    if (k_models.empty()) break;
    const KScore score = score_k(*ctx, prior, k_best, k_models, K);
    scores.push_back(score);
    prev = k_best;
    prev_models = k_models;
    if (score.bic < best_bic) {
      best_bic = score.bic;
      best = std::move(k_best);
      best_models = std::move(k_models);
      worse = 0;
    } else {
      ++worse;
    }
  }
  if (best_models.empty()) return make_error("segmentation: no K in the range could be fitted");
  refine(*ctx, best, best_models);
  return seg::finish(*ctx, recordings, best.bounds, best.labels, std::move(scores));
}

}  // namespace mpg::promp
