// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the CSV segment reader (runtime/promp/segments.hpp): parse, write, parse,
// with the same primitive, DOF names and sample count; and the recording reader, which takes
// every segment with the same DOFs and samples.
#include <cstddef>
#include <cstdint>
#include <string>

#include "runtime/promp/segments.hpp"
#include "tests/fuzz/fuzz_checks.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static mpg::fuzz::ValidCounter counter("segments: parsed");
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto segment = mpg::promp::parse_segment_csv(text, "fuzz_01.csv");
  const auto recording = mpg::promp::parse_recording_csv(text, "fuzz_01.csv");
  counter.add(segment.has_value());
  if (!segment) return 0;
  if (!recording) mpg::fuzz::violated("a segment is a recording", std::string(recording.error()));
  if (recording->dof_names != segment->dof_names ||
      recording->demo.positions != segment->demo.positions)
    mpg::fuzz::violated("a segment read as a recording keeps its DOFs and samples",
                        std::string(text));
  const std::string written = mpg::promp::segment_to_csv(*segment, 17);
  const auto again = mpg::promp::parse_segment_csv(written, "fuzz_01.csv");
  if (!again)
    mpg::fuzz::violated("the written segment parses", std::string(again.error()) + "\n" + written);
  if (again->dof_names != segment->dof_names ||
      again->demo.positions.rows() != segment->demo.positions.rows())
    mpg::fuzz::violated("parse(write(x)) keeps the DOFs and samples", written);
  return 0;
}
