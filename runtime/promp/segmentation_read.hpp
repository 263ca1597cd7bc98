// SPDX-License-Identifier: Apache-2.0
// Reading segmentation.json back (runtime/promp/): the one reader of the format that
// segmentation_to_json writes, checked against the recordings it was made from and the library
// its labels name. `mpgc report --recordings --segmentation` draws what it reads.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "runtime/promp/expected.hpp"
#include "runtime/promp/segmentation.hpp"

namespace mpg::promp {

/// Parses segmentation.json (format "mpg.segmentation", version 1) made from `recordings` (same
/// count and order; each entry's "recording" must have the file name of the recording's
/// source) whose labels are primitives of `library`. The result holds `library`, K, the scores
/// and per recording its boundaries, labels (indices into `library`) and log-likelihoods;
/// `segments` is left empty. Every boundary list must start at sample 0, increase strictly and
/// end at the recording's last sample. Errors: "FILE:LINE:COL: invalid JSON: ..." for syntax,
/// "FILE: recordings[i].FIELD: ..." (the JSON path) for content.
Expected<Segmentation> parse_segmentation_json(std::string_view json_text,
                                               std::string_view filename,
                                               const std::vector<Segment>& recordings,
                                               Library library);

/// Reads the file and parses it (parse_segmentation_json).
Expected<Segmentation> read_segmentation_json(const std::string& path,
                                              const std::vector<Segment>& recordings,
                                              Library library);

}  // namespace mpg::promp
