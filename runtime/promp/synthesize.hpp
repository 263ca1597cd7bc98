// SPDX-License-Identifier: Apache-2.0
// Synthetic continuous recordings (runtime/promp/): a primitive sequence sampled from a library's
// ProMPs, each conditioned to start where the last ended, with duration jitter and sensor noise.
// The known truth of the segmentation's tests and benchmark, and the label agreement they
// measure against it.
#pragma once

#include <Eigen/Core>
#include <random>
#include <vector>

#include "runtime/promp/library.hpp"
#include "runtime/promp/segments.hpp"

namespace mpg::promp {

/// How a synthetic recording is drawn.
struct SynthesisOptions {
  double rate = 100.0;            ///< samples per second, Hz
  double duration_jitter = 0.08;  ///< relative sd of a primitive's duration (clamped to +-20 %)
  double noise = 0.002;           ///< sd of the white sensor noise added to every sample, units
};

/// A recording with the truth it was drawn from.
struct SyntheticRecording {
  Segment recording;                     ///< time from 0 s, the library's DOF names
  std::vector<Eigen::Index> boundaries;  ///< true sample indices, first 0, last T - 1
  std::vector<int> labels;               ///< the sequence (library indices)
};

/// Draws `sequence` (library indices) as one continuous recording: primitive k lasts
/// duration_k (1 + jitter N(0, 1)) (clamped to [0.8, 1.2] duration_k), its weights are drawn
/// from the ProMP conditioned on the previous end at phase 0 (the first one on its own mean
/// start), and N(0, noise^2) is added to every sample. Uses standard_normal only. Throws
/// std::invalid_argument on an empty sequence or an index out of range.
SyntheticRecording synthesize_recording(const Library& library, const std::vector<int>& sequence,
                                        const SynthesisOptions& options, std::mt19937_64& rng);

/// The adjusted Rand index (Hubert and Arabie 1985) of two labelings of the same samples (equal
/// sizes): 1 for the same partition up to renaming, about 0 for chance agreement.
double adjusted_rand_index(const std::vector<int>& a, const std::vector<int>& b);

}  // namespace mpg::promp
