// SPDX-License-Identifier: Apache-2.0
// Unit tests of CSV segments and demonstration files (runtime/promp/segments.hpp, demos.hpp):
// the format, positioned errors for each malformed case, and learning a library from segments.
#include <fmt/format.h>
#include <catch2/catch.hpp>

#include "runtime/promp/demos.hpp"
#include "runtime/promp/segments.hpp"

using namespace mpg::promp;

namespace {

std::string segment_error_of(const std::string& text,
                             const std::string& name = "seg/pick_near_01.csv") {
  auto r = parse_segment_csv(text, name);
  REQUIRE_FALSE(r.ok());
  return r.error();
}

}  // namespace

TEST_CASE("primitive names come from the file name", "[promp][csv]") {
  CHECK(primitive_name_from_path("segments/pick_near_03.csv") == "pick_near");
  CHECK(primitive_name_from_path("close-12.csv") == "close");
  CHECK(primitive_name_from_path("/a/b/home.csv") == "home");
  CHECK(primitive_name_from_path("take_board_7.csv") == "take_board");
  CHECK(primitive_name_from_path("arm2.csv") == "arm2");
}

TEST_CASE("a well-formed CSV segment parses", "[promp][csv]") {
  auto r = parse_segment_csv("# comment\ntime, j1 ,j2\n0,1,2\n0.5,1.5,+2.5\n\n1.0,2,3e0\n",
                             "data/reach_2.csv");
  REQUIRE(r.ok());
  CHECK(r->primitive == "reach");
  CHECK(r->dof_names == std::vector<std::string>{"j1", "j2"});
  REQUIRE(r->demo.time.size() == 3);
  CHECK(r->demo.time(1) == 0.5);
  CHECK(r->demo.positions(1, 1) == 2.5);
  CHECK(r->demo.positions(2, 0) == 2.0);
}

TEST_CASE("a primitive column overrides the file name", "[promp][csv]") {
  auto r = parse_segment_csv("j1,time,primitive\n1,0,grasp\n2,1,grasp\n", "x.csv");
  REQUIRE(r.ok());
  CHECK(r->primitive == "grasp");
  CHECK(r->dof_names == std::vector<std::string>{"j1"});
  CHECK(r->demo.positions(1, 0) == 2.0);
  CHECK_THAT(segment_error_of("j1,time,primitive\n1,0,grasp\n2,1,open\n"),
             Catch::Contains(":3:5:") && Catch::Contains("differs"));
}

TEST_CASE("a run's trajectory CSV reads as its positions, a recording of its execution",
          "[promp][csv]") {
  // The columns of `mpgc run --trajectory` (docs/runtime.md): t, segment, primitive, the DOFs,
  // then their bands, velocities and accelerations.
  const std::string header =
      "t,segment,primitive,x,y,x_lo,y_lo,x_hi,y_hi,x_vel,y_vel,x_acc,y_acc\n";
  const std::string two = header +
                          "0.00,0,reach,1.0,2.0,0.9,1.9,1.1,2.1,0,0,0,0\n"
                          "0.01,0,reach,1.5,2.5,1.4,2.4,1.6,2.6,50,50,0,0\n"
                          "0.02,1,grasp,3.0,4.0,2.9,3.9,3.1,4.1,150,150,0,0\n";
  auto r = parse_recording_csv(two, "run.csv");
  REQUIRE(r.ok());
  CHECK(r->primitive.empty());
  CHECK(r->dof_names == std::vector<std::string>{"x", "y"});
  REQUIRE(r->demo.positions.rows() == 3);
  REQUIRE(r->demo.positions.cols() == 2);
  CHECK(r->demo.time(2) == 0.02);
  CHECK(r->demo.positions(1, 0) == 1.5);
  CHECK(r->demo.positions(2, 1) == 4.0);
  // As one segment it holds two primitives: the error is at the second one's name.
  CHECK_THAT(segment_error_of(two), Catch::Contains(":4:8:") && Catch::Contains("differs") &&
                                        Catch::Contains("recording for `mpgc segment`"));
  // A trajectory of one primitive is a segment of it.
  auto one = parse_segment_csv(header +
                                   "0,0,reach,1,2,0,0,0,0,0,0,0,0\n"
                                   "1,0,reach,3,4,0,0,0,0,0,0,0,0\n",
                               "run.csv");
  REQUIRE(one.ok());
  CHECK(one->primitive == "reach");
  CHECK(one->dof_names == std::vector<std::string>{"x", "y"});
  CHECK(one->demo.positions(1, 1) == 4.0);
  // A header that only resembles it (a band named for another DOF) is an ordinary header.
  auto plain = parse_recording_csv(
      "t,segment,primitive,x,y,y_lo,x_lo,x_hi,y_hi,x_vel,y_vel,x_acc,y_acc\n"
      "0,0,reach,1,2,0,0,0,0,0,0,0,0\n1,0,reach,3,4,0,0,0,0,0,0,0,0\n",
      "run.csv");
  REQUIRE(plain.ok());
  CHECK(plain->dof_names.size() == 11);
  CHECK(plain->dof_names.front() == "segment");
}

TEST_CASE("malformed CSV: ragged rows", "[promp][csv][malformed]") {
  CHECK_THAT(segment_error_of("time,j1,j2\n0,1,2\n1,2\n"),
             Catch::StartsWith("seg/pick_near_01.csv:3:") &&
                 Catch::Contains("ragged row: 2 fields, the header has 3"));
  CHECK_THAT(segment_error_of("time,j1\n0,1\n1,2,3\n"),
             Catch::StartsWith("seg/pick_near_01.csv:3:5:"));
}

TEST_CASE("malformed CSV: non-numbers", "[promp][csv][malformed]") {
  CHECK_THAT(
      segment_error_of("time,j1,j2\n0,1,2\n1,abc,3\n"),
      Catch::StartsWith("seg/pick_near_01.csv:3:3:") && Catch::Contains("'abc' is not a number"));
  CHECK_THAT(segment_error_of("time,j1\n0,1\n1, \n"),
             Catch::Contains(":3:") && Catch::Contains("is not a number"));
  CHECK_THAT(segment_error_of("time,j1\n0,1\n1,1.5x\n"), Catch::Contains("'1.5x' is not a number"));
  CHECK_THAT(segment_error_of("time,j1\n0,nan\n1,1\n"),
             Catch::Contains(":2:3:") && Catch::Contains("not a finite number"));
}

TEST_CASE("malformed CSV: fewer than 2 samples", "[promp][csv][malformed]") {
  CHECK_THAT(segment_error_of("time,j1\n0,1\n"),
             Catch::Contains("1 sample(s); a segment needs at least 2"));
  CHECK_THAT(segment_error_of("time,j1\n"), Catch::Contains("0 sample(s)"));
  CHECK_THAT(segment_error_of(""), Catch::Contains("empty file"));
}

TEST_CASE("malformed CSV: header problems", "[promp][csv][malformed]") {
  CHECK_THAT(segment_error_of("j1,j2\n0,1\n1,2\n"),
             Catch::Contains(":1:1:") && Catch::Contains("no 'time' column"));
  CHECK_THAT(segment_error_of("time\n0\n1\n"), Catch::Contains("zero DOFs"));
  CHECK_THAT(segment_error_of("time,j1,j1\n0,1,1\n1,2,2\n"),
             Catch::Contains(":1:9:") && Catch::Contains("duplicate column 'j1'"));
}

TEST_CASE("malformed CSV: time must increase", "[promp][csv][malformed]") {
  CHECK_THAT(segment_error_of("time,j1\n0,1\n0.5,2\n0.5,3\n"),
             Catch::Contains(":4:1:") && Catch::Contains("does not increase"));
}

TEST_CASE("segments round-trip through CSV and learn a library", "[promp][csv]") {
  std::vector<Segment> segs;
  for (int m = 0; m < 4; ++m) {
    Segment s;
    s.primitive = std::string(m < 2 ? "a" : "b");
    s.dof_names = {"x", "y"};
    s.source = fmt::format("s{}.csv", m);
    const int T = 20 + 5 * m;
    s.demo.time = Eigen::VectorXd::LinSpaced(T, 0.0, 1.0 + 0.1 * m);
    s.demo.positions.resize(T, 2);
    for (int t = 0; t < T; ++t) {
      s.demo.positions(t, 0) = std::sin(t * 0.1) + 0.01 * m;
      s.demo.positions(t, 1) = m < 2 ? 0.0 : 1.0;
    }
    auto back = parse_segment_csv(segment_to_csv(s, 8), s.source);
    REQUIRE(back.ok());
    CHECK((back->demo.positions - s.demo.positions).cwiseAbs().maxCoeff() < 1e-7);
    back->primitive = s.primitive;
    segs.push_back(*back);
  }
  LearnOptions opt;
  opt.basis = make_basis(BasisKind::Rbf, 5);
  auto lib = learn_library(segs, opt, {Category{"all", {0, 1}, 0.0}});
  REQUIRE(lib.ok());
  CHECK(lib->names() == std::vector<std::string>{"a", "b"});
  CHECK(lib->primitives[1].n_demos == 2);
  CHECK_FALSE(check_library(*lib).has_value());
  segs[3].dof_names = {"x", "z"};
  auto bad = learn_library(segs, opt, {});
  REQUIRE_FALSE(bad.ok());
  CHECK_THAT(bad.error(), Catch::Contains("s3.csv") && Catch::Contains("differ"));
}

TEST_CASE("demonstration files resolve to primitive indices", "[promp][demos]") {
  const std::string text = "# header\n  a b  c # trailing\n\n\tb a\n";
  auto ok = read_demos(text, {"a", "b", "c"}, "d.txt");
  REQUIRE(ok.ok());
  REQUIRE(ok->size() == 2);
  CHECK(ok->at(0) == std::vector<int>{0, 1, 2});
  CHECK(ok->at(1) == std::vector<int>{1, 0});
  auto bad = read_demos(text, {"a", "b"}, "d.txt");
  REQUIRE_FALSE(bad.ok());
  // 'c' is one edit from both primitives: the first of the closest is suggested.
  CHECK(bad.error() == "d.txt:2:8: unknown terminal 'c'; did you mean 'a'?");
}

TEST_CASE("truncated CSV segments fail cleanly or parse", "[promp][csv][malformed]") {
  const std::string text = "time,a,b\n0,1,2\n0.5,1.5,2.5\n1.0,2,3\n1.5,2.5,3.5\n";
  for (size_t len = 0; len <= text.size(); ++len) {
    auto r = parse_segment_csv(std::string_view(text).substr(0, len), "x.csv");
    if (r.ok()) {
      CHECK(r->demo.time.size() >= 2);
      CHECK(r->demo.positions.rows() == r->demo.time.size());
    } else {
      CHECK_THAT(r.error(), Catch::StartsWith("x.csv"));
    }
  }
}
