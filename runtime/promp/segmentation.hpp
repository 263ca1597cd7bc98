// SPDX-License-Identifier: Apache-2.0
// Probabilistic segmentation (runtime/promp/, after Lioutikov et al. 2017): continuous recordings
// -> boundaries, primitive labels and a learned library. One entry point, segment_recordings.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/promp/expected.hpp"
#include "runtime/promp/learn.hpp"
#include "runtime/promp/library.hpp"
#include "runtime/promp/segments.hpp"

namespace mpg::promp {

/// A user's name for a primitive: the primitive whose segment overlaps [t0, t1] the most in
/// recording `recording` gets `name` (`mpgc segment --names`).
struct NamedExample {
  std::string name;
  std::size_t recording = 0;  ///< index into the recordings
  double t0 = 0.0;            ///< s, on the recording's own clock
  double t1 = 0.0;            ///< s, > t0
};

/// Knobs of segment_recordings; docs/segmentation.md gives the defaults and the equations.
struct SegmentationOptions {
  LearnOptions learn;                ///< how primitives are learned (as `mpgc promp learn`)
  std::vector<Category> categories;  ///< of the output library; empty: one category "all"
  std::vector<NamedExample> names;   ///< user names; unnamed primitives are p1..pK
  int k_min = 1;                     ///< smallest number of primitives K tried
  int k_max = 30;                    ///< largest K tried
  double min_duration = 0.3;         ///< s, the shortest primitive: candidates lie >= half apart
  double max_duration = 10.0;        ///< s, the longest segment considered
  int max_span = 6;                  ///< a segment may skip at most max_span - 1 candidates
  int iterations = 25;               ///< hard-EM iterations per K and start
  int restarts = 4;                  ///< k-means++ starts per K
  /// Split-merge moves (docs/segmentation.md, "The search"): per K, merge two labels and split
  /// a third, the proposals of a round tried in order of predicted gain, at most
  /// split_merge_candidates per round and split_merge_rounds accepted moves; then merges from
  /// K + 1 down the scan. 0 (the default): no moves. They raise the EM's likelihood at most K
  /// but, under the tempered BIC, do not choose K better (measured), and cost 2-3 times the time.
  int split_merge_candidates = 0;
  int split_merge_rounds = 30;  ///< accepted split-merge moves per K, at most
  int phases = 25;              ///< M, phases at which a segment's likelihood is evaluated
  std::uint64_t seed = 1;       ///< the only source of randomness (std::mt19937_64)
  int patience = 3;             ///< the K scan stops after this many K without a lower criterion
  /// How K is chosen (docs/segmentation.md, "Choosing K"); the scores of the first four
  /// criteria are computed for every K tried (the composite BIC's only when it is chosen), this
  /// one picks K.
  enum class KCriterion {
    TemperedBic,  ///< min BIC on the EM's tempered likelihood, the full Sigma_w counted
    ExactBic,     ///< min BIC on the exact start-conditioned density, per DOF block
    TiedBic,      ///< min BIC on the exact density with one Sigma_w,dd for all labels
    Evidence,     ///< max Bayesian evidence (Normal-inverse-Wishart marginal of the weights)
    CompositeBic  ///< min -2 ln L (tempered) + ln N_seg sum_k d*_k, d*_k = tr(H^+ J) per label
  };
  KCriterion criterion = KCriterion::TemperedBic;
  double prior_scale = 1.0;  ///< Evidence: E[Sigma_w,dd] of the prior, this x the pooled one
};

/// One recording's segmentation. Segment i covers the samples b_i .. b_{i+1} (inclusive: the
/// boundary sample belongs to both neighbours, so the segments join continuously).
struct RecordingSegmentation {
  std::vector<Eigen::Index> boundaries;  ///< sample indices; first 0, last T - 1
  std::vector<int> labels;               ///< library index per segment
  /// Per segment: sum over its samples and DOFs of ln N(tau_{t,d}; Eq. 5 marginal), nats.
  std::vector<double> log_likelihood;
};

/// The criteria of one K, for the best start (docs/segmentation.md, "Choosing K").
struct KScore {
  int K = 0;
  double log_likelihood = 0.0;        ///< tempered, the EM's objective, nats
  double exact_log_likelihood = 0.0;  ///< the exact start-conditioned density (exact_score), nats
  double tied_log_likelihood = 0.0;   ///< the same with one Sigma_w,dd for all labels, nats
  double evidence = 0.0;              ///< ln p(segments | K), the NIW evidence, nats
  /// sum over the labels of d*_k, the tempered likelihood's effective parameters
  /// (dimensionless); computed only with KCriterion::CompositeBic, else 0
  double effective_parameters = 0.0;
  double composite_bic = 0.0;  ///< -2 log_likelihood + ln N_seg effective_parameters, or 0
  double bic = 0.0;  ///< the chosen criterion as -2 ln L + p K ln N_seg (Evidence: -2 evidence)
  int segments = 0;  ///< segments of that solution
};

/// Everything segment_recordings finds.
struct Segmentation {
  Library library;                                ///< learned by learn_library from `segments`
  std::vector<RecordingSegmentation> recordings;  ///< in input order
  std::vector<Segment> segments;  ///< primitive = name, source = "segments/NAME_NN.csv"
  std::vector<KScore> scores;     ///< every K tried, ascending
  int K = 0;                      ///< the chosen number of primitives (min BIC)
};

/// Segments continuous recordings (each a Segment as read by read_segment_csv: time and DOFs,
/// the primitive field ignored) into primitives: candidate boundaries at minima of the speed,
/// hard EM over boundaries and labels with ProMP likelihoods for every K, K by BIC, boundaries
/// refined locally, then the library learned by learn_library. Deterministic for
/// options.seed. Errors name the recording ("FILE: ...").
Expected<Segmentation> segment_recordings(const std::vector<Segment>& recordings,
                                          const SegmentationOptions& options = {});

/// Parses a names file {"NAME": {"recording": FILE-or-index, "t0": s, "t1": s}, ...}. FILE is
/// matched against `recording_sources` as given or by file name. Errors "FILE:LINE:COL: ..." at
/// the JSON syntax error, or at the NAME key: "FILE:LINE:COL: 'NAME': ...".
Expected<std::vector<NamedExample>> parse_segment_names(
    std::string_view json_text, std::string_view filename,
    const std::vector<std::string>& recording_sources);

/// The demonstrations file: one line per recording, its labels' names, in input order.
std::string segmentation_demos_text(const Segmentation& segmentation);
/// segmentation.json: per recording its source, boundaries (samples and seconds), labels and
/// per-segment log-likelihood, plus K and the scores of every K tried.
std::string segmentation_to_json(const Segmentation& segmentation,
                                 const std::vector<Segment>& recordings);

/// The four outputs as (path relative to the output folder, contents): segments/NAME_NN.csv,
/// library.promp.json, demos.txt, segmentation.json.
std::vector<std::pair<std::string, std::string>> segmentation_files(
    const Segmentation& segmentation, const std::vector<Segment>& recordings, int digits = 10);

/// Writes segmentation_files into `dir` (created with segments/), each file through
/// write_file_atomic. Call it only after segment_recordings succeeded. Returns false and sets
/// `error` on the first failure.
bool write_segmentation(const std::string& dir, const Segmentation& segmentation,
                        const std::vector<Segment>& recordings, std::string& error,
                        int digits = 10);

}  // namespace mpg::promp
