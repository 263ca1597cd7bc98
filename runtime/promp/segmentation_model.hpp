// SPDX-License-Identifier: Apache-2.0
// Internals of the probabilistic segmentation (runtime/promp/): prepared recordings, candidate
// boundaries, the per-primitive likelihood model and the outputs. Not installed API.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "runtime/promp/segmentation.hpp"

namespace mpg::promp::segmentation_detail {

/// A recording with its candidate boundaries and the resampled candidate segments.
struct Prepared {
  const Demonstration* demo = nullptr;
  std::vector<Eigen::Index> cand;  ///< candidate sample indices, first 0, last T - 1
  std::vector<char> deep;          ///< per candidate: a deep minimum (initial boundary)
  Eigen::Index radius = 1;         ///< samples: half the shortest primitive
  /// Per (candidate i, span s): the segment cand[i]..cand[i+s] at the M phases, M x D
  /// (empty when longer than max_duration); index i * max_span + s - 1.
  std::vector<Eigen::MatrixXd> resampled;
  /// Per (candidate i, span s), as `resampled`: the segment's Eq. 2 fit, so that an M-step
  /// re-learns a primitive from cached weights (promp_from_fits) instead of refitting.
  std::vector<DemoFit> fits;
};

/// Everything the EM reads: the prepared recordings and the constants of the likelihood.
struct Context {
  const SegmentationOptions* options = nullptr;
  std::vector<Prepared> recs;
  Eigen::Index D = 0;
  Eigen::VectorXd scale;     ///< per DOF: the spread of its positions (for features), units
  Eigen::VectorXd phases;    ///< the M evaluation phases z_m = m / (M - 1)
  int initial_segments = 0;  ///< segments of the initial (deep-minimum) segmentation
};

/// One primitive of the EM: its ProMP (Eq. 2-3) at the M phases, each DOF conditioned on its
/// own value at the segment's first sample, its duration model and weight. Per DOF d,
///   E[tau_zd | tau_0d] = mu_zd + g_zd (tau_0d - mu_0d),  g_zd = Sigma_z0,dd / Sigma_00,dd,
///   Var[tau_zd | tau_0d] = Sigma_zz,dd - g_zd Sigma_z0,dd + Sigma_obs,dd,
/// where mu_z = Phi_z mu_w, Sigma_zz' = Phi_z Sigma_w Phi_z'^T and Sigma_00 adds Sigma_obs.
struct Model {
  Eigen::MatrixXd mean;            ///< M x D, mu_z = Phi_z mu_w (Eq. 5)
  std::vector<Eigen::VectorXd> G;  ///< M gains g_z, size D
  Eigen::MatrixXd inv_var;         ///< M x D, 1 / Var[tau_z | tau_0] (row 0 unused)
  double log_norm = 0.0;           ///< sum over m >= 1, d of -ln(2 pi var) / 2
  double dur_mean = 1.0;           ///< s
  double dur_sd = 0.1;             ///< s
  double dur_log_norm = 0.0;       ///< ln(dur_sd sqrt(2 pi)), the duration density's norm
  double log_pi = 0.0;             ///< ln of the share of segments
  /// For the exact density (exact_score): mu_w (size D n), the Cholesky factor L_d of every
  /// DOF's n x n block of Sigma_w (Sigma_w,dd = L_d L_d^T) and Sigma_obs,dd (units^2).
  Eigen::VectorXd mu_w;
  std::vector<Eigen::MatrixXd> chol_w;
  Eigen::VectorXd sigma_obs;
};

/// Validates the recordings and options, finds the candidates and resamples the segments.
Expected<Context> prepare(const std::vector<Segment>& recordings,
                          const SegmentationOptions& options);

/// The positions of demo at phase z of the segment a..b, linearly interpolated in time (1 x D).
Eigen::RowVectorXd interpolate(const Demonstration& demo, Eigen::Index a, Eigen::Index b, double z);
/// The samples a..b (inclusive) as a demonstration.
Demonstration slice(const Demonstration& demo, Eigen::Index a, Eigen::Index b);

/// The phase part of a model (mean, gains, inverse variances, log_norm, mu_w, chol_w,
/// sigma_obs) from the ProMP p (only its DOF blocks of Sigma_w are used); the duration and pi
/// are left as they are.
void set_phase_model(const Context& ctx, const ProMP& p, Model& model);

/// Learns a model from the Eq. 2 fits of its segments (promp_from_fits with options.learn, the
/// numbers of learn_promp on the segments); `share` is its pi.
void fit_model(const Context& ctx, const std::vector<const DemoFit*>& fits, double share,
               Model& model);

/// ln p of the segment a..b of recording r under `model`: (T / (M - 1)) sum_{m>=1} sum_d
/// ln N(tau_zm,d; conditional mean, variance) for its T = b - a sample steps,
/// plus the duration term and ln pi (with_prior). Resamples on the fly.
double segment_score(const Context& ctx, const Model& model, std::size_t r, Eigen::Index a,
                     Eigen::Index b, bool with_prior);
/// The score of segment_score (with the prior) of the candidate segment from candidate i over
/// `span` candidates of recording r, or -inf as soon as `offset` + the score cannot exceed
/// `bound`: the fit term only decreases as the phases are added, so the partial sum bounds it
/// from above (exact pruning of the E-step's dynamic programme: a pruned segment would not have
/// been chosen). With bound = -inf it is the full score.
double bounded_score(const Context& ctx, const Model& model, std::size_t r, std::size_t i,
                     std::size_t span, double offset, double bound);

/// What the exact density needs of a segment of T samples (Phi its T x n basis matrix at the
/// samples' phases, Y its T x D positions): computed once, then scored under any model in O(D n^3).
struct SegmentStats {
  Eigen::MatrixXd G;      ///< n x n, Phi^T Phi
  Eigen::VectorXd phi0;   ///< n, the basis at the first sample (phase 0)
  Eigen::MatrixXd h;      ///< n x D, Phi^T Y
  Eigen::VectorXd yy;     ///< D, per DOF y_d^T y_d (units^2)
  Eigen::VectorXd y0;     ///< D, the first sample
  Eigen::Index T = 0;     ///< samples
  double duration = 0.0;  ///< s
};

/// The statistics of the samples a..b (inclusive) of `demo` under `basis`.
SegmentStats segment_stats(const Demonstration& demo, Eigen::Index a, Eigen::Index b,
                           const Basis& basis);

/// One DOF's start-conditioned ProMP density (Eq. 5 with the full covariance over T samples):
/// ln N(y_{1:T-1} | y_0) for y ~ N(Phi mu, Phi L L^T Phi^T + sigma2 I), i.e. the joint density
/// (by Woodbury, from G = Phi^T Phi, h = Phi^T y and yy = y^T y) minus ln N(y_0; phi_0^T mu,
/// phi_0^T L L^T phi_0 + sigma2). mu size n, L n x n lower, sigma2 units^2. Nats.
double conditioned_block_log_density(const SegmentStats& stats, Eigen::Index d,
                                     const Eigen::VectorXd& mu, const Eigen::MatrixXd& L,
                                     double sigma2);

/// The marginal likelihood of the N columns of X (d x N) under a Gaussian with a conjugate
/// Normal-inverse-Wishart prior (mu | Sigma ~ N(mu0, Sigma / kappa0), Sigma ~ IW(Lambda0, nu0),
/// nu0 > d - 1), integrated in closed form:
///   ln p(X) = -(N d / 2) ln pi + ln Gamma_d(nu_N / 2) - ln Gamma_d(nu0 / 2)
///             + (nu0 / 2) ln |Lambda0| - (nu_N / 2) ln |Lambda_N| + (d / 2) ln(kappa0 / kappa_N),
/// kappa_N = kappa0 + N, nu_N = nu0 + N, Lambda_N = Lambda0 + S + kappa0 N / kappa_N (xbar - mu0)
/// (xbar - mu0)^T, S the scatter about the mean xbar. In nats, per the units of X.
double niw_log_marginal(const Eigen::MatrixXd& X, const Eigen::VectorXd& mu0, double kappa0,
                        const Eigen::MatrixXd& Lambda0, double nu0);

/// The exact start-conditioned density of a segment (its `stats`) under `model`, per DOF block
/// (Eq. 5 with the full covariance over the segment's own samples, each DOF on its own):
/// sum_d ln N(tau_{1:T,d} | tau_{0,d}; Phi mu_d, Phi Sigma_w,dd Phi^T + Sigma_obs,dd I), plus the
/// duration term and ln pi. Each sample of a recording after its first is counted once over a
/// segmentation (a boundary sample is the next segment's given start), so the sum over the
/// segments is a density of the recording, comparable between segmentations. Nats.
double exact_score(const Context& ctx, const Model& model, const SegmentStats& stats);

/// Names the labels, cuts the segments, learns the library with learn_library and computes the
/// per-segment log-likelihoods.
Expected<Segmentation> finish(const Context& ctx, const std::vector<Segment>& recordings,
                              const std::vector<std::vector<Eigen::Index>>& bounds,
                              const std::vector<std::vector<int>>& labels,
                              std::vector<KScore> scores);

}  // namespace mpg::promp::segmentation_detail
