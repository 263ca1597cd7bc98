// SPDX-License-Identifier: Apache-2.0
// gen_promp_data: the seeded example-data generator (tools/). Simulates a 7-DOF arm with a 1-DOF
// hand performing the demonstrations of examples/<task>/demos.txt, writes the CSV segments,
// learns the library with mpg::promp and checks the designed categories and connectivity
// (docs/figures/ is drawn by mpgc: scripts/figures.sh).
// Usage: gen_promp_data [REPO_ROOT] [--seed N] [--recordings] (--recordings: only the
// continuous recordings of examples/tictactoe/recordings/ for `mpgc segment`)
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "runtime/promp/connectivity.hpp"
#include "runtime/promp/demos.hpp"
#include "runtime/promp/library.hpp"
#include "runtime/promp/promp.hpp"
#include "runtime/promp/segments.hpp"
#include "tools/gen_promp_data/simulate.hpp"
#include "tools/gen_promp_data/tasks.hpp"
#include "util/files.hpp"

namespace fs = std::filesystem;
using namespace mpg;

namespace {

constexpr int kDemosPerPrimitive = 10;  // segments shipped per primitive
constexpr int kDigits = 5;              // significant digits in the CSVs

/// Writes through the project's one writer (util/files.hpp); prints its error.
bool write_text(const fs::path& path, const std::string& text) {
  std::string error;
  if (write_file_atomic(path.string(), text, error)) return true;
  std::fprintf(stderr, "gen_promp_data: %s\n", error.c_str());
  return false;
}

struct Report {
  int failures = 0;
  void check(bool ok, const std::string& what) {
    if (!ok) ++failures;
    std::printf("  [%s] %s\n", ok ? "ok" : "FAIL", what.c_str());
  }
};

/// Reads a whole file through the project's one reader; prints its error.
std::optional<std::string> read_text(const fs::path& path) {
  std::string error;
  auto text = read_file(path.string(), error);
  if (!text) std::fprintf(stderr, "gen_promp_data: %s\n", error.c_str());
  return text;
}

/// The task's demos.txt, its lines as indices into `names`; prints why it cannot.
std::optional<std::vector<std::vector<int>>> read_task_demos(
    const fs::path& dir, const std::vector<std::string>& names) {
  const fs::path path = dir / "demos.txt";
  auto text = read_text(path);
  if (!text) return std::nullopt;
  auto demos = promp::read_demos(*text, names, path.string());
  if (!demos) {
    std::fprintf(stderr, "%s\n", demos.error().c_str());
    return std::nullopt;
  }
  return std::move(demos).value();
}

/// The primitives' names, in the task's order.
std::vector<std::string> primitive_names(const gen::Task& task) {
  std::vector<std::string> names;
  for (const auto& entry : task.primitives) names.push_back(entry.first);
  return names;
}

/// The robot at rest where a recording begins: parked near home (looser than home's own precise
/// end), the hand open.
Eigen::VectorXd rest_state(const gen::Task& task, std::mt19937_64& rng) {
  auto normal = [](std::mt19937_64& g) { return promp::standard_normal(g); };
  const gen::PrimitiveSpec& home = task.primitives.at("home");
  Eigen::VectorXd state(8);
  for (int j = 0; j < 7; ++j) state(j) = home.goal(j) + 0.02 * normal(rng);
  state(7) = 0.02 * normal(rng);
  return state;
}

/// Replays the demonstrations (every line starts at rest) until every primitive has
/// kDemosPerPrimitive segments.
std::map<std::string, std::vector<promp::Segment>> replay_segments(
    const gen::Task& task, const std::vector<std::vector<int>>& demos,
    const std::vector<std::string>& names, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::map<std::string, std::vector<promp::Segment>> segments;
  auto done = [&] {
    return std::all_of(task.primitives.begin(), task.primitives.end(), [&](const auto& kv) {
      return segments[kv.first].size() >= static_cast<size_t>(kDemosPerPrimitive);
    });
  };
  for (int pass = 0; pass < 20 && !done(); ++pass) {
    for (const auto& demo : demos) {
      Eigen::VectorXd state = rest_state(task, rng);
      double clock = 0.0;
      for (int index : demo) {
        const std::string& name = names[static_cast<std::size_t>(index)];
        promp::Segment seg = gen::simulate(name, task.primitives.at(name), state, clock, rng);
        auto& list = segments[name];
        if (list.size() < static_cast<size_t>(kDemosPerPrimitive)) list.push_back(std::move(seg));
      }
    }
  }
  return segments;
}

/// Replaces the CSVs of segments/ by `segments`, then learns the library from the shipped files,
/// exactly as `mpgc promp learn` would, and writes and reloads it.
std::optional<promp::Library> ship_library(
    const gen::Task& task, const fs::path& dir,
    const std::map<std::string, std::vector<promp::Segment>>& segments) {
  const fs::path seg_dir = dir / "segments";
  fs::create_directories(seg_dir);
  for (const auto& entry : fs::directory_iterator(seg_dir))
    if (entry.path().extension() == ".csv") fs::remove(entry.path());
  for (const auto& [name, list] : segments)
    for (size_t k = 0; k < list.size(); ++k) {
      const fs::path file = seg_dir / fmt::format("{}_{:02}.csv", name, k + 1);
      if (!write_text(file, promp::segment_to_csv(list[k], kDigits))) return std::nullopt;
    }
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(seg_dir))
    if (entry.path().extension() == ".csv") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::vector<promp::Segment> read_back;
  for (const auto& f : files) {
    auto s = promp::read_segment_csv(f.string());
    if (!s) {
      std::fprintf(stderr, "%s\n", s.error().c_str());
      return std::nullopt;
    }
    read_back.push_back(std::move(s).value());
  }
  auto cats_text = read_text(dir / "categories.json");
  if (!cats_text) return std::nullopt;
  auto cats =
      promp::parse_categories(*cats_text, (dir / "categories.json").string(), gen::dof_names());
  if (!cats) {
    std::fprintf(stderr, "%s\n", cats.error().c_str());
    return std::nullopt;
  }
  auto lib = promp::learn_library(read_back, gen::learn_options(), *cats);
  if (!lib) {
    std::fprintf(stderr, "%s\n", lib.error().c_str());
    return std::nullopt;
  }
  const fs::path lib_path = dir / (task.name + ".promp.json");
  if (!write_text(lib_path, promp::library_to_json(*lib, 7))) return std::nullopt;
  auto loaded = promp::load_library(lib_path.string());
  if (!loaded) {
    std::fprintf(stderr, "reloading: %s\n", loaded.error().c_str());
    return std::nullopt;
  }
  std::printf("  %zu segments, %zu primitives", files.size(), loaded->primitives.size());
  return std::move(loaded).value();
}

/// Checks the designed categories and connectivity against the learned library's; the number
/// of failed checks.
int check_design(const gen::Task& task, const promp::Library& library,
                 const std::vector<std::vector<int>>& demos) {
  auto rel = promp::compute_connectivity(library, demos);
  if (!rel) {
    std::fprintf(stderr, "%s\n", rel.error().c_str());
    return 1;
  }
  std::printf(", epsilon = %.3f (min pair %s -> %s)\n", rel->epsilon,
              rel->primitives[static_cast<size_t>(rel->min_pair_from)].c_str(),
              rel->primitives[static_cast<size_t>(rel->min_pair_to)].c_str());
  Report report;
  const int arm = 0, hand = 1;
  for (size_t i = 0; i < rel->primitives.size(); ++i) {
    const bool is_arm = task.primitives.at(rel->primitives[i]).arm;
    const auto& psi = rel->psi_vel[i];
    report.check(
        rel->categories[i] == std::vector<int>{is_arm ? arm : hand},
        fmt::format("{} is exactly {} (psi arm max {:.3f}, hand {:.3f})", rel->primitives[i],
                    is_arm ? "arm" : "hand", psi.head(7).maxCoeff(), psi(7)));
  }
  auto idx = [&](const std::string& n) { return library.index_of(n); };
  for (const auto& [a, b] : promp::demonstrated_pairs(demos, rel->categories)) {
    report.check(rel->connectible(a, b),
                 fmt::format("demonstrated {} -> {} connects (overlap {:.3f})",
                             rel->primitives[static_cast<size_t>(a)],
                             rel->primitives[static_cast<size_t>(b)], rel->overlap(a, b)));
  }
  for (const auto& [a, b] : task.incompatible) {
    report.check(!rel->connectible(idx(a), idx(b)),
                 fmt::format("designed-incompatible {} -> {} does not connect (overlap {:.3f})", a,
                             b, rel->overlap(idx(a), idx(b))));
  }
  for (const auto& [a, b] : task.compatible_unseen) {
    report.check(rel->connectible(idx(a), idx(b)),
                 fmt::format("undemonstrated {} -> {} connects (overlap {:.3f})", a, b,
                             rel->overlap(idx(a), idx(b))));
  }
  return report.failures;
}

int run_task(const gen::Task& task, const fs::path& root, std::uint64_t seed) {
  const fs::path dir = root / "examples" / task.name;
  std::printf("== %s\n", task.name.c_str());
  const std::vector<std::string> names = primitive_names(task);
  auto demos = read_task_demos(dir, names);
  if (!demos) return 1;
  auto library = ship_library(task, dir, replay_segments(task, *demos, names, seed));
  if (!library) return 1;
  auto resolved = read_task_demos(dir, library->names());
  if (!resolved) return 1;
  return check_design(task, *library, *resolved) == 0 ? 0 : 1;
}

// Continuous recordings for `mpgc segment` (docs/tutorial.md): every distinct demonstration
// of demos.txt four times, each one simulated run from home, the primitives joined where the last
// ended, in recordings/turn_NN.csv.
int run_recordings(const gen::Task& task, const fs::path& root, std::uint64_t seed) {
  const fs::path dir = root / "examples" / task.name;
  const std::vector<std::string> names = primitive_names(task);
  auto demos = read_task_demos(dir, names);
  if (!demos) return 1;
  std::vector<std::vector<int>> order;
  for (const auto& d : *demos)
    if (std::find(order.begin(), order.end(), d) == order.end()) order.push_back(d);
  std::mt19937_64 rng(seed);
  const fs::path out = dir / "recordings";
  fs::create_directories(out);
  int n = 0;
  for (int copy = 0; copy < 4; ++copy) {
    for (const auto& demo : order) {
      Eigen::VectorXd state = rest_state(task, rng);
      double clock = 0.0;
      promp::Segment rec;
      rec.dof_names = gen::dof_names();
      std::vector<double> time;
      std::vector<Eigen::RowVectorXd> rows;
      for (int index : demo) {
        const std::string& name = names[static_cast<std::size_t>(index)];
        const promp::Segment seg = gen::simulate(name, task.primitives.at(name), state, clock, rng);
        for (Eigen::Index t = time.empty() ? 0 : 1; t < seg.demo.time.size(); ++t) {
          time.push_back(seg.demo.time(t));
          rows.push_back(seg.demo.positions.row(t));
        }
      }
      rec.demo.time =
          Eigen::Map<const Eigen::VectorXd>(time.data(), static_cast<Eigen::Index>(time.size()));
      rec.demo.positions.resize(static_cast<Eigen::Index>(rows.size()), 8);
      for (size_t t = 0; t < rows.size(); ++t)
        rec.demo.positions.row(static_cast<Eigen::Index>(t)) = rows[t];
      if (!write_text(out / fmt::format("turn_{:02}.csv", ++n),
                      promp::segment_to_csv(rec, kDigits)))
        return 1;
    }
  }
  std::printf("== %s: %d recordings in %s\n", task.name.c_str(), n, out.string().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // A --seed that is not a number (std::stoull) or a file system error ends with a message.
  try {
    fs::path root = ".";
    std::uint64_t seed = 20260514;
    bool recordings = false;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--seed" && i + 1 < argc) {
        seed = std::stoull(argv[++i]);
      } else if (arg == "--recordings") {
        recordings = true;
      } else if (arg == "-h" || arg == "--help") {
        std::printf("usage: gen_promp_data [REPO_ROOT] [--seed N] [--recordings]\n");
        return 0;
      } else if (arg == "-") {  // the output is a folder of files, not one stream
        std::fprintf(stderr, "gen_promp_data: REPO_ROOT is a folder; '-' (stdout) cannot be one\n");
        return 2;
      } else {
        root = arg;
      }
    }
    if (recordings) return run_recordings(gen::tictactoe_task(), root, seed + 2);
    int rc = 0;
    rc |= run_task(gen::tictactoe_task(), root, seed);
    rc |= run_task(gen::assembly_task(), root, seed + 1);
    return rc;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gen_promp_data: %s\n", e.what());
    return 1;
  }
}
