// SPDX-License-Identifier: Apache-2.0
// The search of the probabilistic segmentation (runtime/promp/): hard EM over boundaries and
// labels for one K, its starts (k-means++, splits of the K - 1 solution) and split-merge moves.
// Not installed API.
#pragma once

#include <limits>
#include <random>
#include <vector>

#include "runtime/promp/segmentation_model.hpp"

namespace mpg::promp::segmentation_detail {

/// One segmentation of every recording: boundaries (sample indices, always candidates) and
/// labels 0..K-1, with the EM's complete-data log-likelihood when it came from an E-step.
struct Solution {
  std::vector<std::vector<Eigen::Index>> bounds;
  std::vector<std::vector<int>> labels;
  double log_likelihood = -std::numeric_limits<double>::infinity();  ///< tempered, nats
  int segments = 0;
  friend bool operator==(const Solution& a, const Solution& b) {
    return a.bounds == b.bounds && a.labels == b.labels;
  }
};

/// Uniform in [0, 1) from 53 bits of one output: the same on every standard library.
double uniform01(std::mt19937_64& rng);

/// The initial segmentation (deep minima) labelled by the best of 10 k-means++ runs on the
/// clustering features of its segments.
Solution initial_solution(const Context& ctx, int K, std::mt19937_64& rng);

/// A start for K labels from the solution for K - 1: label `victim` split in two by 2-means on
/// the clustering features of its segments (the new half gets label K - 1).
Solution split_solution(const Context& ctx, const Solution& prev, int victim, int K,
                        std::mt19937_64& rng);

/// The labels of `s` with at least two segments, worst explained first (mean score per sample
/// under their own model).
std::vector<int> split_victims(const Context& ctx, const Solution& s,
                               const std::vector<Model>& models);

/// The Eq. 2 fit of segment i of recording r of `s`: the cached one of its candidate segment, or
/// (a segment over more candidates than max_span) fitted into `own`.
const DemoFit& segment_fit(const Context& ctx, const Solution& s, size_t r, size_t i, DemoFit& own);

/// The M-step: one model per label from the segments of `s`. An empty label takes the segment
/// that its current model explains worst. False when no label can spare one.
bool m_step(const Context& ctx, Solution& s, int K, std::vector<Model>& models);

/// The E-step: every recording's best segmentation over its candidates given the models
/// (Viterbi over boundaries and labels, exactly pruned), the total summed in recording order.
Solution e_step(const Context& ctx, const std::vector<Model>& models);

/// Hard EM from `s` until the segmentation repeats (at most options.iterations); returns the
/// last E-step's solution and its models, or an empty solution when an M-step fails.
Solution hard_em(const Context& ctx, Solution s, int K, std::vector<Model>& models);

/// The complete-data log-likelihood of `s` under `models` (the E-step's objective for the
/// fixed segmentation: every segment's tempered score with its duration term and ln pi), nats.
double solution_log_likelihood(const Context& ctx, const Solution& s,
                               const std::vector<Model>& models);

/// Split-merge EM (after Ueda et al. 2000, for the hard EM): from the converged `s` with K
/// labels, proposes to merge two labels and split a third (docs/segmentation.md, "The method",
/// step 4), runs hard EM from each proposal in order of its predicted gain and keeps the first
/// that raises the log-likelihood; repeats until none of `candidates` proposals does or after
/// `rounds` accepted moves. Returns the number of accepted moves; `s` and `models` hold the
/// best solution.
int split_merge(const Context& ctx, Solution& s, std::vector<Model>& models, int K, int candidates,
                int rounds, std::mt19937_64& rng);

/// Merge moves from K + 1 labels to K: the `candidates` cheapest merges of two labels of `s`
/// (the predicted loss of scoring one label's segments by the other's model), each followed by
/// hard EM with K labels. Returns the best (its models in `out_models`), or an empty solution.
Solution best_merge(const Context& ctx, const Solution& s, const std::vector<Model>& models,
                    int candidates, std::vector<Model>& out_models);

/// Per label of `s` (models[k] its model), the effective number of parameters of the tempered
/// likelihood, d*_k = sum_d tr(H_kd^+ J_kd) + 3 (docs/segmentation.md, "Choosing K"): per DOF
/// block, H the Fisher information of the label's tempered phase terms (weighted by w_s =
/// samples / (M - 1)) in (mu_w,d, Sigma_w,dd, Sigma_obs,dd) and J the covariance of its segments'
/// scores, estimated from them (N / (N - 1) times the centred sum); + 3 for the duration's mean
/// and spread and pi. A label with one segment counts w_s rank(H) per block. Dimensionless.
std::vector<double> effective_parameters(const Context& ctx, const Solution& s,
                                         const std::vector<Model>& models);

/// The two matrices of effective_parameters for label `label` of `s` and DOF d, over theta =
/// (mu_w,d [n]; Sigma_w,dd [n (n + 1) / 2], one coordinate per a <= b along the symmetric basis
/// matrix e_a e_b^T + e_b e_a^T, or e_a e_a^T on the diagonal, a outer; Sigma_obs,dd):
/// H = sum_s w_s sum_{m>=1} (dE dE^T / var + dln(var) dln(var)^T / 2), the Fisher information of
/// the tempered phase terms, and J = N / (N - 1) sum_s (g_s - gbar)(g_s - gbar)^T, g_s the
/// gradient of segment s's tempered score (J = 0 for one segment).
void dof_sandwich(const Context& ctx, const Solution& s, const Model& model, int label,
                  Eigen::Index d, Eigen::MatrixXd& H, Eigen::MatrixXd& J);

/// A given segmentation (the generator's truth, for bench_segment --diagnose and the tests)
/// scored by the search's objective: its boundaries moved to the nearest candidates, its labels
/// renumbered 0..K-1 by first appearance.
struct LabellingScore {
  int K = 0;                       ///< labels used
  int segments = 0;                ///< segments after the move to candidates
  double log_likelihood = 0.0;     ///< tempered complete-data ln L, the M-step's models, nats
  double bic = 0.0;                ///< its tempered BIC
  double composite_bic = 0.0;      ///< its composite BIC (effective_parameters)
  double em_log_likelihood = 0.0;  ///< the same after hard EM from it, nats
  double em_bic = 0.0;             ///< its tempered BIC
};

/// Scores `labels` on `bounds` (per recording, as RecordingSegmentation) by the EM's
/// objective and by hard EM from them. Errors as segment_recordings.
Expected<LabellingScore> score_labelling(const std::vector<Segment>& recordings,
                                         const SegmentationOptions& options,
                                         const std::vector<std::vector<Eigen::Index>>& bounds,
                                         const std::vector<std::vector<int>>& labels);

}  // namespace mpg::promp::segmentation_detail
