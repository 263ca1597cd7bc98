// SPDX-License-Identifier: Apache-2.0
// Continuous recordings and their segmentation in the report (report/, issue 28 item 5): the
// recordings read, segmented by promp::segment_recordings (the call `mpgc segment` makes) or
// read back from a segmentation.json; a figure per recording (every DOF over time, a band per
// segment in its primitive's colour, the boundaries) and the report's "Recordings" section.
#pragma once

#include <string>
#include <vector>

#include "report/plot.hpp"
#include "runtime/promp/segmentation.hpp"

namespace mpg::report {

/// Samples of a recording drawn per DOF at most: every s-th sample (s = ceil(T / kMax...)) and
/// every boundary sample; the bands and axis ranges use every sample.
inline constexpr std::size_t kMaxRecordingPoints = 1500;
/// Recordings drawn as figures in the section at most (the table lists all).
inline constexpr std::size_t kMaxRecordingFigures = 24;

/// What `mpgc report --recordings` asks for.
struct RecordingsRequest {
  std::vector<std::string> paths;  ///< one CSV per recording (promp::read_recording_csv)
  /// segmentation.json of `mpgc segment`; empty: segment here with the defaults of `mpgc segment`
  std::string segmentation;
  /// The library the segmentation's labels name; empty: library.promp.json beside segmentation
  std::string library;
};

/// The recordings and their segmentation (with its library).
struct RecordingsData {
  std::vector<promp::Segment> recordings;
  promp::Segmentation segmentation;
  std::string library_path;  ///< where the library was read from; empty: learned here
  std::string made_by;       ///< one sentence: segmented here, or read from which file
};

/// Reads the recordings and segments them (promp::segment_recordings with default options) or
/// reads the segmentation and its library back. Returns false and sets `error` ("FILE:LINE:COL:
/// ..." for a bad recording, the reader's message otherwise) when anything cannot be loaded.
bool load_recordings(const RecordingsRequest& request, RecordingsData& out, std::string& error);

/// One recording: a panel per DOF over time t (s) holding, per segment, a band over
/// [t_{b_i}, t_{b_{i+1}}] across the panel in its primitive's colour (labelled with the
/// primitive's name), the recorded samples of the segment as a line in that colour (dashed from
/// the eighth primitive on, as the palette repeats), and the interior boundaries as dashed
/// grey vertical lines. `library` names the labels (library indices).
Figure recording_figure(const promp::Segment& recording,
                        const promp::RecordingSegmentation& segmentation,
                        const promp::Library& library, const std::string& title);

/// The "Recordings" section: where the segmentation came from, K and the BIC of every K tried,
/// per recording its duration, samples, segments and primitive sequence, and the figures.
std::string recordings_section(const RecordingsData& data);

}  // namespace mpg::report
