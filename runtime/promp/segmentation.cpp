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

#include "runtime/promp/segmentation_em.hpp"
#include "runtime/promp/segmentation_model.hpp"
#include "util/threads.hpp"

namespace mpg::promp {

namespace seg = segmentation_detail;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using seg::Solution;

// Moves every interior boundary within +-radius samples to where its two segments, with their
// labels, score best (two sweeps), each segment keeping at least `radius` samples, as the
// candidates do (half --min-duration).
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
        for (Eigen::Index x = std::max(b[i - 1] + R, b[i] - R);
             x <= std::min(b[i + 1] - R, b[i] + R); ++x) {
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
      fits[static_cast<size_t>(s.labels[r][i])].push_back(seg::segment_fit(ctx, s, r, i, own));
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
  KScore score{K, s.log_likelihood, exact, tied, evidence(ctx, prior, s, K)};
  score.segments = s.segments;
  // The composite BIC only when it picks K: its per-label sandwich costs about half the
  // search's time again (docs/segmentation.md, "Choosing K").
  if (criterion == C::CompositeBic) {
    for (double d : seg::effective_parameters(ctx, s, models)) score.effective_parameters += d;
    score.composite_bic =
        -2.0 * s.log_likelihood +
        score.effective_parameters * std::log(static_cast<double>(std::max(s.segments, 2)));
  }
  const double ll = criterion == C::TemperedBic ? score.log_likelihood
                    : criterion == C::TiedBic   ? score.tied_log_likelihood
                                                : score.exact_log_likelihood;
  score.bic = criterion == C::Evidence       ? -2.0 * score.evidence
              : criterion == C::CompositeBic ? score.composite_bic
                                             : bic(ctx, criterion, ll, s.segments, K);
  return score;
}

}  // namespace

namespace segmentation_detail {

Expected<LabellingScore> score_labelling(const std::vector<Segment>& recordings,
                                         const SegmentationOptions& options,
                                         const std::vector<std::vector<Eigen::Index>>& bounds,
                                         const std::vector<std::vector<int>>& labels) {
  auto ctx = seg::prepare(recordings, options);
  if (!ctx) return make_error(ctx.error());
  Solution s;
  std::vector<int> rename;
  for (size_t r = 0; r < ctx->recs.size(); ++r) {
    const std::vector<Eigen::Index>& cand = ctx->recs[r].cand;
    std::vector<Eigen::Index> b{0};
    std::vector<int> l;
    for (size_t i = 0; i < labels[r].size(); ++i) {
      // The nearest candidate to the end of segment i (the last is the recording's end).
      Eigen::Index end = cand.back();
      if (i + 1 < labels[r].size()) {
        const auto at = std::lower_bound(cand.begin(), cand.end(), bounds[r][i + 1]);
        end = at == cand.begin()                                                        ? *at
              : at == cand.end() || bounds[r][i + 1] - at[-1] <= *at - bounds[r][i + 1] ? at[-1]
                                                                                        : *at;
      }
      if (end <= b.back()) continue;  // two true boundaries at one candidate: drop the segment
      const auto it = std::find(rename.begin(), rename.end(), labels[r][i]);
      if (it == rename.end()) rename.push_back(labels[r][i]);
      l.push_back(
          static_cast<int>(std::find(rename.begin(), rename.end(), labels[r][i]) - rename.begin()));
      b.push_back(end);
    }
    s.segments += static_cast<int>(l.size());
    s.bounds.push_back(std::move(b));
    s.labels.push_back(std::move(l));
  }
  LabellingScore out;
  out.K = static_cast<int>(rename.size());
  out.segments = s.segments;
  std::vector<seg::Model> models;
  if (!seg::m_step(*ctx, s, out.K, models)) return make_error("segmentation: a label is empty");
  using C = SegmentationOptions::KCriterion;
  out.log_likelihood = seg::solution_log_likelihood(*ctx, s, models);
  out.bic = bic(*ctx, C::TemperedBic, out.log_likelihood, s.segments, out.K);
  double dims = 0.0;
  for (double d : seg::effective_parameters(*ctx, s, models)) dims += d;
  out.composite_bic =
      -2.0 * out.log_likelihood + dims * std::log(static_cast<double>(std::max(s.segments, 2)));
  const Solution em = seg::hard_em(*ctx, s, out.K, models);
  out.em_log_likelihood = em.log_likelihood;
  out.em_bic = bic(*ctx, C::TemperedBic, em.log_likelihood, em.segments, out.K);
  return out;
}

}  // namespace segmentation_detail

namespace {

// The best solution found for one K, with its models and scores.
struct KSolution {
  Solution s;
  std::vector<seg::Model> models;
  KScore score;
};

// The upward scan: for K = k_min.. the best of the starts (k-means++, splits of K - 1), then
// split-merge moves; stops after `patience` K without a lower criterion or at k_max.
std::vector<KSolution> scan_up(const seg::Context& ctx, const EvidencePrior& prior) {
  const SegmentationOptions& options = *ctx.options;
  std::mt19937_64 rng(options.seed);
  std::vector<KSolution> out;
  double best_bic = kInf;
  int worse = 0;
  const int k_hi = std::min(options.k_max, ctx.initial_segments);
  for (int K = std::max(1, options.k_min); K <= k_hi && worse < std::max(1, options.patience);
       ++K) {
    KSolution k;
    auto consider = [&](Solution start) {
      std::vector<seg::Model> models;
      Solution s = seg::hard_em(ctx, std::move(start), K, models);
      if (s.log_likelihood > k.s.log_likelihood) {
        k.s = std::move(s);
        k.models = std::move(models);
      }
    };
    for (int start = 0; start < (K == 1 ? 1 : std::max(1, options.restarts)); ++start)
      consider(seg::initial_solution(ctx, K, rng));
    if (!out.empty() && static_cast<int>(out.back().models.size()) == K - 1) {
      const KSolution& prev = out.back();
      const std::vector<int> victims = seg::split_victims(ctx, prev.s, prev.models);
      for (size_t v = 0; v < victims.size() && v < 3; ++v)
        consider(seg::split_solution(ctx, prev.s, victims[v], K, rng));
    }
    if (k.models.empty()) break;
    // The moves draw from their own stream per K, so the starts are those without moves.
    std::mt19937_64 moves_rng(options.seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(K));
    seg::split_merge(ctx, k.s, k.models, K, options.split_merge_candidates,
                     options.split_merge_rounds, moves_rng);
    k.score = score_k(ctx, prior, k.s, k.models, K);
    worse = k.score.bic < best_bic ? 0 : worse + 1;
    best_bic = std::min(best_bic, k.score.bic);
    out.push_back(std::move(k));
  }
  return out;
}

// The downward pass: each K's solution against merges of the (final) K + 1 solution's labels,
// from the top K down, so a merge can carry down several K.
void merge_down(const seg::Context& ctx, const EvidencePrior& prior, std::vector<KSolution>& ks) {
  const int candidates = ctx.options->split_merge_candidates;
  if (candidates < 1) return;
  for (size_t i = ks.size(); i-- > 1;) {
    KSolution& lower = ks[i - 1];
    const int K = static_cast<int>(lower.models.size());
    if (static_cast<int>(ks[i].models.size()) != K + 1 || K < 1) continue;
    std::vector<seg::Model> models;
    Solution s = seg::best_merge(ctx, ks[i].s, ks[i].models, candidates, models);
    if (models.empty() || !(s.log_likelihood > lower.s.log_likelihood)) continue;
    lower.s = std::move(s);
    lower.models = std::move(models);
    lower.score = score_k(ctx, prior, lower.s, lower.models, K);
  }
}

}  // namespace

Expected<Segmentation> segment_recordings(const std::vector<Segment>& recordings,
                                          const SegmentationOptions& options) {
  auto ctx = seg::prepare(recordings, options);
  if (!ctx) return make_error(ctx.error());
  const EvidencePrior prior = evidence_prior(*ctx);
  std::vector<KSolution> ks = scan_up(*ctx, prior);
  if (ks.empty()) return make_error("segmentation: no K in the range could be fitted");
  merge_down(*ctx, prior, ks);
  size_t best = 0;
  std::vector<KScore> scores;
  for (size_t i = 0; i < ks.size(); ++i) {
    scores.push_back(ks[i].score);
    if (ks[i].score.bic < ks[best].score.bic) best = i;
  }
  refine(*ctx, ks[best].s, ks[best].models);
  return seg::finish(*ctx, recordings, ks[best].s.bounds, ks[best].s.labels, std::move(scores));
}

}  // namespace mpg::promp
