// Test support: the button scene of configs/worlds/buttons.yaml as plain values (no world
// plugin), with the overhead camera's calibration. The tests of the vision chain and of
// the camera drivers render it and compare what the vision finds with it.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "files.hpp"
#include "selfsim/guard/world.hpp"
#include "selfsim/world/virtual_world.hpp"

namespace selfsim::test_support::scene {

inline world::ButtonState button(const std::string& id, double x, double y, bool on) {
  world::ButtonState b;
  b.id = id;
  b.color = id;
  b.top = Eigen::Vector3d(x, y, 0.03);
  b.radius = 0.025;
  b.on = on;
  return b;
}

// Red on (lit), green and blue off, as buttons.yaml starts.
inline world::WorldState state(bool red_on = true, bool blue_on = false) {
  world::WorldState s;
  s.buttons = {button("blue", 0.34, -0.17, blue_on), button("green", 0.36, -0.30, false),
               button("red", 0.27, -0.06, red_on)};
  return s;
}

inline std::vector<guard::WorldObject> obstacles(const Eigen::Vector3d& hand = {0.78, 0.15, 0.12}) {
  using guard::WorldObject;
  WorldObject table{"table", robot::Box{{0.80, 1.20, 0.04}}, Eigen::Isometry3d::Identity(), 0.01};
  table.pose.translation() = Eigen::Vector3d(0.5, 0.0, -0.02);
  WorldObject h{"human_hand", robot::Box{{0.18, 0.09, 0.03}}, Eigen::Isometry3d::Identity(), 0.05};
  h.pose.translation() = hand;
  WorldObject forearm{"human_forearm", robot::Cylinder{0.035, 0.26}, Eigen::Isometry3d::Identity(), 0.05};
  forearm.pose.linear() = Eigen::AngleAxisd(1.25, Eigen::Vector3d::UnitY()).toRotationMatrix();
  forearm.pose.translation() = Eigen::Vector3d(hand.x() + 0.215, hand.y(), hand.z() + 0.05);
  return {table, h, forearm};
}

// A robot body (as VirtualWorld::robot_bodies() gives them) of `shape` centred at `centre`.
inline guard::WorldObject robot_body(const std::string& link, guard::ObjectShape shape, const Eigen::Vector3d& centre) {
  guard::WorldObject o{link, std::move(shape), Eigen::Isometry3d::Identity(), -1.0};
  o.pose.translation() = centre;
  return o;
}

// An 8 cm x 8 cm x 4 cm box hanging with its middle 7 cm above the blue button's cap (its
// underside 5 cm above it), and the same box beside the buttons, over bare table.
inline guard::WorldObject box_above_blue() {
  return robot_body("right_hand", robot::Box{{0.08, 0.08, 0.04}}, {0.34, -0.17, 0.10});
}
inline guard::WorldObject box_beside_buttons() {
  return robot_body("right_hand", robot::Box{{0.08, 0.08, 0.04}}, {0.55, -0.17, 0.10});
}

inline std::string calibration_path() { return std::string(SELFSIM_SOURCE_DIR) + "/configs/cameras/overhead.yaml"; }

// A file in this test program's own scratch folder, holding `text` if there is any.
inline std::filesystem::path temp(const std::string& name, const std::string& text = "") {
  const auto path = scratch_dir("camera_tests") / name;
  if (!text.empty()) std::ofstream(path) << text;
  return path;
}

}  // namespace selfsim::test_support::scene
