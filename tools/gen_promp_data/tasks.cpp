// SPDX-License-Identifier: Apache-2.0
// Key poses of the simulated tasks (tools/gen_promp_data/). Poses are chosen so that every
// demonstrated transition connects and the designed-incompatible ones are far apart in some joint.
#include "tools/gen_promp_data/tasks.hpp"

namespace mpg::gen {

namespace {

Eigen::VectorXd pose(std::initializer_list<double> q) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(q.size()));
  Eigen::Index i = 0;
  for (double x : q) v(i++) = x;
  return v;
}

PrimitiveSpec arm(Eigen::VectorXd goal, double sd, double duration) {
  PrimitiveSpec s;
  s.arm = true;
  s.goal = std::move(goal);
  s.goal_sd = sd;
  s.duration = duration;
  s.bump = pose({0.0, -0.15, 0.0, 0.2, 0.0, -0.1, 0.0});  // lift the forearm on the way
  return s;
}

PrimitiveSpec hand(double closure, double duration) {
  PrimitiveSpec s;
  s.arm = false;
  s.goal = pose({closure});
  s.goal_sd = 0.01;
  s.duration = duration;
  return s;
}

// Home pose shared by both tasks: arm tucked above the table.
const Eigen::VectorXd kHome = pose({0.0, -0.6, 0.0, -2.0, 0.0, 1.4, 0.8});

}  // namespace

Task tictactoe_task() {
  Task t;
  t.name = "tictactoe";
  t.primitives["home"] = arm(kHome, 0.005, 2.0);
  t.primitives["pick_near"] = arm(pose({0.7, 0.1, 0.1, -1.7, 0.0, 1.8, 0.8}), 0.03, 1.8);
  t.primitives["pick_far"] = arm(pose({0.9, 0.45, 0.1, -1.15, 0.0, 1.65, 0.8}), 0.03, 2.2);
  t.primitives["place_left"] = arm(pose({-0.3, 0.3, 0.0, -1.5, 0.0, 1.8, 0.8}), 0.04, 2.0);
  t.primitives["place_right"] = arm(pose({-0.8, 0.3, 0.0, -1.5, 0.0, 1.8, 0.8}), 0.04, 2.0);
  t.primitives["close"] = hand(0.8, 1.0);
  t.primitives["open"] = hand(0.0, 1.0);
  t.incompatible = {{"place_left", "pick_far"},
                    {"place_left", "pick_near"},
                    {"place_right", "pick_far"},
                    {"place_right", "pick_near"},
                    {"pick_far", "home"},
                    {"pick_near", "home"},
                    {"pick_far", "pick_near"},
                    {"home", "place_left"},
                    {"home", "place_right"},
                    {"place_left", "place_right"},
                    {"home", "home"},
                    {"close", "close"},
                    {"open", "open"}};
  t.compatible_unseen = {{"home", "pick_far"}, {"home", "pick_near"}, {"open", "close"}};
  return t;
}

Task assembly_task() {
  Task t;
  t.name = "assembly";
  t.primitives["home"] = arm(kHome, 0.005, 2.0);
  t.primitives["take_board"] = arm(pose({0.6, 0.3, -0.2, -1.6, 0.1, 1.9, 0.5}), 0.03, 2.0);
  t.primitives["take_screw"] = arm(pose({1.0, 0.5, 0.2, -1.3, -0.1, 1.7, 1.2}), 0.02, 2.2);
  t.primitives["give_board"] = arm(pose({-0.5, 0.0, 0.0, -1.2, 0.3, 1.2, 0.5}), 0.04, 2.0);
  t.primitives["give_screw"] = arm(pose({-0.2, -0.2, 0.3, -0.9, 0.0, 1.0, 1.2}), 0.04, 1.8);
  t.primitives["close_board"] = hand(0.5, 1.0);
  t.primitives["open_board"] = hand(0.0, 1.0);
  t.primitives["close_screw"] = hand(0.9, 0.8);
  t.primitives["open_screw"] = hand(0.0, 0.8);
  t.incompatible = {{"take_board", "give_screw"},
                    {"take_screw", "give_board"},
                    {"give_board", "take_board"},
                    {"give_board", "take_screw"},
                    {"give_screw", "take_screw"},
                    {"give_screw", "take_board"},
                    {"home", "give_board"},
                    {"home", "give_screw"},
                    {"take_board", "home"},
                    {"take_screw", "home"},
                    {"home", "home"},
                    {"close_board", "open_screw"},
                    {"close_screw", "open_board"},
                    {"close_board", "close_screw"},
                    {"close_screw", "close_board"},
                    {"open_board", "open_screw"},
                    {"open_screw", "open_screw"}};
  t.compatible_unseen = {};  // every same-category pair the robot could chain is demonstrated
  return t;
}

}  // namespace mpg::gen
