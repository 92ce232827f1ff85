// The world's objects as the guard sees them: named obstacles (table, buttons, the human's
// hand and arm) as boxes, cylinders, spheres or convex meshes, each with its pose in the
// robot's base frame and its own safety margin. The virtual world and the virtual human
// move them every tick through CollisionGuard::set_object_pose().
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "selfsim/robot/geometry.hpp"

namespace selfsim::guard {

// A convex mesh obstacle: its convex hull is what collides.
struct ConvexMesh {
  std::vector<Eigen::Vector3d> points;  // in the object frame
};

using ObjectShape = std::variant<robot::Box, robot::Cylinder, robot::Sphere, ConvexMesh>;

struct WorldObject {
  std::string name;
  ObjectShape shape = robot::Sphere{};
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // object frame in the base frame
  // A link closer to the object than this is a collision. Negative: use
  // GuardOptions::world_margin.
  double margin = -1.0;
};

}  // namespace selfsim::guard
