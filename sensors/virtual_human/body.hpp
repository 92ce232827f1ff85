// The virtual human's body: a person standing across the table from the robot, with its
// own proportions (not the robot's), in the robot's base frame (x toward the person, y to
// the robot's left, z up; the person faces -x, so its right is +y).
//
// The body's joint angles are a BVH skeleton's channel values (hips position and
// rotation, neck, head, both shoulders, elbows and wrists), the anatomical truth before
// any suit distorts it. The skeleton uses BVH's axes (X the person's left, Y up, Z
// forward) and per-joint rotation orders chosen away from gimbal lock for the motions a
// person makes at a table: shoulders and wrists XZY, elbows XYZ (flexion is X alone),
// hips, neck and head ZXY. reach() is the right arm's inverse kinematics: the angles that
// put the hand at a wanted pose, leaning the torso toward the target only as far as the
// arm needs; segments() is the forward kinematics the world's bodies and the face view use.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "selfsim/mocap/bvh.hpp"

namespace selfsim::virtual_human {

struct BodyProportions {
  Eigen::Vector2d stand_at{1.0, -0.02};  // the hips above this point of the base frame (m)
  double hip_height = -0.05;             // the hips' height in the base frame (m)
  double torso = 0.52;                   // hips to the shoulders' line
  double shoulder_half_width = 0.19;
  double neck = 0.12;  // shoulders' line to the head
  double upper_arm = 0.30;
  double forearm = 0.27;
  double hand = 0.18;            // wrist to fingertips (the world's hand box length)
  double hand_thickness = 0.03;  // the world's hand box height
  double hand_width = 0.09;      // the world's hand box width
  double max_lean_deg = 45.0;    // how far the torso bends toward a target
};

// A hand pose: the palm's centre and the hand's axes in the base frame, as the world's
// hand box is placed: columns fingers (box x), lateral (box y), back of the hand (box z).
struct HandPose {
  Eigen::Vector3d palm = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();

  // Fingers along `fingers`, back of the hand toward `back` (made perpendicular).
  [[nodiscard]] static HandPose facing(const Eigen::Vector3d& palm, const Eigen::Vector3d& fingers,
                                       const Eigen::Vector3d& back);
};

// Where the body's segments are (base frame), for the world's bodies and the face view.
struct Segments {
  Eigen::Vector3d hips, right_shoulder, right_elbow, right_wrist, head;
  HandPose right_hand;
  Eigen::Matrix3d head_axes;  // the head's axes (columns: person's left, up, forward)
};

class Body {
 public:
  explicit Body(BodyProportions proportions);

  [[nodiscard]] const BodyProportions& proportions() const { return proportions_; }
  // The skeleton (offsets in metres, no frames): channel names are "JOINT.CHANNEL".
  [[nodiscard]] const mocap::BvhClip& skeleton() const { return skeleton_; }
  [[nodiscard]] const std::vector<std::string>& channel_names() const { return channel_names_; }
  [[nodiscard]] std::size_t channel_count() const { return channel_names_.size(); }
  [[nodiscard]] std::optional<std::size_t> channel(const std::string& name) const;

  // Standing straight, arms hanging with the elbows a little bent.
  [[nodiscard]] std::vector<double> neutral() const;

  // The right arm's inverse kinematics from `from` (the other joints are kept): the angles
  // that put the right hand at `hand`. Nothing when the hand cannot get there even with the
  // torso bent max_lean_deg toward it. `reach_margin` is the fraction of the arm's length
  // it stretches to before leaning.
  [[nodiscard]] std::optional<std::vector<double>> reach(const HandPose& hand, const std::vector<double>& from,
                                                         double reach_margin = 0.95) const;
  // How far the hand's wrist would be from the shoulder of the upright body (m), and the
  // arm's length: for sentences about unreachable targets.
  [[nodiscard]] Eigen::Vector3d upright_shoulder() const;  // the right shoulder, standing straight
  [[nodiscard]] double distance_from_shoulder(const Eigen::Vector3d& palm) const;
  [[nodiscard]] double arm_length() const { return proportions_.upper_arm + proportions_.forearm; }

  [[nodiscard]] Segments segments(const std::vector<double>& values) const;

  // Base frame <-> BVH frame (X left, Y up, Z forward of a person facing -x).
  [[nodiscard]] static Eigen::Matrix3d bvh_from_base();

 private:
  void set_rotation(std::vector<double>& values, std::size_t joint, const Eigen::Matrix3d& local_in_base) const;

  BodyProportions proportions_;
  mocap::BvhClip skeleton_;
  std::vector<std::string> channel_names_;
  std::size_t hips_ = 0, neck_ = 0, head_ = 0, right_shoulder_ = 0, right_elbow_ = 0, right_wrist_ = 0;
  std::size_t left_shoulder_ = 0, left_elbow_ = 0, left_wrist_ = 0;
};

// Euler angles (radians) of R = R_i(a) R_j(b) R_k(c) for the axes of `order` (e.g. "ZXY"),
// as BVH channels listed in that order apply.
[[nodiscard]] Eigen::Vector3d euler_angles(const Eigen::Matrix3d& r, const std::string& order);

}  // namespace selfsim::virtual_human
