// Test support: the small arm the Motor System tests drive. Two links on a shoulder and an
// elbow, a wrist that spins (continuous), a gripper whose right jaw mimics the left one,
// and a fixed tool frame. Joint vector: shoulder (2 rad/s), elbow (1 rad/s), wrist
// (4 rad/s), finger_l (0.1 m/s); the mimic and fixed joints do not move on their own.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "selfsim/robot/robot_model.hpp"

namespace selfsim::test_support {

inline const char* const kSmallArmUrdf = R"(<robot name="arm">
  <link name="base"/>
  <link name="upper_arm"/>
  <link name="forearm"/>
  <link name="hand"/>
  <link name="left_jaw"/>
  <link name="right_jaw"/>
  <link name="tool"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper_arm"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" velocity="2" effort="1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="2.5" velocity="1" effort="1"/>
  </joint>
  <joint name="wrist" type="continuous">
    <parent link="forearm"/><child link="hand"/><origin xyz="0 0 0.25"/><axis xyz="0 0 1"/>
    <limit velocity="4" effort="1"/>
  </joint>
  <joint name="finger_l" type="prismatic">
    <parent link="hand"/><child link="left_jaw"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" velocity="0.1" effort="1"/>
  </joint>
  <joint name="finger_r" type="prismatic">
    <parent link="hand"/><child link="right_jaw"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" velocity="0.1" effort="1"/>
    <mimic joint="finger_l"/>
  </joint>
  <joint name="tool_frame" type="fixed">
    <parent link="hand"/><child link="tool"/><origin xyz="0 0 0.1"/>
  </joint>
</robot>
)";

// The arm, read once per test program (as "arm.urdf").
inline std::shared_ptr<const robot::RobotModel> small_arm() {
  static const auto model =
      std::make_shared<const robot::RobotModel>(robot::RobotModel::parse(kSmallArmUrdf, "arm.urdf", "."));
  return model;
}

// A joint vector of the arm.
inline Eigen::VectorXd arm_q(double shoulder, double elbow, double wrist, double finger) {
  Eigen::VectorXd q(4);
  q << shoulder, elbow, wrist, finger;
  return q;
}

}  // namespace selfsim::test_support
