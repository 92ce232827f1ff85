// RobotModel: lookups, limits and forward kinematics. Loading is in urdf_loader.cpp.
#include <algorithm>
#include <set>

#include "selfsim/robot/robot_model.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim::robot {
namespace {

template <class Map>
std::vector<std::string> keys(const Map& map) {
  std::vector<std::string> out;
  out.reserve(map.size());
  for (const auto& [name, index] : map) out.push_back(name);
  return out;
}

std::string unknown(const char* what, std::string_view name, const std::vector<std::string>& known) {
  std::string message = std::string("robot has no ") + what + " '" + std::string(name) + "'";
  if (auto near = nearest_name(name, known)) message += "; did you mean '" + *near + "'?";
  return message;
}

}  // namespace

const char* to_string(JointType type) {
  switch (type) {
    case JointType::Fixed:
      return "fixed";
    case JointType::Revolute:
      return "revolute";
    case JointType::Continuous:
      return "continuous";
    case JointType::Prismatic:
      return "prismatic";
  }
  return "?";
}

void RobotModel::finish() {
  // Degrees of freedom: moving joints that mimic nothing, in declaration order.
  dof_joints_.clear();
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    Joint& joint = joints_[j];
    joint.dof.reset();
    if (joint.is_moving() && !joint.mimic) {
      joint.dof = dof_joints_.size();
      dof_joints_.push_back(j);
    }
  }
  const auto n = static_cast<Eigen::Index>(dof_joints_.size());
  lower_.resize(n);
  upper_.resize(n);
  velocity_.resize(n);
  effort_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const JointLimits& l = joints_[dof_joints_[static_cast<std::size_t>(i)]].limits;
    lower_[i] = l.lower;
    upper_[i] = l.upper;
    velocity_[i] = l.velocity;
    effort_[i] = l.effort;
  }

  // Tree order: depth first from the root, children in declaration order.
  tree_order_.clear();
  tree_order_.reserve(links_.size());
  std::vector<std::size_t> stack{root_};
  while (!stack.empty()) {
    const std::size_t link = stack.back();
    stack.pop_back();
    tree_order_.push_back(link);
    const auto& children = links_[link].child_joints;
    for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(joints_[*it].child_link);
  }

  // The FK program: one step per non-root link, parents first; mimic chains composed.
  fk_steps_.clear();
  fk_steps_.reserve(tree_order_.size());
  for (std::size_t link : tree_order_) {
    if (!links_[link].parent_joint) continue;
    const Joint& joint = joints_[*links_[link].parent_joint];
    FkStep step;
    step.origin = joint.origin;
    step.axis = joint.axis;
    step.link = link;
    step.parent = joint.parent_link;
    step.type = joint.type;
    if (joint.is_moving()) {
      double multiplier = 1.0, offset = 0.0;
      const Joint* at = &joint;
      while (at->mimic) {  // position = m * leader + o, leader = m' * next + o', ...
        offset += multiplier * at->mimic->offset;
        multiplier *= at->mimic->multiplier;
        at = &joints_[at->mimic->joint];
      }
      step.q_index = static_cast<std::ptrdiff_t>(*at->dof);
      step.multiplier = multiplier;
      step.offset = offset;
    }
    fk_steps_.push_back(step);
  }
}

std::optional<std::size_t> RobotModel::find_link(std::string_view name) const {
  const auto it = link_by_name_.find(name);
  if (it == link_by_name_.end()) return std::nullopt;
  return it->second;
}

std::optional<std::size_t> RobotModel::find_joint(std::string_view name) const {
  const auto it = joint_by_name_.find(name);
  if (it == joint_by_name_.end()) return std::nullopt;
  return it->second;
}

std::size_t RobotModel::link_index(std::string_view name) const {
  if (auto i = find_link(name)) return *i;
  throw Error(unknown("link", name, keys(link_by_name_)));
}

std::size_t RobotModel::joint_index(std::string_view name) const {
  if (auto i = find_joint(name)) return *i;
  throw Error(unknown("joint", name, keys(joint_by_name_)));
}

std::vector<std::string> RobotModel::dof_names() const {
  std::vector<std::string> out;
  out.reserve(dof_joints_.size());
  for (std::size_t j : dof_joints_) out.push_back(joints_[j].name);
  return out;
}

std::optional<std::size_t> RobotModel::find_dof(std::string_view joint_name) const {
  const auto j = find_joint(joint_name);
  if (!j) return std::nullopt;
  return joints_[*j].dof;
}

std::size_t RobotModel::dof_index(std::string_view joint_name) const {
  if (auto i = find_dof(joint_name)) return *i;
  if (auto j = find_joint(joint_name)) {
    const Joint& joint = joints_[*j];
    if (joint.mimic) {
      throw Error("joint '" + joint.name + "' mimics '" + joints_[joint.mimic->joint].name +
                  "' and is not a degree of freedom");
    }
    throw Error("joint '" + joint.name + "' is fixed and is not a degree of freedom");
  }
  throw Error(unknown("degree of freedom", joint_name, dof_names()));
}

Eigen::VectorXd RobotModel::neutral_configuration() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dof()));
  return clamp_to_limits(q);
}

Eigen::VectorXd RobotModel::configuration(const std::map<std::string, double, std::less<>>& positions) const {
  Eigen::VectorXd q = neutral_configuration();
  for (const auto& [name, value] : positions) q[static_cast<Eigen::Index>(dof_index(name))] = value;
  return q;
}

Eigen::VectorXd RobotModel::clamp_to_limits(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  if (q.size() != lower_.size()) {
    throw Error("joint vector has " + std::to_string(q.size()) + " entries; robot '" + name_ + "' has " +
                std::to_string(dof()) + " degrees of freedom");
  }
  return q.cwiseMax(lower_).cwiseMin(upper_);
}

bool RobotModel::within_position_limits(const Eigen::Ref<const Eigen::VectorXd>& q, double tolerance) const {
  if (q.size() != lower_.size()) {
    throw Error("joint vector has " + std::to_string(q.size()) + " entries; robot '" + name_ + "' has " +
                std::to_string(dof()) + " degrees of freedom");
  }
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const Joint& joint = joints_[j];
    if (!joint.is_moving()) continue;
    const double p = joint_position(q, j);
    if (p < joint.limits.lower - tolerance || p > joint.limits.upper + tolerance) return false;
  }
  return true;
}

double RobotModel::joint_position(const Eigen::Ref<const Eigen::VectorXd>& q, std::size_t joint) const {
  const Joint* at = &joints_.at(joint);
  if (!at->is_moving()) return 0.0;
  double multiplier = 1.0, offset = 0.0;
  while (at->mimic) {
    offset += multiplier * at->mimic->offset;
    multiplier *= at->mimic->multiplier;
    at = &joints_[at->mimic->joint];
  }
  return multiplier * q[static_cast<Eigen::Index>(*at->dof)] + offset;
}

void RobotModel::forward_kinematics(const Eigen::Ref<const Eigen::VectorXd>& q,
                                    std::vector<Eigen::Isometry3d>& link_poses, const Eigen::Isometry3d& base) const {
  if (q.size() != static_cast<Eigen::Index>(dof_joints_.size())) {
    throw Error("joint vector has " + std::to_string(q.size()) + " entries; robot '" + name_ + "' has " +
                std::to_string(dof()) + " degrees of freedom");
  }
  if (link_poses.size() != links_.size()) link_poses.resize(links_.size());
  link_poses[root_] = base;
  for (const FkStep& step : fk_steps_) {
    const Eigen::Isometry3d& parent = link_poses[step.parent];
    Eigen::Isometry3d& pose = link_poses[step.link];
    pose.matrix().noalias() = parent.matrix() * step.origin.matrix();
    if (step.q_index < 0) continue;
    const double value = step.multiplier * q[step.q_index] + step.offset;
    if (step.type == JointType::Prismatic) {
      pose.translation() += pose.linear() * (step.axis * value);
    } else {
      const Eigen::Matrix3d rotation = Eigen::AngleAxisd(value, step.axis).toRotationMatrix();
      const Eigen::Matrix3d linear = pose.linear();
      pose.linear().noalias() = linear * rotation;
    }
  }
}

std::vector<Eigen::Isometry3d> RobotModel::forward_kinematics(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                              const Eigen::Isometry3d& base) const {
  std::vector<Eigen::Isometry3d> poses;
  forward_kinematics(q, poses, base);
  return poses;
}

Eigen::Isometry3d RobotModel::link_pose(const Eigen::Ref<const Eigen::VectorXd>& q, std::string_view link,
                                        const Eigen::Isometry3d& base) const {
  const std::size_t index = link_index(link);
  return forward_kinematics(q, base)[index];
}

std::vector<const MeshShape*> RobotModel::meshes() const {
  std::vector<const MeshShape*> out;
  std::set<const TriangleMesh*> seen;
  for (const Link& link : links_) {
    for (const auto* list : {&link.collisions, &link.visuals}) {
      for (const Geometry& g : *list) {
        const MeshShape* m = g.mesh();
        if (m != nullptr && seen.insert(m->mesh.get()).second) out.push_back(m);
      }
    }
  }
  return out;
}

}  // namespace selfsim::robot
