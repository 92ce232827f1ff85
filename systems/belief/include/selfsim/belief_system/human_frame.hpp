// HumanFrame: where the person stands relative to the robot's base, to place what the robot
// perceives of the person in its own body into the world. Body mapping gives the person's
// hands and head (mapping::OtherEffectors) in the robot's base frame as if the person
// stood where the robot stands (the "other body" frame); the person stands elsewhere,
// facing some way. to_world() rotates a point of the other body by `yaw` about z and then
// adds `position`. The default is the person of configs/worlds/buttons.yaml: across the
// table at x = 1.2 m, facing the robot (-x), yaw = pi; the person's right hand, on the
// right of the robot's body in the other body (y < 0), comes out on the robot's left
// (y > 0), as a mirror.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <numbers>

namespace selfsim::belief_system {

struct HumanFrame {
  Eigen::Vector3d position = Eigen::Vector3d(1.2, 0.0, 0.0);  // the other body's base, in the robot's base frame (m)
  double yaw = std::numbers::pi;                              // the other body's rotation about z (rad)

  [[nodiscard]] Eigen::Vector3d to_world(const Eigen::Vector3d& other_body_point) const {
    return position + Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * other_body_point;
  }
};

}  // namespace selfsim::belief_system
