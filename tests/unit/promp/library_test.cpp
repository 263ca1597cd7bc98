// SPDX-License-Identifier: Apache-2.0
// Unit tests of the library file (runtime/promp/library.hpp): round trip, and one test per
// malformed input, each checking that the message names the primitive and the field.
#include <catch2/catch.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "runtime/promp/library.hpp"
#include "tests/unit/promp/test_helpers.hpp"

using namespace mpg::promp;
using mpg::promp::testing::random_promp;
using nlohmann::json;

namespace {

Library small_library() {
  Library lib;
  lib.dof_names = {"j1", "j2", "hand"};
  lib.categories = {Category{"arm", {0, 1}, 0.2}, Category{"hand", {2}, 0.3}};
  lib.primitives = {random_promp(3, 4, 1, "reach"), random_promp(3, 4, 2, "grasp")};
  return lib;
}

json valid_json() {
  return json::parse(library_to_json(small_library()));
}

// Parses a mutated library and returns the error (failing the test if it parsed).
std::string error_of(const json& j) {
  auto r = parse_library(j.dump(), "lib.json");
  REQUIRE_FALSE(r.ok());
  return r.error();
}

std::string error_of_text(const std::string& text) {
  auto r = parse_library(text, "lib.json");
  REQUIRE_FALSE(r.ok());
  return r.error();
}

}  // namespace

TEST_CASE("library round-trips through JSON", "[promp][library]") {
  const Library lib = small_library();
  auto back = parse_library(library_to_json(lib, 17), "lib.json");
  REQUIRE(back.ok());
  CHECK(back->dof_names == lib.dof_names);
  REQUIRE(back->categories.size() == 2);
  CHECK(back->categories[1].name == "hand");
  CHECK(back->categories[1].dofs == std::vector<int>{2});
  CHECK(back->categories[0].threshold == 0.2);
  REQUIRE(back->primitives.size() == 2);
  const ProMP& p = back->primitives[1];
  CHECK(p.name == "grasp");
  CHECK(p.basis == lib.primitives[1].basis);
  CHECK((p.mu_w - lib.primitives[1].mu_w).cwiseAbs().maxCoeff() == 0.0);
  CHECK((p.Sigma_w - lib.primitives[1].Sigma_w).cwiseAbs().maxCoeff() == 0.0);
  CHECK(back->index_of("grasp") == 1);
  CHECK(back->find("nope") == nullptr);
}

TEST_CASE("library with 10 significant digits stays valid", "[promp][library]") {
  auto back = parse_library(library_to_json(small_library(), 10), "lib.json");
  REQUIRE(back.ok());
  CHECK(
      (back->primitives[0].Sigma_w - small_library().primitives[0].Sigma_w).cwiseAbs().maxCoeff() <
      1e-10);
}

TEST_CASE("malformed library: invalid JSON syntax has a position", "[promp][library][malformed]") {
  CHECK_THAT(error_of_text("{\n  \"version\": 1,\n  \"dofs\": [\"a\",]\n}"),
             Catch::StartsWith("lib.json:3:") && Catch::Contains("invalid JSON"));
}

TEST_CASE("malformed library: a number no double holds", "[promp][library][malformed]") {
  std::string text = library_to_json(small_library());
  const auto at = text.find("\"mu_w\": [") + 9;
  text.replace(at, 0, "1e999, ");
  CHECK(error_of_text(text) == "lib.json: invalid JSON: number overflow parsing '1e999'");
}

TEST_CASE("malformed library: NaN", "[promp][library][malformed]") {
  // JSON has no NaN literal: a NaN written by a careless tool is a syntax error with a position.
  std::string text = library_to_json(small_library());
  const auto at = text.find("\"mu_w\": [") + 9;
  text.replace(at, 0, "NaN, ");
  CHECK_THAT(error_of_text(text),
             Catch::StartsWith("lib.json:") && Catch::Contains("invalid JSON"));
  // A NaN in memory (as from a bad computation) is caught by check_promp, naming the field.
  Library lib = small_library();
  lib.primitives[0].Sigma_w(1, 1) = std::numeric_limits<double>::quiet_NaN();
  auto bad = check_library(lib);
  REQUIRE(bad);
  CHECK_THAT(*bad, Catch::Contains("primitive 'reach'") && Catch::Contains("'Sigma_w'") &&
                       Catch::Contains("not finite"));
}

TEST_CASE("malformed library: overflowing number is not finite", "[promp][library][malformed]") {
  std::string text = library_to_json(small_library());
  const auto at = text.find("\"duration\": ") + 12;
  text.replace(at, text.find(',', at) - at, "1e999");
  auto r = parse_library(text, "lib.json");
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error(), Catch::StartsWith("lib.json") && Catch::Contains("overflow"));
}

TEST_CASE("malformed library: wrong size of mu_w", "[promp][library][malformed]") {
  json j = valid_json();
  j["primitives"][1]["mu_w"].erase(0);
  CHECK_THAT(error_of(j), Catch::Contains("primitive 'grasp'") && Catch::Contains("field 'mu_w'") &&
                              Catch::Contains("expected 12 values, got 11"));
}

TEST_CASE("malformed library: wrong size of Sigma_w", "[promp][library][malformed]") {
  json j = valid_json();
  j["primitives"][0]["Sigma_w"][3].erase(2);
  CHECK_THAT(error_of(j), Catch::Contains("primitive 'reach'") &&
                              Catch::Contains("field 'Sigma_w'") &&
                              Catch::Contains("row 3 has 11 values"));
  j = valid_json();
  j["primitives"][0]["Sigma_w"].erase(0);
  CHECK_THAT(error_of(j), Catch::Contains("'Sigma_w'") && Catch::Contains("11 rows"));
}

TEST_CASE("malformed library: wrong size of Sigma_obs", "[promp][library][malformed]") {
  json j = valid_json();
  j["primitives"][1]["Sigma_obs"] =
      json::array({json::array({1e-4, 0.0}), json::array({0.0, 1e-4})});
  CHECK_THAT(error_of(j), Catch::Contains("primitive 'grasp'") &&
                              Catch::Contains("field 'Sigma_obs'") &&
                              Catch::Contains("expected 3x3"));
}

TEST_CASE("malformed library: non-positive-definite Sigma_w", "[promp][library][malformed]") {
  json j = valid_json();
  Library lib = small_library();
  // Flip the sign of one eigen-direction: symmetric but indefinite.
  Eigen::MatrixXd S = lib.primitives[0].Sigma_w;
  S(0, 0) = -1.0;
  for (Eigen::Index r = 0; r < S.rows(); ++r)
    for (Eigen::Index c = 0; c < S.cols(); ++c) j["primitives"][0]["Sigma_w"][r][c] = S(r, c);
  CHECK_THAT(error_of(j), Catch::Contains("primitive 'reach'") &&
                              Catch::Contains("field 'Sigma_w'") &&
                              Catch::Contains("not positive definite"));
}

TEST_CASE("malformed library: asymmetric Sigma_w", "[promp][library][malformed]") {
  json j = valid_json();
  j["primitives"][0]["Sigma_w"][0][1] = 0.5;
  CHECK_THAT(error_of(j), Catch::Contains("'Sigma_w'") && Catch::Contains("not symmetric"));
}

TEST_CASE("malformed library: indefinite Sigma_obs", "[promp][library][malformed]") {
  json j = valid_json();
  j["primitives"][1]["Sigma_obs"][2][2] = -1.0;
  CHECK_THAT(error_of(j), Catch::Contains("primitive 'grasp'") && Catch::Contains("'Sigma_obs'") &&
                              Catch::Contains("semi-definite"));
}

TEST_CASE("malformed library: missing fields", "[promp][library][malformed]") {
  for (const char* field : {"name", "basis", "duration", "mu_w", "Sigma_w", "Sigma_obs"}) {
    json j = valid_json();
    j["primitives"][1].erase(field);
    const std::string e = error_of(j);
    CHECK_THAT(e, Catch::Contains(fmt::format("field '{}': missing", field)));
    if (std::string(field) != "name") CHECK_THAT(e, Catch::Contains("primitive 'grasp'"));
  }
  // Every top-level key is required; the format is versioned, so its name and version are too.
  for (const char* field : {"format", "version", "dofs", "categories", "primitives"}) {
    json j = valid_json();
    j.erase(field);
    CHECK_THAT(error_of(j), Catch::Contains(fmt::format("field '{}': missing", field)));
  }
  json j = valid_json();
  j["primitives"][0]["basis"].erase("n");
  CHECK_THAT(error_of(j), Catch::Contains("primitive 'reach'") && Catch::Contains("'n': missing"));
  j = valid_json();
  j["categories"][0].erase("threshold");
  CHECK_THAT(error_of(j),
             Catch::Contains("category 'arm'") && Catch::Contains("'threshold': missing"));
}

TEST_CASE("malformed library: wrong types", "[promp][library][malformed]") {
  json j = valid_json();
  j["primitives"][0]["duration"] = "long";
  CHECK_THAT(error_of(j), Catch::Contains("'duration'") && Catch::Contains("expected a number"));
  j = valid_json();
  j["primitives"][0]["mu_w"][2] = nullptr;
  CHECK_THAT(error_of(j), Catch::Contains("'mu_w'") && Catch::Contains("element 2"));
  j = valid_json();
  j["primitives"][0]["basis"]["kind"] = "fourier";
  CHECK_THAT(error_of(j), Catch::Contains("unknown kind 'fourier'"));
  CHECK_THAT(error_of_text("[1, 2]"), Catch::Contains("expected an object"));
}

TEST_CASE("malformed library: zero DOFs", "[promp][library][malformed]") {
  json j = valid_json();
  j["dofs"] = json::array();
  CHECK_THAT(error_of(j), Catch::Contains("field 'dofs'") && Catch::Contains("zero DOFs"));
}

TEST_CASE("malformed library: unknown schema version", "[promp][library][malformed]") {
  json j = valid_json();
  j["version"] = 2;
  CHECK_THAT(error_of(j),
             Catch::Contains("unknown schema version 2") && Catch::Contains("reads version 1"));
  j["version"] = "1";
  CHECK_THAT(error_of(j), Catch::Contains("'version'") && Catch::Contains("expected an integer"));
  j = valid_json();
  j["format"] = "something-else";
  CHECK_THAT(error_of(j), Catch::Contains("not a ProMP library"));
}

TEST_CASE("malformed library: bad duration, basis and duplicates", "[promp][library][malformed]") {
  json j = valid_json();
  j["primitives"][0]["duration"] = 0.0;
  CHECK_THAT(error_of(j), Catch::Contains("primitive 'reach'") && Catch::Contains("'duration'"));
  j = valid_json();
  j["primitives"][0]["basis"]["n"] = 0;
  CHECK_THAT(error_of(j), Catch::Contains("'basis.n'"));
  j = valid_json();
  j["primitives"][1]["name"] = "reach";
  CHECK_THAT(error_of(j), Catch::Contains("primitive 'reach': duplicate name"));
  j = valid_json();
  j["dofs"][1] = "j1";
  CHECK_THAT(error_of(j), Catch::Contains("duplicate DOF 'j1'"));
}

TEST_CASE("malformed library: bad categories", "[promp][library][malformed]") {
  json j = valid_json();
  j["categories"][0]["dofs"] = json::array({0, 7});
  CHECK_THAT(error_of(j), Catch::Contains("category 'arm'") && Catch::Contains("out of range"));
  j = valid_json();
  j["categories"][1]["name"] = "arm";
  CHECK_THAT(error_of(j), Catch::Contains("duplicate name"));
  j = valid_json();
  j["categories"][0]["threshold"] = -1;
  CHECK_THAT(error_of(j), Catch::Contains("'threshold'"));
}

TEST_CASE("categories file accepts DOF names and indices", "[promp][library]") {
  const std::vector<std::string> dofs{"a", "b", "hand"};
  auto c = parse_categories(R"({"categories": [{"name": "arm", "dofs": ["a", 1], "threshold": 0.1},
                                               {"name": "hand", "dofs": ["hand"], "threshold": 0.2}]})",
                            "cats.json", dofs);
  REQUIRE(c.ok());
  CHECK(c->at(0).dofs == std::vector<int>{0, 1});
  CHECK(c->at(1).dofs == std::vector<int>{2});
  auto bad = parse_categories(
      R"({"categories": [{"name": "arm", "dofs": ["z"], "threshold": 0.1}]})", "cats.json", dofs);
  REQUIRE_FALSE(bad.ok());
  CHECK_THAT(bad.error(), Catch::Contains("cats.json") && Catch::Contains("unknown DOF 'z'"));
}

TEST_CASE("load_library reports a missing file", "[promp][library]") {
  auto r = load_library("/nonexistent/lib.json");
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error(), Catch::Contains("/nonexistent/lib.json"));
}

TEST_CASE("truncated and corrupted libraries fail cleanly", "[promp][library][malformed]") {
  const std::string text = library_to_json(small_library());
  // Every prefix (strided) is either invalid JSON or an incomplete library: never a crash.
  for (size_t len = 0; len < text.size(); len += 7) {
    auto r = parse_library(std::string_view(text).substr(0, len), "lib.json");
    CHECK_FALSE(r.ok());
  }
  // Replace single characters by structural junk.
  for (size_t at = 0; at < text.size(); at += 11) {
    for (char c : {'x', '[', '}', '-', '"'}) {
      std::string bad = text;
      bad[at] = c;
      auto r = parse_library(bad, "lib.json");
      if (!r.ok()) CHECK_FALSE(r.error().empty());
    }
  }
}
