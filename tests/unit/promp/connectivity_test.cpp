// SPDX-License-Identifier: Apache-2.0
// Unit tests of categories and connectivity (runtime/promp/categories.hpp, connectivity.hpp):
// interval overlap closed forms, Eq. 7-8 on hand-built primitives, the demonstrated threshold,
// the category-skipping sequence check of Sec. 6, and the table and JSON of connectivity_output.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "runtime/promp/categories.hpp"
#include "runtime/promp/connectivity.hpp"
#include "runtime/promp/connectivity_output.hpp"
#include "runtime/promp/learn.hpp"

using namespace mpg::promp;

namespace {

// A 2-DOF primitive moving DOF `moving` linearly from `from` to `to` (other DOF constant at
// `rest`), with weight spread `sd` on the moving DOF and 0.01 on the other.
ProMP line_promp(std::string name, int moving, double from, double to, double rest, double sd) {
  ProMP p;
  p.name = std::move(name);
  p.basis = make_basis(BasisKind::Rbf, 6);
  p.n_dofs = 2;
  p.duration = 1.0;
  // Least-squares weights of the straight line, so that the ends sit where they should.
  const Eigen::VectorXd z = Eigen::VectorXd::LinSpaced(101, 0.0, 1.0);
  Eigen::MatrixXd tau(101, 2);
  tau.col(moving) = (from + (to - from) * z.array()).matrix();
  tau.col(1 - moving).setConstant(rest);
  const Eigen::MatrixXd W = ridge_weights(basis_matrix(p.basis, z), tau, 1e-9);
  p.mu_w.resize(12);
  p.mu_w << W.col(0), W.col(1);
  p.Sigma_w = 1e-4 * Eigen::MatrixXd::Identity(12, 12);  // the resting DOF: sd 0.01
  p.Sigma_w.block(Eigen::Index{moving} * 6, Eigen::Index{moving} * 6, 6, 6)
      .diagonal()
      .setConstant(sd * sd);
  p.Sigma_obs = 1e-6 * Eigen::MatrixXd::Identity(2, 2);
  return p;
}

Library two_chain_library() {
  Library lib;
  lib.dof_names = {"arm", "hand"};
  lib.categories = {Category{"arm", {0}, 0.1}, Category{"hand", {1}, 0.1}};
  lib.primitives = {
      line_promp("reach", 0, 0.0, 1.0, 0.0, 0.01),  // arm 0 -> 1
      line_promp("close", 1, 0.0, 1.0, 1.0, 0.01),  // hand 0 -> 1 (arm parked at 1)
      line_promp("back", 0, 1.0, 0.0, 1.0, 0.01),   // arm 1 -> 0
      line_promp("open", 1, 1.0, 0.0, 0.0, 0.01),   // hand 1 -> 0
      line_promp("far", 0, 0.0, 3.0, 0.0, 0.1),     // arm 0 -> 3, wide start
  };
  return lib;
}

}  // namespace

TEST_CASE("interval overlap closed forms", "[promp][connectivity]") {
  CHECK(interval_overlap(0.0, 1.0, 0.0, 1.0, 2.0) == Approx(1.0));
  CHECK(interval_overlap(0.0, 1.0, 2.0, 1.0, 2.0) == Approx(0.5));  // [-2,2] vs [0,4]
  CHECK(interval_overlap(0.0, 1.0, 10.0, 1.0, 2.0) == 0.0);
  CHECK(interval_overlap(0.0, 1.0, 0.0, 10.0, 2.0) == Approx(1.0));  // covered by a wide b
  CHECK(interval_overlap(0.0, 10.0, 0.0, 1.0, 2.0) == Approx(0.1));  // normalised by a
  CHECK(interval_overlap(0.0, 1.0, 1.0, 1.0, 1.0) == Approx(0.5));
  CHECK(interval_overlap(0.5, 0.0, 0.0, 1.0, 2.0) == 1.0);  // zero width inside
  CHECK(interval_overlap(5.0, 0.0, 0.0, 1.0, 2.0) == 0.0);
}

TEST_CASE("psi_vel is the peak |mean| + 2 sd velocity (Eq. 7)", "[promp][categories]") {
  const ProMP p = line_promp("reach", 0, 0.0, 1.0, 0.5, 1e-4);
  const Eigen::VectorXd psi = psi_vel(p, 400);
  // A linear ramp over 1 s: |velocity| peaks near 1 unit/s (normalised RBFs ripple a little).
  CHECK(psi(0) == Approx(1.0).margin(0.25));
  CHECK(psi(1) < 0.1);  // the constant DOF: only the spread and Sigma_obs terms
  CHECK(psi(1) >= 2.0 * std::sqrt(p.Sigma_obs(1, 1)));
  ProMP slow = p;
  slow.duration = 2.0;
  CHECK(psi_vel(slow, 400)(0) == Approx(psi(0) / 2.0).epsilon(0.02));
}

TEST_CASE("categories follow the thresholds (Eq. 8)", "[promp][categories]") {
  Eigen::Vector3d psi(0.5, 0.05, 0.2);
  const std::vector<Category> cats{{"a", {0}, 0.4}, {"b", {1}, 0.1}, {"c", {1, 2}, 0.1}};
  CHECK(assign_categories(psi, cats) == std::vector<int>{0, 2});
  psi(0) = 0.4;  // strictly above the threshold
  CHECK(assign_categories(psi, cats) == std::vector<int>{2});
  CHECK(check_categories(cats, 3) == std::nullopt);
  CHECK(check_categories(cats, 2).has_value());
}

TEST_CASE("demonstrated pairs skip other categories", "[promp][connectivity]") {
  // categories: 0 arm, 1 hand, 2 both
  const std::vector<std::vector<int>> cats{{0}, {1}, {0}, {1}, {0, 1}};
  const auto pairs = demonstrated_pairs({{0, 1, 2, 3, 0}, {4, 4}}, cats);
  const std::vector<std::pair<int, int>> expected{{0, 2}, {2, 0}, {1, 3}, {4, 4}};
  CHECK(pairs == expected);
}

TEST_CASE("connectivity on a two-chain library", "[promp][connectivity]") {
  const Library lib = two_chain_library();
  // reach close back open, twice; "far" is never demonstrated.
  const std::vector<std::vector<int>> demos{{0, 1, 2, 3, 0, 1, 2, 3}};
  auto rel = compute_connectivity(lib, demos);
  REQUIRE(rel.ok());
  CHECK(rel->categories == std::vector<std::vector<int>>{{0}, {1}, {0}, {1}, {0}});
  // Disjoint categories are not subject to connectivity.
  CHECK_FALSE(rel->subject(0, 1));
  CHECK(std::isnan(rel->overlap(0, 1)));
  CHECK(rel->overlap(0, 2) == Approx(1.0).margin(1e-3));  // reach ends at 1, back starts at 1
  CHECK(rel->overlap(0, 4) < 1e-9);                       // reach ends at 1, far starts at 0
  CHECK(rel->epsilon == Approx(0.95 * rel->overlap(rel->min_pair_from, rel->min_pair_to)));
  CHECK(rel->connectible(0, 2));
  CHECK(rel->connectible(2, 0));
  CHECK(rel->connectible(2, 4));  // back ends at 0 where far starts: connectible, never seen
  CHECK_FALSE(rel->connectible(0, 4));
  CHECK_FALSE(rel->connectible(0, 0));
  CHECK(rel->connectible(1, 3));
  CHECK_FALSE(rel->connectible(1, 1));
  CHECK(rel->con_forward[2] == std::vector<int>{0, 4});
  CHECK(rel->con_backward[0] == std::vector<int>{2});
  // Sequences: hand primitives in between do not matter for the arm.
  CHECK(rel->sequence_connectible({0, 1, 2, 3, 4}));
  size_t a = 0, b = 0;
  CHECK_FALSE(rel->sequence_connectible({0, 1, 4}, &a, &b));
  CHECK(a == 0);
  CHECK(b == 2);
  CHECK_FALSE(rel->sequence_connectible({1, 0, 1}));  // close, reach, close: hand jumps
}

TEST_CASE("connectivity needs categories and demonstrated pairs", "[promp][connectivity]") {
  Library lib = two_chain_library();
  CHECK_FALSE(compute_connectivity(lib, {{0}, {1}}).ok());  // no same-category pair
  ConnectivityOptions opt;
  opt.epsilon = 0.5;
  auto rel = compute_connectivity(lib, {}, opt);
  REQUIRE(rel.ok());
  CHECK(rel->epsilon == 0.5);
  opt.n_std = -1;
  CHECK_FALSE(compute_connectivity(lib, {}, opt).ok());
  lib.categories.clear();
  CHECK_FALSE(compute_connectivity(lib, {{0, 2}}).ok());
}

TEST_CASE("a wider n_std increases the overlap of nearby ends", "[promp][connectivity]") {
  const ProMP a = line_promp("a", 0, 0.0, 1.0, 0.0, 0.05);
  const ProMP b = line_promp("b", 0, 1.1, 2.0, 0.0, 0.05);
  const double o1 = transition_overlap(a, b, {0}, 1.0);
  const double o2 = transition_overlap(a, b, {0}, 2.0);
  CHECK(o1 < o2);
  CHECK(transition_overlap(a, b, {1}, 2.0) == Approx(1.0).margin(1e-6));
  CHECK(transition_overlap(a, b, {}, 2.0) == 1.0);
}

TEST_CASE("connectivity output: the table and the JSON say what the relation holds",
          "[promp][connectivity]") {
  const Library lib = two_chain_library();
  auto rel = compute_connectivity(lib, {{0, 1, 2, 3, 0, 1, 2, 3}});
  REQUIRE(rel.ok());
  const nlohmann::json j = nlohmann::json::parse(connectivity_json(*rel, "lib.json"));
  CHECK(j["library"] == "lib.json");
  CHECK(j["primitives"] == nlohmann::json({"reach", "close", "back", "open", "far"}));
  CHECK(j["overlap"][0][1].is_null());  // arm and hand share no category
  CHECK(j["overlap"][0][2].get<double>() == Approx(1.0).margin(1e-3));
  CHECK(j["con_forward"]["back"] == nlohmann::json({"reach", "far"}));
  CHECK(j["categories"]["open"] == nlohmann::json({"hand"}));
  CHECK(j["min_pair"].size() == 2);
  const std::string text = format_connectivity(*rel);
  // reach -> back connects (an asterisk), reach -> far does not, reach -> close is no pair.
  const std::size_t row = text.find("\n  reach ");
  REQUIRE(row != std::string::npos);
  const std::string reach = text.substr(row + 1, text.find('\n', row + 1) - row - 1);
  CHECK(reach.find("*1.00") != std::string::npos);
  CHECK(reach.find(" - ") != std::string::npos);
  CHECK(text.find("Con-> {reach, far}") != std::string::npos);
  CHECK(text.find("epsilon = alpha * min demonstrated overlap = 0.95 * ") != std::string::npos);
}
