// Private to the guard library (not installed): what the guard's motion check is asked.
// The check (CollisionGuard::Impl::check_motion, motion_check.cpp) decides whether the
// straight joint-space segment from the last approved configuration to a new target keeps
// every checked pair at least its margin apart, the target included. collision_guard.hpp
// ("Motion check", "Streams") explains the bounds it relies on and why it is sound.
#pragma once

#include <LinearMath/btTransform.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace selfsim::guard {

// One motion to check: the segment's two ends and what the guard already knows at its
// start. It refers to the caller's data, which must outlive the check, and owns nothing.
// Poses are indexed like the robot model's links or the guard's bodies.
struct MotionQuery {
  const Eigen::VectorXd& start_configuration;   // q0: the last approved target (itself safe)
  const Eigen::VectorXd& target_configuration;  // q1: the new target
  const std::vector<Eigen::Isometry3d>& start_link_poses;
  const std::vector<Eigen::Isometry3d>& start_body_poses;
  const std::vector<btTransform>& start_body_transforms;   // the body poses, for Bullet
  const std::vector<Eigen::Vector3d>& start_body_centres;  // of the bodies' bounding spheres
  // Lower bounds on each pair's distance at q0 (-inf: unknown, measured when needed).
  const std::vector<double>& start_self_pair_bounds;                // per checked self pair
  const std::vector<std::vector<double>>& start_world_pair_bounds;  // per world object, per body
  double self_margin = 0.0;  // m, between two links (world objects keep their own margins)
  bool sweep = true;         // check the whole segment; false: the target only
};

}  // namespace selfsim::guard
