#include "selfsim/mapping/retarget.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>

#include "selfsim/util/error.hpp"

namespace selfsim::mapping {

namespace {

// "mixamorig:LeftForeArm" -> mixamorig, left, fore, arm; "Shoulder_L" -> shoulder, l;
// "LHand" -> l, hand; "Spine1" -> spine, 1.
std::vector<std::string> tokens(const std::string& name) {
  std::vector<std::string> out;
  std::string current;
  const auto flush = [&] {
    if (!current.empty()) out.push_back(current);
    current.clear();
  };
  for (std::size_t i = 0; i < name.size(); ++i) {
    const auto c = static_cast<unsigned char>(name[i]);
    if (!std::isalnum(c)) {
      flush();
      continue;
    }
    if (i > 0 && !current.empty()) {
      const auto p = static_cast<unsigned char>(name[i - 1]);
      const bool next_lower = i + 1 < name.size() && std::islower(static_cast<unsigned char>(name[i + 1]));
      const bool camel = std::isupper(c) && (std::islower(p) || (std::isupper(p) && next_lower));
      const bool digits = std::isdigit(c) != std::isdigit(p);
      if (camel || digits) flush();
    }
    current.push_back(static_cast<char>(std::tolower(c)));
  }
  flush();
  return out;
}

bool has(const std::vector<std::string>& t, std::initializer_list<const char*> words) {
  for (const auto* w : words) {
    if (std::find(t.begin(), t.end(), w) != t.end()) return true;
  }
  return false;
}

enum class Side { None, Left, Right };

Side side_of(const std::vector<std::string>& t) {
  if (has(t, {"left", "l", "lft"})) return Side::Left;
  if (has(t, {"right", "r", "rt", "rgt"})) return Side::Right;
  return Side::None;
}

std::size_t depth(const mocap::BvhClip& clip, std::size_t j) {
  std::size_t d = 0;
  for (auto p = clip.joints()[j].parent; p; p = clip.joints()[*p].parent) ++d;
  return d;
}

// The nearest ancestor that is not a twist or roll helper (those sit along a bone).
std::optional<std::size_t> bone_parent(const mocap::BvhClip& clip, std::size_t j) {
  auto p = clip.joints()[j].parent;
  while (p && has(tokens(clip.joints()[*p].name), {"twist", "roll"})) p = clip.joints()[*p].parent;
  return p;
}

std::optional<SkeletonRoles::Arm> find_arm(const mocap::BvhClip& clip, Side side, std::string& problem) {
  const char* name = side == Side::Left ? "left" : "right";
  std::optional<std::size_t> wrist;
  for (std::size_t j = 0; j < clip.joints().size(); ++j) {
    const auto t = tokens(clip.joints()[j].name);
    if (side_of(t) != side || !has(t, {"hand", "wrist"})) continue;
    if (has(t, {"thumb", "index", "middle", "ring", "pinky", "little", "finger", "end", "site"})) continue;
    if (!wrist || depth(clip, j) < depth(clip, *wrist)) wrist = j;
  }
  if (!wrist) {
    problem = std::string("no ") + name + " arm: no joint named like a hand or wrist on the " + name;
    return std::nullopt;
  }
  SkeletonRoles::Arm arm;
  arm.wrist = *wrist;
  const auto elbow = bone_parent(clip, *wrist);
  const auto shoulder = elbow ? bone_parent(clip, *elbow) : std::nullopt;
  if (!elbow || !shoulder) {
    problem = std::string("the ") + name + " hand '" + clip.joints()[*wrist].name +
              "' has no forearm and upper arm above it in the hierarchy";
    return std::nullopt;
  }
  arm.elbow = *elbow;
  arm.shoulder = *shoulder;
  std::optional<std::size_t> first_child, middle;
  for (std::size_t j = 0; j < clip.joints().size(); ++j) {
    if (clip.joints()[j].parent != wrist) continue;
    if (!first_child) first_child = j;
    if (!middle && has(tokens(clip.joints()[j].name), {"middle"})) middle = j;
  }
  arm.hand_end = middle ? middle : first_child;
  if (!arm.hand_end) arm.hand_end_site = clip.joints()[*wrist].end_site;
  return arm;
}

Eigen::Vector3d axis_from_name(const std::string& up) {
  static const std::vector<std::pair<std::string, Eigen::Vector3d>> axes = {
      {"x", Eigen::Vector3d::UnitX()},   {"y", Eigen::Vector3d::UnitY()},   {"z", Eigen::Vector3d::UnitZ()},
      {"-x", -Eigen::Vector3d::UnitX()}, {"-y", -Eigen::Vector3d::UnitY()}, {"-z", -Eigen::Vector3d::UnitZ()}};
  for (const auto& [n, a] : axes) {
    if (n == up) return a;
  }
  throw Error("the retargeting's up axis must be x, y, z, -x, -y or -z, not '" + up + "'");
}

Eigen::Vector3d unit_or_zero(const Eigen::Vector3d& v) {
  const double n = v.norm();
  return n > 1e-12 ? Eigen::Vector3d(v / n) : Eigen::Vector3d::Zero();
}

}  // namespace

SkeletonRoles SkeletonRoles::find(const mocap::BvhClip& clip) {
  const std::string who = "the BVH skeleton of " + clip.source();
  if (clip.joints().empty()) throw Error(who + " has no joints");
  SkeletonRoles r;
  r.hips = 0;  // the root, unless a joint is named for the hips (some tools root at the floor)
  for (std::size_t j = 0; j < clip.joints().size(); ++j) {
    if (has(tokens(clip.joints()[j].name), {"hips", "hip", "pelvis"}) &&
        side_of(tokens(clip.joints()[j].name)) == Side::None) {
      r.hips = j;
      break;
    }
  }
  std::string problem;
  const auto left = find_arm(clip, Side::Left, problem);
  if (!left) throw Error(who + " cannot be retargeted: " + problem);
  const auto right = find_arm(clip, Side::Right, problem);
  if (!right) throw Error(who + " cannot be retargeted: " + problem);
  r.left = *left;
  r.right = *right;
  std::optional<std::size_t> neck, head, left_thigh, right_thigh, left_hip_only, right_hip_only;
  for (std::size_t j = 0; j < clip.joints().size(); ++j) {
    const auto t = tokens(clip.joints()[j].name);
    if (!neck && has(t, {"neck"})) neck = j;
    if (!head && has(t, {"head"}) && !has(t, {"end", "top", "site", "nub"})) head = j;
    const Side s = side_of(t);
    // The thigh's first joint; a joint only named "hip" (CMU's LHipJoint sits at the hips'
    // centre) only when there is no thigh.
    const bool thigh = has(t, {"upleg", "thigh", "femur"}) || (has(t, {"up", "upper"}) && has(t, {"leg"}));
    const bool hip = has(t, {"hip"});
    auto& side_thigh = s == Side::Left ? left_thigh : right_thigh;
    auto& side_hip = s == Side::Left ? left_hip_only : right_hip_only;
    if (s != Side::None && thigh && !side_thigh) side_thigh = j;
    if (s != Side::None && hip && !thigh && !side_hip) side_hip = j;
  }
  r.left_hip = left_thigh ? left_thigh : left_hip_only;
  r.right_hip = right_thigh ? right_thigh : right_hip_only;
  if (!neck) {  // the spine's top: the nearest joint above both shoulders
    std::vector<std::size_t> above;
    for (auto p = clip.joints()[r.left.shoulder].parent; p; p = clip.joints()[*p].parent) above.push_back(*p);
    for (auto p = clip.joints()[r.right.shoulder].parent; p; p = clip.joints()[*p].parent) {
      if (std::find(above.begin(), above.end(), *p) != above.end()) {
        neck = *p;
        break;
      }
    }
  }
  if (!neck || *neck == r.hips) throw Error(who + " cannot be retargeted: no neck or spine above the hips");
  r.neck = *neck;
  r.head = head;
  if (!r.left_hip || !r.right_hip) r.left_hip = r.right_hip = std::nullopt;
  return r;
}

Retargeter::Retargeter(const mocap::BvhClip& clip, std::shared_ptr<const robot::RobotModel> model, RetargetRobot robot,
                       RetargetOptions options)
    : clip_(clip), model_(std::move(model)), robot_(std::move(robot)), roles_(SkeletonRoles::find(clip)) {
  torso_link_ = model_->link_index(robot_.torso_link);
  right_ = robot_arm(robot_.right);
  left_ = robot_arm(robot_.left);
  for (const auto* joint : {&robot_.torso_pitch, &robot_.torso_yaw, &robot_.neck_pitch, &robot_.neck_roll}) {
    if (!joint->empty()) (void)model_->dof_index(*joint);  // throws naming a joint the model lacks
  }
  if (!options.up.empty()) {
    up_ = axis_from_name(options.up);
  } else {
    // The head above the hips: the mean hips-to-neck direction over the frames, snapped to an axis.
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const std::size_t frames = clip_.frame_count(), step = std::max<std::size_t>(1, frames / 50);
    for (std::size_t f = 0; f < frames; f += step) {
      const auto g = clip_.global_transforms(f);
      sum += unit_or_zero(g[roles_.neck].translation() - g[roles_.hips].translation());
    }
    if (frames == 0 || sum.norm() < 1e-9) throw Error(clip_.source() + " has no frames to find its up axis in");
    Eigen::Index axis = 0;
    sum.cwiseAbs().maxCoeff(&axis);
    up_ = Eigen::Vector3d::Unit(axis) * (sum[axis] > 0 ? 1.0 : -1.0);
  }
  left_handed_ = options.left_handed.value_or(false);
  rest_ = model_->neutral_configuration();
}

Retargeter::RobotArm Retargeter::robot_arm(const RetargetRobot::Arm& arm) const {
  RobotArm a;
  a.upper_arm = model_->link_index(arm.upper_arm);
  a.forearm = model_->link_index(arm.forearm);
  a.wrist = model_->link_index(arm.wrist);
  a.hand_end = model_->link_index(arm.hand_end);
  const std::size_t hand = model_->link_index(arm.hand);
  for (auto j = model_->links()[hand].parent_joint; j;
       j = model_->links()[model_->joints()[*j].parent_link].parent_joint) {
    if (const auto dof = model_->joints()[*j].dof) a.dofs.push_back(static_cast<Eigen::Index>(*dof));
    if (model_->joints()[*j].parent_link == torso_link_) break;
  }
  if (a.dofs.empty())
    throw Error("the robot's hand link '" + arm.hand + "' has no joint below '" + robot_.torso_link + "'");
  const auto fk = model_->forward_kinematics(model_->neutral_configuration());
  const auto at = [&](std::size_t link) { return fk[link].translation(); };
  a.upper = (at(a.forearm) - at(a.upper_arm)).norm();
  a.fore = (at(a.wrist) - at(a.forearm)).norm();
  a.hand = (at(a.hand_end) - at(a.wrist)).norm();
  if (a.upper < 1e-6 || a.fore < 1e-6) {
    throw Error("the robot's arm links '" + arm.upper_arm + "', '" + arm.forearm + "', '" + arm.wrist +
                "' do not make an upper arm and a forearm");
  }
  return a;
}

void Retargeter::set_rest(const Eigen::VectorXd& rest) {
  if (rest.size() != static_cast<Eigen::Index>(model_->dof()))
    throw Error("the retargeting's rest pose has the wrong size");
  rest_ = rest;
  last_.resize(0);
}

std::vector<Eigen::Index> Retargeter::driven_dofs() const {
  std::vector<Eigen::Index> out = right_.dofs;
  out.insert(out.end(), left_.dofs.begin(), left_.dofs.end());
  for (const auto* joint : {&robot_.torso_pitch, &robot_.torso_yaw, &robot_.neck_pitch, &robot_.neck_roll}) {
    if (joint->empty() || (joint == &robot_.torso_yaw && !roles_.left_hip)) continue;
    if ((joint == &robot_.neck_pitch || joint == &robot_.neck_roll) && !roles_.head) continue;
    out.push_back(static_cast<Eigen::Index>(model_->dof_index(*joint)));
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::optional<Eigen::Index> Retargeter::dof_of(const std::string& joint) const {
  if (joint.empty()) return std::nullopt;
  return static_cast<Eigen::Index>(model_->dof_index(joint));
}

void Retargeter::map(std::span<const double> values, Eigen::VectorXd& joints) {
  if (values.size() != clip_.channel_count()) {
    throw Error("a frame of " + std::to_string(values.size()) + " values for a skeleton of " +
                std::to_string(clip_.channel_count()) + " channels");
  }
  if (last_.size() == 0) last_ = rest_;
  joints = last_;
  const auto g = clip_.global_transforms(values);
  const auto p = [&](std::size_t j) { return g[j].translation(); };
  const double hand_sign = left_handed_ ? -1.0 : 1.0;

  // The person's torso frame: up from the hips to the neck, left across the shoulders.
  const Eigen::Vector3d up = unit_or_zero(p(roles_.neck) - p(roles_.hips));
  Eigen::Vector3d left = p(roles_.left.shoulder) - p(roles_.right.shoulder);
  left = unit_or_zero(left - up * up.dot(left));
  if (up.isZero() || left.isZero()) return;  // a degenerate frame: keep the last pose
  const Eigen::Vector3d forward = hand_sign * left.cross(up);
  Eigen::Matrix3d torso;
  torso << forward, left, up;  // columns: the torso's axes in the file's frame
  const auto in_torso = [&](const Eigen::Vector3d& v) -> Eigen::Vector3d {
    return torso.transpose() * unit_or_zero(v);
  };

  // The torso's lean and turn against the hips (the world's up, and the legs when there are).
  Eigen::Vector3d hips_left = roles_.left_hip ? p(*roles_.left_hip) - p(*roles_.right_hip) : left;
  hips_left = unit_or_zero(hips_left - up_ * up_.dot(hips_left));
  const Eigen::Vector3d hips_forward = hand_sign * hips_left.cross(up_);
  if (const auto pitch = dof_of(robot_.torso_pitch); pitch && !hips_left.isZero()) {
    joints[*pitch] = std::atan2(up.dot(hips_forward), up.dot(up_));
  }
  if (const auto yaw = dof_of(robot_.torso_yaw); yaw && roles_.left_hip && !hips_left.isZero()) {
    Eigen::Vector3d shoulders = unit_or_zero(left - up_ * up_.dot(left));
    joints[*yaw] = hand_sign * std::atan2(up_.dot(hips_left.cross(shoulders)), hips_left.dot(shoulders));
  }
  if (roles_.head) {
    const Eigen::Vector3d h = in_torso(p(*roles_.head) - p(roles_.neck));
    if (const auto pitch = dof_of(robot_.neck_pitch)) joints[*pitch] = std::atan2(h.x(), h.z());
    if (const auto roll = dof_of(robot_.neck_roll)) joints[*roll] = std::atan2(-h.y(), h.z());
  }
  joints = model_->clamp_to_limits(joints);

  for (const auto& [arm, robot_arm] : {std::pair{&roles_.right, &right_}, std::pair{&roles_.left, &left_}}) {
    const Eigen::Vector3d d_upper = in_torso(p(arm->elbow) - p(arm->shoulder));
    const Eigen::Vector3d d_fore = in_torso(p(arm->wrist) - p(arm->elbow));
    std::optional<Eigen::Vector3d> d_hand;
    if (arm->hand_end) {
      d_hand = in_torso(p(*arm->hand_end) - p(arm->wrist));
    } else if (arm->hand_end_site) {
      d_hand = in_torso(g[arm->wrist] * *arm->hand_end_site - p(arm->wrist));
    }
    if (d_hand && d_hand->isZero()) d_hand.reset();
    if (d_upper.isZero() || d_fore.isZero()) continue;
    solve_arm(*robot_arm, d_upper, d_fore, d_hand, joints);
  }
  last_ = joints;
}

void Retargeter::solve_arm(const RobotArm& arm, const Eigen::Vector3d& d_upper, const Eigen::Vector3d& d_fore,
                           const std::optional<Eigen::Vector3d>& d_hand, Eigen::VectorXd& q) {
  model_->forward_kinematics(q, links_);
  const Eigen::Isometry3d to_torso = links_[torso_link_].inverse();
  const Eigen::Vector3d shoulder = to_torso * links_[arm.upper_arm].translation();
  const Eigen::Vector3d elbow = shoulder + arm.upper * d_upper;
  const Eigen::Vector3d wrist = elbow + arm.fore * d_fore;
  const double w = d_hand ? std::sqrt(robot_.hand_weight) : 0.0;
  const Eigen::Vector3d hand = wrist + arm.hand * d_hand.value_or(Eigen::Vector3d::Zero());
  const auto n = static_cast<Eigen::Index>(arm.dofs.size());

  const auto residual = [&](const Eigen::VectorXd& config) {
    model_->forward_kinematics(config, links_);
    Eigen::Matrix<double, 9, 1> e;
    e.segment<3>(0) = elbow - to_torso * links_[arm.forearm].translation();
    e.segment<3>(3) = wrist - to_torso * links_[arm.wrist].translation();
    e.segment<3>(6) = w * (hand - to_torso * links_[arm.hand_end].translation());
    return e;
  };
  constexpr double kStep = 1e-6, kDamping = 0.02;
  Eigen::Matrix<double, 9, Eigen::Dynamic> jacobian(9, n);
  for (int iteration = 0; iteration < 30; ++iteration) {
    const Eigen::Matrix<double, 9, 1> e = residual(q);
    for (Eigen::Index k = 0; k < n; ++k) {
      Eigen::VectorXd moved = q;
      moved[arm.dofs[static_cast<std::size_t>(k)]] += kStep;
      jacobian.col(k) = (e - residual(moved)) / kStep;  // d(position)/dq
    }
    const Eigen::MatrixXd normal =
        jacobian.transpose() * jacobian + kDamping * kDamping * Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd delta = normal.ldlt().solve(jacobian.transpose() * e);
    for (Eigen::Index k = 0; k < n; ++k) q[arm.dofs[static_cast<std::size_t>(k)]] += delta[k];
    q = model_->clamp_to_limits(q);
    if (delta.norm() < 1e-7) break;
  }
}

}  // namespace selfsim::mapping
