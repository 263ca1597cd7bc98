// SPDX-License-Identifier: Apache-2.0
// `mpgc segment REC.csv... -o DIR`: probabilistic segmentation of continuous recordings into a
// ProMP library, demonstrations and segments (tools/). Flags, then one call to mpg::promp.
#include <fmt/format.h>
#include <iostream>
#include <memory>

#include "runtime/promp/library.hpp"
#include "runtime/promp/segmentation.hpp"
#include "runtime/promp/segments.hpp"
#include "tools/mpgc/driver.hpp"
#include "util/files.hpp"

namespace mpg::cli {

namespace {

struct SegmentFlags {
  std::vector<std::string> recordings;
  std::string output;
  std::string categories;
  std::string names;
  std::uint64_t seed = 1;
  int basis = 10;
  std::string kind = "rbf";
  int k_min = 1;
  int k_max = 30;
  double min_duration = 0.3;
  double max_duration = 10.0;
  int digits = 10;
};

int fail(const std::string& message) {
  print_command_error("segment", message);
  return kExitDiagnostics;
}

int run_segment(const SegmentFlags& f) {
  if (is_standard_output(f.output))
    return fail("-o names a folder; the standard output is not one");
  std::vector<promp::Segment> recordings;
  std::vector<std::string> sources;
  for (const std::string& path : f.recordings) {
    auto r = promp::read_recording_csv(path);
    if (!r) return fail(r.error());
    recordings.push_back(std::move(r).value());
    sources.push_back(path);
  }
  promp::SegmentationOptions options;
  options.learn.basis = promp::make_basis(*promp::basis_kind_from_name(f.kind), f.basis);
  options.seed = f.seed;
  options.k_min = f.k_min;
  options.k_max = f.k_max;
  options.min_duration = f.min_duration;
  options.max_duration = f.max_duration;
  if (!f.categories.empty()) {
    std::string read_error;
    auto text = read_file(f.categories, read_error);
    if (!text) return fail(read_error);
    auto cats = promp::parse_categories(*text, f.categories, recordings.front().dof_names);
    if (!cats) return fail(cats.error());
    options.categories = std::move(cats).value();
  }
  if (!f.names.empty()) {
    std::string read_error;
    auto text = read_file(f.names, read_error);
    if (!text) return fail(read_error);
    auto names = promp::parse_segment_names(*text, f.names, sources);
    if (!names) return fail(names.error());
    options.names = std::move(names).value();
  }
  auto seg = promp::segment_recordings(recordings, options);
  if (!seg) return fail(seg.error());
  std::string error;
  if (!promp::write_segmentation(f.output, *seg, recordings, error, f.digits)) return fail(error);
  std::cerr << fmt::format(
      "mpgc segment: {} recordings -> {} segments of {} primitives (K by BIC) -> {}\n",
      recordings.size(), seg->segments.size(), seg->K, f.output);
  return kExitOk;
}

}  // namespace

void add_segment_command(Registry& registry) {
  auto f = std::make_shared<SegmentFlags>();
  auto* cmd = registry.root.add_subcommand(
      "segment", "Segment continuous recordings into primitives: library, demos and segments");
  cmd->add_option("RECORDINGS", f->recordings,
                  "One CSV per demonstration: a 'time' column and one column per DOF")
      ->required();
  cmd->add_option("-o,--output", f->output,
                  "Folder to write segments/, library.promp.json, demos.txt, segmentation.json")
      ->required();
  cmd->add_option("--categories", f->categories,
                  "Categories file of the library {\"categories\": [{name, dofs, threshold}]}");
  cmd->add_option("--names", f->names,
                  "Names file {\"NAME\": {\"recording\": FILE, \"t0\": s, \"t1\": s}}");
  cmd->add_option("--seed", f->seed, "Seed of the k-means++ starts")->capture_default_str();
  cmd->add_option("--basis", f->basis, "Basis functions per DOF")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  cmd->add_option("--basis-kind", f->kind, "rbf (strokes) or von_mises (rhythmic)")
      ->check(CLI::IsMember({"rbf", "von_mises"}))
      ->capture_default_str();
  cmd->add_option("--k-min", f->k_min, "Fewest primitives tried")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--k-max", f->k_max, "Most primitives tried")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--min-duration", f->min_duration,
                  "Shortest primitive, s (boundaries lie at least half of it apart)")
      ->check(CLI::Range(1e-6, 1e6))
      ->capture_default_str();
  cmd->add_option("--max-duration", f->max_duration, "Longest segment, s")
      ->check(CLI::Range(1e-6, 1e6))
      ->capture_default_str();
  cmd->add_option("--digits", f->digits, "Significant digits per number in the library")
      ->check(CLI::Range(6, 17))
      ->capture_default_str();
  cmd->callback([f, &registry] { registry.action = [f] { return run_segment(*f); }; });
}

}  // namespace mpg::cli
