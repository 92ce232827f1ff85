// Retargeter: any humanoid BVH skeleton onto a robot, without calibration (mapper.retarget,
// `selfsim map`). It finds the skeleton's hips, neck, head and each arm's shoulder, elbow,
// wrist and hand end by their names and the hierarchy (Hips/Spine/Chest/Neck/Head,
// Shoulder_L/UpperArm_L/LowerArm_L/Hand_L, LeftShoulder/LeftArm/LeftForeArm/LeftHand,
// right_shoulder/right_elbow/right_wrist...), and per frame, from the joints' global
// positions only (never the rest offsets, which need not be a T-pose), takes the person's
// torso frame (up from the hips to the neck, left from the right shoulder to the left,
// forward their cross product) and the directions of each upper arm, forearm and hand in
// it. Those are scaled to the robot's own segments and solved for the robot's arm joints
// by damped least squares on its model; the torso's lean and turn and the head's nod and
// tilt come from the spine, the hips and the neck. Units, up axis and facing come from the
// skeleton itself, so centimetres or metres, Y-up or Z-up give the same joints.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "selfsim/mocap/bvh.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::mapping {

// Which of the skeleton's joints play which part (indices into BvhClip::joints()).
struct SkeletonRoles {
  struct Arm {
    std::size_t shoulder = 0, elbow = 0, wrist = 0;  // the upper arm starts at `shoulder`
    std::optional<std::size_t> hand_end;             // a child of the wrist (a finger base)
    std::optional<Eigen::Vector3d> hand_end_site;    // or the wrist's End Site offset
  };
  std::size_t hips = 0, neck = 0;
  std::optional<std::size_t> head;
  std::optional<std::size_t> left_hip, right_hip;  // the legs' first joints, for the hips' turn
  Arm left, right;

  // Finds them; throws selfsim::Error naming the skeleton and what it lacks ("no left arm:
  // no joint named like a hand or wrist on the left").
  [[nodiscard]] static SkeletonRoles find(const mocap::BvhClip& clip);
};

// The robot's side: where each arm starts and bends (links of its model), and the joints
// the torso and head angles go to. Leo's by default.
struct RetargetRobot {
  struct Arm {
    std::string upper_arm = "right_upper_arm";    // the link whose origin is the shoulder's centre
    std::string forearm = "right_forearm";        // its origin: the elbow
    std::string wrist = "right_wrist";            // its origin: the wrist
    std::string hand = "right_hand";              // the last link the solved joints move
    std::string hand_end = "right_index_finger";  // its origin: where the hand direction points
  };
  std::string torso_link = "torso";  // the frame the arms are solved in
  Arm right;
  Arm left{"left_upper_arm", "left_forearm", "left_wrist", "left_hand", "left_index_finger"};
  std::string torso_pitch = "torso_pitch", torso_yaw = "torso_yaw";  // "" for none
  std::string neck_pitch = "neck_pitch", neck_roll = "neck_roll";
  double hand_weight = 0.3;  // the hand end's share of the arm fit, against the elbow's and wrist's
};

struct RetargetOptions {
  // The file's up axis, "x", "y", "z", "-x", "-y" or "-z"; "" decides it from the frames
  // (the head above the hips).
  std::string up;
  // Mirror a file written in a left-handed frame (decided from the toes when the skeleton
  // has feet, otherwise right-handed); nullopt: decide.
  std::optional<bool> left_handed;
};

class Retargeter {
 public:
  // Reads the roles, the up axis and handedness of `clip` (its frames) and the robot's
  // segments. Throws selfsim::Error for a skeleton without arms or a robot without the links.
  Retargeter(const mocap::BvhClip& clip, std::shared_ptr<const robot::RobotModel> model, RetargetRobot robot = {},
             RetargetOptions options = {});

  // The robot's joints for one frame's values (the clip's channel count of them), warm
  // started from the previous frame's solution; joints no part drives stay at `rest`.
  void map(std::span<const double> values, Eigen::VectorXd& joints);
  void set_rest(const Eigen::VectorXd& rest);

  [[nodiscard]] const SkeletonRoles& roles() const { return roles_; }
  // The robot joints a frame sets (the arms', the torso's and the head's), ascending.
  [[nodiscard]] std::vector<Eigen::Index> driven_dofs() const;
  [[nodiscard]] const mocap::BvhClip& skeleton() const { return clip_; }
  [[nodiscard]] const Eigen::Vector3d& up_axis() const { return up_; }  // in the file's frame
  [[nodiscard]] bool left_handed() const { return left_handed_; }

 private:
  struct RobotArm {
    std::size_t upper_arm, forearm, wrist, hand_end;  // link indices
    std::vector<Eigen::Index> dofs;                   // the joints solved for this arm
    double upper = 0, fore = 0, hand = 0;             // segment lengths (m)
  };
  RobotArm robot_arm(const RetargetRobot::Arm& arm) const;
  void solve_arm(const RobotArm& arm, const Eigen::Vector3d& d_upper, const Eigen::Vector3d& d_fore,
                 const std::optional<Eigen::Vector3d>& d_hand, Eigen::VectorXd& q);
  [[nodiscard]] std::optional<Eigen::Index> dof_of(const std::string& joint) const;

  mocap::BvhClip clip_;
  std::shared_ptr<const robot::RobotModel> model_;
  RetargetRobot robot_;
  SkeletonRoles roles_;
  Eigen::Vector3d up_ = Eigen::Vector3d::UnitY();
  bool left_handed_ = false;
  std::size_t torso_link_ = 0;
  RobotArm right_, left_;
  Eigen::VectorXd rest_, last_;
  std::vector<Eigen::Isometry3d> links_;
};

}  // namespace selfsim::mapping
