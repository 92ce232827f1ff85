// Test support: a three-joint robot and a collision guard on it, the only way a test can
// make guard::GuardedCommands (what actuator drivers take), and the distance of a joint
// vector from a checked segment.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <memory>

#include "selfsim/guard/allowed_collisions.hpp"
#include "selfsim/guard/collision_guard.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::test_support {

inline const char* kTinyUrdf = R"(<robot name="tiny">
  <link name="base"/><link name="a"/><link name="b"/><link name="c"/>
  <joint name="yaw" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="10" effort="1"/></joint>
  <joint name="pitch" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" velocity="10" effort="1"/></joint>
  <joint name="slide" type="prismatic"><parent link="b"/><child link="c"/><origin xyz="0 0 0.1"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" velocity="5" effort="1"/></joint>
</robot>)";

// A guard on the tiny robot, its stream started at q0, checking velocity for the upsampling
// drivers' time law (what actuator.udp_motor and SegmentUpsampler play).
class TinyGuard {
 public:
  explicit TinyGuard(const Eigen::VectorXd& q0)
      : model_(robot::RobotModel::parse(kTinyUrdf, "test.urdf", {})),
        guard_(std::make_unique<guard::CollisionGuard>(model_, guard::adjacent_pairs(model_), upsampled())) {
    EXPECT_TRUE(guard_->start(q0).ok());
  }
  guard::GuardedCommand submit(const Eigen::VectorXd& q, double dt = 0.01) { return guard_->submit(q, dt).command; }

  static guard::GuardOptions upsampled() {
    guard::GuardOptions o;
    o.velocity_peak_factor = guard::kTimeLawPeakFactor;
    return o;
  }

 private:
  robot::RobotModel model_;
  std::unique_ptr<guard::CollisionGuard> guard_;
};

inline double distance_to_segment(const Eigen::VectorXd& q, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd d = b - a;
  const double len2 = d.squaredNorm();
  const double s = len2 > 0 ? std::clamp((q - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + s * d - q).norm();
}

}  // namespace selfsim::test_support
