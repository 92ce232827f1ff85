// Leo's model and pose graph, loaded once, its own movements as the matchers know them, and
// "performances": one of Leo's movements played at another speed, shifted and with sensor
// noise, as a person imitating it would be seen through the body map.
#pragma once

#include <filesystem>
#include <memory>
#include <random>
#include <vector>

#include "selfsim/mapping/other_body.hpp"
#include "selfsim/matching/own_movements.hpp"
#include "selfsim/motor_system/movement_player.hpp"
#include "selfsim/motor_system/pose_graph.hpp"
#include "selfsim/robot/model_cache.hpp"

namespace selfsim::matching::testing {

struct Leo {
  std::shared_ptr<const robot::RobotModel> model;
  std::shared_ptr<const motor_system::PoseGraph> graph;
  std::shared_ptr<const OwnMovements> movements;
};

inline const Leo& leo() {
  static robot::RobotModelCache cache;
  static const Leo leo = [] {
    const std::filesystem::path dir = std::filesystem::path(SELFSIM_SOURCE_DIR) / "configs/robots/leo";
    Leo l;
    l.model = cache.load(RobotModelRef{(dir / "leo.urdf").string(), {}}, "matching_test");
    l.graph = std::make_shared<const motor_system::PoseGraph>(
        motor_system::PoseGraph::load(dir / "posegraph.yaml", *l.model));
    l.movements = std::make_shared<const OwnMovements>(OwnMovements::build(*l.graph, l.model, OwnMovementOptions{}));
    return l;
  }();
  return leo;
}

struct Performance {
  double speed = 0.7;                                // of the velocity limits (Leo's models: 0.8)
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // added to every effector (m)
  double noise = 0.001;                              // per axis (m)
  unsigned seed = 1;
  double still_s = 1.0;  // before and after
};

// 100 Hz samples of Leo's movement `name` at `parameters`, performed as `how` says.
inline std::vector<segmentation::EffectorSample> perform(const std::string& name,
                                                         const motor_system::PoseParameters& parameters,
                                                         const Performance& how = {}) {
  const auto& l = leo();
  mapping::OtherBody body(l.model, mapping::EffectorLinks{});
  std::mt19937 rng(how.seed);
  std::normal_distribution<double> n(0.0, how.noise);
  const Eigen::VectorXd& rest = l.graph->poses()[l.graph->rest()].configuration;
  motor_system::MovementPlayer player(*l.graph, *l.model, *l.graph->find_movement(name), rest, parameters, how.speed);
  Eigen::VectorXd q = rest;
  mapping::OtherJointState joints;
  mapping::OtherEffectors e;
  std::vector<segmentation::EffectorSample> out;
  double t = 0.0;
  const auto sample = [&] {
    joints.positions = q;
    body.follow(joints, e);
    segmentation::EffectorSample s;
    s.time = t;
    s.points = {e.right_hand, e.left_hand, e.head};
    for (auto& p : s.points) p += how.offset + Eigen::Vector3d(n(rng), n(rng), n(rng));
    out.push_back(s);
    t += 0.01;
  };
  for (double s = 0.0; s < how.still_s; s += 0.01) sample();
  while (player.advance(0.01, q)) sample();
  for (double s = 0.0; s < how.still_s; s += 0.01) sample();
  return out;
}

}  // namespace selfsim::matching::testing
