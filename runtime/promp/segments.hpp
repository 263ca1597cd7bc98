// SPDX-License-Identifier: Apache-2.0
// Recorded segments (runtime/promp/): the CSV segment format (one file per segment, a header of
// DOF names and a time column) and learning a whole Library from segments. Feeds learn.hpp.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "runtime/promp/expected.hpp"
#include "runtime/promp/learn.hpp"
#include "runtime/promp/library.hpp"

namespace mpg::promp {

/// One segment of a recording: which primitive it demonstrates, its DOFs and samples.
struct Segment {
  std::string primitive;               ///< from the 'primitive' column or the file name
  std::vector<std::string> dof_names;  ///< the header's DOF columns, in order
  Demonstration demo;                  ///< time (s) and T x D positions
  std::string source;                  ///< file name, for messages
  int last_line = 0;  ///< 1-based line of the last sample row in `source`; 0 if not parsed
};

/// The primitive named by a file path: the stem without a trailing "_<digits>" (or "-<digits>"),
/// e.g. "segments/pick_near_03.csv" -> "pick_near".
std::string primitive_name_from_path(std::string_view path);

/// Parses a CSV segment. Format: optional '#' comment lines; a header with a 'time' column, an
/// optional 'primitive' column and one column per DOF; then one row of numbers per sample.
/// The CSV of `mpgc run --trajectory` (runtime/output.hpp) reads as its positions, the
/// 't' column as time and the 'primitive' column as the primitive. Errors read
/// "FILE:LINE:COL: ..." (ragged rows, non-numbers, non-increasing time, a second primitive) or
/// "FILE: ..." (no DOF columns, fewer than 2 samples).
Expected<Segment> parse_segment_csv(std::string_view text, std::string_view filename);
/// Reads and parses one CSV file.
Expected<Segment> read_segment_csv(const std::string& path);

/// Parses a CSV recording of a whole demonstration (`mpgc segment`, `mpgc report --recordings`):
/// the segment format, except that a 'primitive' column may change between rows; it is not
/// used, and `primitive` is left empty. So a run's trajectory CSV is a recording of its
/// execution.
Expected<Segment> parse_recording_csv(std::string_view text, std::string_view filename);
/// Reads and parses one recording file.
Expected<Segment> read_recording_csv(const std::string& path);

/// Writes a segment as CSV ("time,<dofs>") with `significant_digits` per number.
std::string segment_to_csv(const Segment& segment, int significant_digits = 5);

/// Groups segments by primitive (first-seen order) and learns one ProMP each. Every segment
/// must have the same DOF names. `categories` are validated against them and stored.
Expected<Library> learn_library(const std::vector<Segment>& segments, const LearnOptions& options,
                                std::vector<Category> categories);

}  // namespace mpg::promp
