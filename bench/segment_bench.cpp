// SPDX-License-Identifier: Apache-2.0
// bench_segment (issue 28 item 3): continuous recordings synthesised from the induction suite's
// tasks with their synthetic libraries (and the tic-tac-toe example), segmented by
// promp::segment_recordings at several noise levels: boundary F1 (a boundary counts within
// +-5 % of its segment's duration), the adjusted Rand index of the per-sample labels, K exact,
// and end to end (segment then induce against induce from the true labels: equal languages up
// to renaming). Usage: bench_segment [--tasks N] [--noise a,b,...] [--demos N] [--min-f1 X]
// [--no-induce] [--speed [--length S]] [--patience N]
//   [--criterion tempered|exact|tied|evidence|composite] [--prior-scale X] [--split-merge N]
//   [--diagnose]
//   [--only TASK,...]
#include <fmt/format.h>
#include <sys/resource.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench/suite/suite_run.hpp"
#include "bench/suite/task_suite.hpp"
#include "runtime/promp/segmentation.hpp"
#include "runtime/promp/segmentation_em.hpp"
#include "runtime/promp/synthesize.hpp"

using namespace mpg;

namespace {

struct Args {
  std::size_t tasks = 0;  // 0: every task of the suite
  std::vector<double> noise{0.001, 0.002, 0.005, 0.01};
  std::size_t demos = 20;
  double min_f1 = -1.0;   // with --min-f1: exit 1 when the mean F1 at the first level is lower
  bool speed = false;     // --speed: 10 recordings of 60 s at 100 Hz with 8 DOFs, timed
  bool induce = true;     // --no-induce: skip the end-to-end column (the ctest slice)
  bool diagnose = false;  // --diagnose: per task, the truth scored by the search's objective
  double length = 60.0;   // --length S: the speed test's recordings last about S seconds
  promp::SegmentationOptions options;  // --patience, --criterion, --prior-scale
  std::set<std::string> only;          // --only a,b,...: these tasks, with their full-run seeds
};

struct Score {
  double f1 = 0, ari = 0, seconds = 0;
  bool k_exact = false, end_to_end = false;
  int k_found = 0, k_true = 0;
};

// Boundary F1: a found interior boundary matches an unmatched true one within 5 % of the
// duration (samples) of the true segment it ends; greedy in order.
double boundary_f1(const std::vector<Eigen::Index>& truth, const std::vector<Eigen::Index>& found) {
  std::vector<char> used(truth.size(), 0);
  int tp = 0;
  for (size_t j = 1; j + 1 < found.size(); ++j) {
    for (size_t i = 1; i + 1 < truth.size(); ++i) {
      const double tol = 0.05 * static_cast<double>(truth[i] - truth[i - 1]);
      if (!used[i] && std::abs(static_cast<double>(found[j] - truth[i])) <= tol) {
        used[i] = 1;
        ++tp;
        break;
      }
    }
  }
  const double nt = static_cast<double>(truth.size()) - 2,
               nf = static_cast<double>(found.size()) - 2;
  if (nt + nf == 0) return 1.0;
  return 2.0 * tp / (nt + nf);
}

// Per-sample labels of a segmentation (the boundary sample goes to the later segment).
void sample_labels(const std::vector<Eigen::Index>& b, const std::vector<int>& l,
                   std::vector<int>& out) {
  for (size_t i = 0; i + 1 < b.size(); ++i)
    for (Eigen::Index t = b[i]; t < b[i + 1] + (i + 2 == b.size() ? 1 : 0); ++t)
      out.push_back(l[i]);
}

// --diagnose: the true labelling on the candidates nearest the true boundaries, scored by the
// EM's tempered objective (and after hard EM from it), against what the search found at the
// true K and at the chosen K. The search is at fault where the truth scores higher.
void diagnose(const std::vector<promp::SyntheticRecording>& recs,
              const std::vector<promp::Segment>& in, const promp::SegmentationOptions& options,
              const promp::Segmentation& seg, int k_true) {
  std::vector<std::vector<Eigen::Index>> bounds;
  std::vector<std::vector<int>> labels;
  for (const auto& r : recs) {
    bounds.push_back(r.boundaries);
    labels.push_back(r.labels);
  }
  auto truth = promp::segmentation_detail::score_labelling(in, options, bounds, labels);
  if (!truth) {
    std::fprintf(stderr, "    diagnose: %s\n", truth.error().c_str());
    return;
  }
  double found_ll = NAN, found_bic = NAN, chosen_bic = NAN, found_cbic = NAN, chosen_cbic = NAN;
  for (const auto& k : seg.scores) {
    if (k.K == k_true) {
      found_ll = k.log_likelihood;
      found_bic = k.bic;
      found_cbic = k.composite_bic;
    }
    if (k.K == seg.K) {
      chosen_bic = k.bic;
      chosen_cbic = k.composite_bic;
    }
  }
  std::fprintf(stderr,
               "    diagnose: K true %d found %d | at K true: search ln L %.1f BIC %.1f, truth "
               "ln L %.1f BIC %.1f (%d segments), EM from truth ln L %.1f BIC %.1f | chosen BIC "
               "%.1f | composite BIC: search at K true %.1f, truth %.1f, chosen %.1f | %s\n",
               k_true, seg.K, found_ll, found_bic, truth->log_likelihood, truth->bic,
               truth->segments, truth->em_log_likelihood, truth->em_bic, chosen_bic, found_cbic,
               truth->composite_bic, chosen_cbic,
               truth->em_log_likelihood > found_ll || std::isnan(found_ll) ? "search at fault"
                                                                           : "search ok");
}

Score run_task(const suite::Task* task, const promp::Library& lib,
               const std::vector<std::vector<int>>& sequences, double noise, std::uint64_t seed,
               const promp::SegmentationOptions& options, bool with_diagnosis) {
  std::mt19937_64 rng(seed);
  promp::SynthesisOptions so;
  so.noise = noise;
  std::vector<promp::SyntheticRecording> recs;
  std::vector<promp::Segment> in;
  for (const auto& s : sequences) {
    recs.push_back(promp::synthesize_recording(lib, s, so, rng));
    recs.back().recording.source = fmt::format("rec{}.csv", recs.size());
    in.push_back(recs.back().recording);
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto seg = promp::segment_recordings(in, options);
  Score sc;
  sc.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!seg) {
    std::fprintf(stderr, "segment: %s\n", seg.error().c_str());
    return sc;
  }
  std::vector<int> truth, found;
  std::set<int> used;
  double f1 = 0;
  for (size_t r = 0; r < recs.size(); ++r) {
    f1 += boundary_f1(recs[r].boundaries, seg->recordings[r].boundaries);
    sample_labels(recs[r].boundaries, recs[r].labels, truth);
    sample_labels(seg->recordings[r].boundaries, seg->recordings[r].labels, found);
    used.insert(recs[r].labels.begin(), recs[r].labels.end());
  }
  sc.f1 = f1 / static_cast<double>(recs.size());
  sc.ari = promp::adjusted_rand_index(truth, found);
  if (std::getenv("BENCH_SEGMENT_SCORES")) {
    std::fprintf(stderr, "    D %zu\n", lib.dof_names.size());
    for (const auto& k : seg->scores)
      std::fprintf(stderr,
                   "    K %d: ln L %.1f exact %.1f BIC %.1f segments %d evidence %.1f tied %.1f "
                   "d* %.1f composite %.1f\n",
                   k.K, k.log_likelihood, k.exact_log_likelihood, k.bic, k.segments, k.evidence,
                   k.tied_log_likelihood, k.effective_parameters, k.composite_bic);
  }
  sc.k_found = seg->K;
  sc.k_true = static_cast<int>(used.size());
  sc.k_exact = sc.k_found == sc.k_true;
  if (with_diagnosis) diagnose(recs, in, options, *seg, sc.k_true);
  if (task == nullptr) return sc;
  // End to end: every found label renamed to the true primitive it overlaps most.
  std::map<int, std::map<int, int>> overlap;
  for (size_t i = 0; i < truth.size(); ++i) ++overlap[found[i]][truth[i]];
  std::map<int, int> rename;
  for (auto& [f, m] : overlap)
    rename[f] = std::max_element(m.begin(), m.end(), [](auto& a, auto& b) {
                  return a.second < b.second;
                })->first;
  std::vector<suite::Sequence> true_demos, seg_demos;
  for (size_t r = 0; r < recs.size(); ++r) {
    suite::Sequence t, s;
    for (int l : recs[r].labels)
      t.push_back(
          static_cast<std::uint32_t>(lib.index_of(lib.primitives[static_cast<size_t>(l)].name)));
    for (int l : seg->recordings[r].labels) s.push_back(static_cast<std::uint32_t>(rename[l]));
    true_demos.push_back(std::move(t));
    seg_demos.push_back(std::move(s));
  }
  const induce::InduceOptions induce_options;
  const suite::Induced a = suite::induce_task(*task, true_demos, induce_options);
  const suite::Induced b = suite::induce_task(*task, seg_demos, induce_options);
  sc.end_to_end = suite::bounded_equal(a.grammar, 0, b.grammar, 0, 12, 20000);
  return sc;
}

// The speed figure of issue 28: 10 recordings of 60 s (--length) at 100 Hz over the 8 DOFs of
// the first mixed task's library, primitives drawn uniformly (grammar-free), segmented once.
int speed(const std::vector<suite::Task>& tasks, const Args& args) {
  const suite::Task& task = tasks[std::size_t{6} * 6];
  const promp::Library lib = suite::task_library(task);
  std::mt19937_64 rng(5);
  std::vector<promp::Segment> in;
  for (int r = 0; r < 10; ++r) {
    const int count = static_cast<int>(std::lround(args.length));  // about 1 s per primitive
    std::vector<int> seq;
    seq.reserve(static_cast<size_t>(count));
    for (int i = 0; i < count; ++i) seq.push_back(static_cast<int>(rng() % lib.primitives.size()));
    in.push_back(promp::synthesize_recording(lib, seq, {}, rng).recording);
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto seg = promp::segment_recordings(in, args.options);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!seg) return 1;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf(
      "speed: 10 recordings of %.1f s (%ld samples) x %zu DOFs: %.2f s, K = %d (true %zu), "
      "peak resident %.1f MB\n",
      in[0].demo.time(in[0].demo.time.size() - 1), static_cast<long>(in[0].demo.time.size()),
      lib.dof_names.size(), s, seg->K, lib.primitives.size(),
      static_cast<double>(usage.ru_maxrss) / 1024.0);
  return 0;
}

bool parse(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--speed" || arg == "--no-induce" || arg == "--diagnose") {
      if (arg == "--speed") a.speed = true;
      if (arg == "--no-induce") a.induce = false;
      if (arg == "--diagnose") a.diagnose = true;
      continue;
    }
    if (i + 1 >= argc) return false;
    if (arg == "--tasks") {
      a.tasks = std::strtoul(argv[++i], nullptr, 10);
    } else if (arg == "--demos") {
      a.demos = std::strtoul(argv[++i], nullptr, 10);
    } else if (arg == "--length") {
      a.length = std::atof(argv[++i]);
      if (!(a.length >= 1.0)) return false;
    } else if (arg == "--criterion") {
      using C = promp::SegmentationOptions::KCriterion;
      const std::string c = argv[++i];
      if (c != "tempered" && c != "exact" && c != "tied" && c != "evidence" && c != "composite")
        return false;
      a.options.criterion = c == "tempered"   ? C::TemperedBic
                            : c == "exact"    ? C::ExactBic
                            : c == "tied"     ? C::TiedBic
                            : c == "evidence" ? C::Evidence
                                              : C::CompositeBic;
    } else if (arg == "--prior-scale") {
      a.options.prior_scale = std::atof(argv[++i]);
    } else if (arg == "--only") {
      std::istringstream in(argv[++i]);
      std::string item;
      while (std::getline(in, item, ',')) a.only.insert(item);
    } else if (arg == "--split-merge") {
      a.options.split_merge_candidates = std::atoi(argv[++i]);
    } else if (arg == "--patience") {
      a.options.patience = std::atoi(argv[++i]);
    } else if (arg == "--min-f1") {
      a.min_f1 = std::atof(argv[++i]);
    } else if (arg == "--noise") {
      a.noise.clear();
      std::istringstream in(argv[++i]);
      std::string item;
      while (std::getline(in, item, ',')) a.noise.push_back(std::atof(item.c_str()));
    } else {
      return false;
    }
  }
  return !a.noise.empty();
}

int run_bench(int argc, char** argv) {
  Args args;
  if (!parse(argc, argv, args)) {
    std::fprintf(
        stderr,
        "usage: bench_segment [--tasks N] [--noise a,b,...] [--demos N] [--min-f1 X] "
        "[--no-induce] [--speed [--length S]] [--patience N] "
        "[--criterion tempered|exact|tied|evidence|composite] [--prior-scale X] [--split-merge N] "
        "[--diagnose] [--only TASK,...]\n");
    return 2;
  }
  std::vector<suite::Task> tasks = suite::make_suite(1);
  if (args.speed) return speed(tasks, args);
  if (args.tasks > 0 && args.tasks < tasks.size()) {
    // Interleave the families: task k of family f is at 6 f + k.
    std::vector<suite::Task> pick;
    for (std::size_t i = 0; pick.size() < args.tasks; ++i)
      pick.push_back(tasks[(i % 7) * 6 + (i / 7) % 6]);
    tasks = std::move(pick);
  }
  std::vector<promp::Library> libs;
  libs.reserve(tasks.size());
  for (const auto& t : tasks) libs.push_back(suite::task_library(t));
  std::printf(
      "| noise (sd) | tasks | boundary F1 | ARI | K exact | end-to-end equal | s per task |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  double first_f1 = 0;
  for (size_t level = 0; level < args.noise.size(); ++level) {
    const double noise = args.noise[level];
    double f1 = 0, ari = 0, secs = 0;
    int k = 0, e2e = 0;
    for (size_t t = 0; t < tasks.size(); ++t) {
      if (!args.only.empty() && !args.only.count(tasks[t].name)) continue;
      std::vector<std::vector<int>> seqs;
      for (const auto& d : suite::sample_demonstrations(tasks[t], args.demos, 1)) {
        std::vector<int> s;
        s.reserve(d.size());
        for (auto x : d) s.push_back(libs[t].index_of(tasks[t].alphabet[x]));
        seqs.push_back(std::move(s));
      }
      const Score sc = run_task(args.induce ? &tasks[t] : nullptr, libs[t], seqs, noise, 7 + t,
                                args.options, args.diagnose);
      f1 += sc.f1;
      ari += sc.ari;
      secs += sc.seconds;
      k += sc.k_exact;
      e2e += sc.end_to_end;
      if (std::getenv("BENCH_SEGMENT_VERBOSE"))
        std::fprintf(stderr, "  %s noise %g: F1 %.3f ARI %.3f K %d (true %d) e2e %s\n",
                     tasks[t].name.c_str(), noise, sc.f1, sc.ari, sc.k_found, sc.k_true,
                     sc.end_to_end ? "equal" : "differs");
    }
    const double n = static_cast<double>(args.only.empty() ? tasks.size() : args.only.size());
    if (level == 0) first_f1 = f1 / n;
    std::printf("| %g | %.0f | %.3f | %.3f | %.0f %% | %.0f %% | %.2f |\n", noise, n, f1 / n,
                ari / n, 100.0 * k / n, 100.0 * e2e / n, secs / n);
  }
  return args.min_f1 >= 0 && first_f1 < args.min_f1 ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run_bench(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_segment: %s\n", e.what());
    return 1;
  }
}
