// SPDX-License-Identifier: Apache-2.0
// `mpgc promp learn|show|connect`: learn a ProMP library from CSV segments, print it, and print
// its connectivity (Sec. 5-6) for a demonstrations file (tools/). Thin layer over mpg::promp.
#include <fmt/format.h>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "report/figures.hpp"
#include "runtime/promp/connectivity.hpp"
#include "runtime/promp/connectivity_output.hpp"
#include "runtime/promp/demos.hpp"
#include "runtime/promp/library.hpp"
#include "runtime/promp/segments.hpp"
#include "tools/mpgc/driver.hpp"
#include "util/files.hpp"

namespace mpg::cli {

namespace {

// CLI11's PositiveNumber prints the whole double range; this says what is wrong.
const CLI::Validator kPositive(
    [](std::string& value) -> std::string {
      try {
        if (std::stod(value) > 0.0) return {};
      } catch (const std::exception&) {
      }
      return "must be a number > 0, got " + value;
    },
    "> 0");

int fail(const std::string& message) {
  print_command_error("promp", message);
  return kExitDiagnostics;
}

// Expands directories to their *.csv files (sorted); keeps files as given.
bool collect_segment_files(const std::vector<std::string>& inputs, std::vector<std::string>& out,
                           std::string& error) {
  namespace fs = std::filesystem;
  for (const std::string& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(in, ec))
        if (e.path().extension() == ".csv") found.push_back(e.path().string());
      if (ec) {
        error = fmt::format("{}: {}", in, ec.message());
        return false;
      }
      if (found.empty()) {
        error = fmt::format("{}: no .csv segments in this folder", in);
        return false;
      }
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
    } else {
      out.push_back(in);
    }
  }
  return true;
}

std::string dof_list(const std::vector<int>& dofs) {
  std::string s;
  for (size_t i = 0; i < dofs.size(); ++i) s += fmt::format("{}{}", i ? "," : "", dofs[i]);
  return s;
}

int run_learn(const std::vector<std::string>& inputs, const std::string& output, int basis_n,
              const std::string& kind, const std::string& categories_path, int digits) {
  std::vector<std::string> files;
  std::string error;
  if (!collect_segment_files(inputs, files, error)) return fail(error);
  std::vector<promp::Segment> segments;
  for (const std::string& f : files) {
    auto s = promp::read_segment_csv(f);
    if (!s) return fail(s.error());
    segments.push_back(std::move(s).value());
  }
  const std::vector<std::string>& dofs = segments.front().dof_names;
  std::vector<promp::Category> categories;
  if (categories_path.empty()) {
    categories = promp::all_dofs_category(static_cast<int>(dofs.size()));
  } else {
    std::string read_error;
    auto text = read_file(categories_path, read_error);
    if (!text) return fail(read_error);
    auto cats = promp::parse_categories(*text, categories_path, dofs);
    if (!cats) return fail(cats.error());
    categories = std::move(cats).value();
  }
  promp::LearnOptions options;
  options.basis = promp::make_basis(*promp::basis_kind_from_name(kind), basis_n);
  auto lib = promp::learn_library(segments, options, std::move(categories));
  if (!lib) return fail(lib.error());
  if (auto bad = promp::check_library(*lib))
    return fail(fmt::format("learned library is invalid: {}", *bad));
  if (!write_file_atomic(output, promp::library_to_json(*lib, digits), error)) return fail(error);
  std::cerr << fmt::format(
      "mpgc promp: learned {} primitives over {} DOFs from {} segments -> {}\n",
      lib->primitives.size(), dofs.size(), segments.size(), output);
  return kExitOk;
}

int run_show(const std::string& path, const std::string& plot, const std::string& psi_plot) {
  auto lib = promp::load_library(path);
  if (!lib) return fail(lib.error());
  std::string error;
  if (!plot.empty() && !report::write_figure(report::library_figure(*lib, path), plot, error))
    return fail(error);
  if (!psi_plot.empty() &&
      !report::write_figure(report::psi_vel_figure(*lib, path + ": psi_vel per DOF (Eq. 7-8)"),
                            psi_plot, error))
    return fail(error);
  std::cout << fmt::format("{}: schema version {}, {} DOFs, {} primitives, {} categories\n", path,
                           promp::kLibrarySchemaVersion, lib->dof_names.size(),
                           lib->primitives.size(), lib->categories.size());
  std::cout << "\ncategories:\n";
  for (const auto& c : lib->categories) {
    std::string names;
    for (int d : c.dofs)
      names += (names.empty() ? "" : ",") + lib->dof_names[static_cast<size_t>(d)];
    std::cout << fmt::format("  {:<10} threshold {:<6g} DOFs {} ({})\n", c.name, c.threshold,
                             dof_list(c.dofs), names);
  }
  size_t width = 9;
  for (const auto& p : lib->primitives) width = std::max(width, p.name.size());
  std::cout << "\nprimitives (psi_vel per DOF, Eq. 7, units/s):\n";
  std::string header = fmt::format("  {:<{}} {:>9} {:>7} {:>5}  {:<12}", "name", width, "basis",
                                   "dur[s]", "demos", "categories");
  for (const auto& d : lib->dof_names) header += fmt::format(" {:>7}", d.substr(0, 7));
  std::cout << header << "\n";
  for (const auto& p : lib->primitives) {
    const Eigen::VectorXd psi = promp::psi_vel(p);
    std::string cats;
    for (int c : promp::assign_categories(psi, lib->categories))
      cats += (cats.empty() ? "" : ",") + lib->categories[static_cast<size_t>(c)].name;
    std::string row =
        fmt::format("  {:<{}} {:>9} {:>7.3f} {:>5}  {:<12}", p.name, width,
                    fmt::format("{}/{}", promp::basis_kind_name(p.basis.kind), p.basis.n),
                    p.duration, p.n_demos, cats.empty() ? "-" : cats);
    for (Eigen::Index d = 0; d < psi.size(); ++d) row += fmt::format(" {:>7.3f}", psi(d));
    std::cout << row << "\n";
  }
  return kExitOk;
}

int run_connect(const std::string& path, const std::string& demos_path, double alpha, double n_std,
                bool as_json, const std::string& plot) {
  auto lib = promp::load_library(path);
  if (!lib) return fail(lib.error());
  std::string read_error;
  auto text = read_file(demos_path, read_error);
  if (!text) return fail(read_error);
  auto demos = promp::read_demos(*text, lib->names(), demos_path);
  if (!demos) return fail(demos.error());
  promp::ConnectivityOptions options;
  options.alpha = alpha;
  options.n_std = n_std;
  auto rel = promp::compute_connectivity(*lib, *demos, options);
  if (!rel) return fail(fmt::format("{}: {}", path, rel.error()));
  std::string error;
  if (!plot.empty() &&
      !report::write_figure(
          report::overlap_figure(*rel, *demos, path + ": transition overlap (Fig. 6)"), plot,
          error))
    return fail(error);
  if (rel->epsilon <= 0.0) {
    std::cerr << "mpgc promp: warning: epsilon is 0 (a demonstrated pair does not overlap at all), "
                 "so every "
                 "pair that shares a category counts as connectible\n";
  }
  std::cout << (as_json ? promp::connectivity_json(*rel, path) : promp::format_connectivity(*rel));
  return kExitOk;
}

}  // namespace

void add_promp_command(Registry& registry) {
  auto* promp_cmd =
      registry.root.add_subcommand("promp", "Learn, inspect and connect ProMP libraries");
  promp_cmd->require_subcommand(1);

  struct LearnOptions {
    std::vector<std::string> segments;
    std::string output;
    int basis = 10;
    std::string kind = "rbf";
    std::string categories;
    int digits = 10;
  };
  auto learn = std::make_shared<LearnOptions>();
  auto* learn_cmd =
      promp_cmd->add_subcommand("learn", "Learn a library from CSV segments (files or folders)");
  learn_cmd->add_option("SEGMENTS", learn->segments, "CSV segment files or folders of them")
      ->required();
  learn_cmd->add_option("-o,--output", learn->output, "Library file to write (- for stdout)")
      ->required();
  learn_cmd->add_option("--basis", learn->basis, "Basis functions per DOF")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  learn_cmd->add_option("--basis-kind", learn->kind, "rbf (strokes) or von_mises (rhythmic)")
      ->check(CLI::IsMember({"rbf", "von_mises"}))
      ->capture_default_str();
  learn_cmd->add_option("--categories", learn->categories,
                        "Categories file {\"categories\": [{name, dofs, threshold}]}");
  learn_cmd->add_option("--digits", learn->digits, "Significant digits per number in the file")
      ->check(CLI::Range(6, 17))
      ->capture_default_str();
  learn_cmd->callback([learn, &registry] {
    registry.action = [learn] {
      return run_learn(learn->segments, learn->output, learn->basis, learn->kind, learn->categories,
                       learn->digits);
    };
  });

  struct ShowOptions {
    std::string library, plot, psi_plot;
  };
  auto show = std::make_shared<ShowOptions>();
  auto* show_cmd =
      promp_cmd->add_subcommand("show", "Print the primitives, categories and psi_vel per DOF");
  show_cmd->add_option("LIBRARY", show->library, "Library file")->required();
  show_cmd->add_option("--plot", show->plot,
                       "Figure of every primitive's mean +- 2 sigma per DOF (.svg or .png)");
  show_cmd->add_option("--plot-psi", show->psi_plot,
                       "Figure of psi_vel per DOF against the thresholds (.svg or .png)");
  show_cmd->callback([show, &registry] {
    registry.action = [show] { return run_show(show->library, show->plot, show->psi_plot); };
  });

  struct ConnectOptions {
    std::string library;
    std::string demos;
    double alpha = 0.95;
    double n_std = 2.0;
    bool json = false;
    std::string plot;
  };
  auto connect = std::make_shared<ConnectOptions>();
  auto* connect_cmd = promp_cmd->add_subcommand(
      "connect", "Print the overlap matrix, the threshold and the Con sets (Sec. 6)");
  connect_cmd->add_option("LIBRARY", connect->library, "Library file")->required();
  connect_cmd->add_option("--demos", connect->demos, "Demonstrations: one per line, '#' comments")
      ->required();
  connect_cmd->add_option("--alpha", connect->alpha, "epsilon = alpha * min demonstrated overlap")
      ->check(kPositive)
      ->capture_default_str();
  connect_cmd->add_option("--n-std", connect->n_std, "Interval half-width in standard deviations")
      ->check(kPositive)
      ->capture_default_str();
  connect_cmd->add_flag("--json", connect->json, "Print JSON instead of tables");
  connect_cmd->add_option("--plot", connect->plot,
                          "Heat map of the overlap per category (.svg or .png)");
  connect_cmd->callback([connect, &registry] {
    registry.action = [connect] {
      return run_connect(connect->library, connect->demos, connect->alpha, connect->n_std,
                         connect->json, connect->plot);
    };
  });
}

}  // namespace mpg::cli
