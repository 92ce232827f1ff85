// What the robot sees of the person in its own body (thesis 3.2.3): the person's pose
// mapped onto the robot's joints (OtherJointState), and a second copy of the robot's
// kinematic model that follows it (OtherBody), whose forward kinematics gives the
// person's end effectors in the robot's base frame (OtherEffectors). Segmentation and
// matching read these, never the world's ground truth.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "selfsim/robot/robot_model.hpp"

namespace selfsim::mapping {

// The person's body in the robot's joint space (channel `human.joint_state` by convention).
struct OtherJointState {
  double time = 0.0;                 // run time of the motion-capture frame it came from (s)
  Eigen::VectorXd positions;         // one per degree of freedom of the robot model
  std::vector<std::uint8_t> mapped;  // per degree of freedom: 1 when this frame mapped it; else
                                     // the position is the last mapped one (or the rest pose)
  std::uint64_t frame = 0;           // how many frames were mapped before this one
};

// The person's end effectors, from the robot's model in the person's pose (channel
// `human.effectors`): metres in the robot's base frame.
struct OtherEffectors {
  double time = 0.0;
  Eigen::Vector3d right_hand = Eigen::Vector3d::Zero();
  Eigen::Vector3d left_hand = Eigen::Vector3d::Zero();
  Eigen::Vector3d head = Eigen::Vector3d::Zero();
};

// The robot's links that stand for the person's hands and head.
struct EffectorLinks {
  std::string right_hand = "right_hand";
  std::string left_hand = "left_hand";
  std::string head = "head";
};

// The second copy of the robot's skeleton. Allocates nothing per call after the first.
class OtherBody {
 public:
  // Throws selfsim::Error naming the link (and the nearest link name) for a link the
  // model does not have.
  OtherBody(std::shared_ptr<const robot::RobotModel> model, const EffectorLinks& links);

  // The end effectors of the robot's model at the person's mapped joints.
  void follow(const OtherJointState& joints, OtherEffectors& out);

  [[nodiscard]] const robot::RobotModel& model() const { return *model_; }

 private:
  std::shared_ptr<const robot::RobotModel> model_;
  std::size_t right_hand_ = 0, left_hand_ = 0, head_ = 0;
  std::vector<Eigen::Isometry3d> link_poses_;
};

}  // namespace selfsim::mapping
