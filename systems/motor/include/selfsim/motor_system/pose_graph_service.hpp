// PoseGraphService: what the motor plugin shares with the rest of a run, read-only: the
// pose graph it plays, the robot model it was checked against, and the speed it plays
// movements at. Matchers build the robot's own movements from it, so that they know the
// movements as the robot really makes them.
#pragma once

#include <memory>
#include <string>

#include "selfsim/component/services.hpp"
#include "selfsim/motor_system/pose_graph.hpp"

namespace selfsim::motor_system {

struct PoseGraphService {
  std::shared_ptr<const PoseGraph> graph;
  std::shared_ptr<const robot::RobotModel> model;
  double speed = 0.8;  // the fraction of each joint's velocity limit movements use
  std::string file;    // the graph's file, for messages
};

}  // namespace selfsim::motor_system

// The run's pose graph is an unnamed declared service (Setup::provide / Setup::require).
namespace selfsim {
template <>
struct ServiceProvidedBy<motor_system::PoseGraphService> {
  static constexpr const char* text = "motor.pose_graph provides it";
};
}  // namespace selfsim
