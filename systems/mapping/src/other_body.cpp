#include "selfsim/mapping/other_body.hpp"

#include "selfsim/util/error.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim::mapping {

namespace {

std::size_t effector_link(const robot::RobotModel& model, const std::string& link, const char* effector) {
  if (auto index = model.find_link(link)) return *index;
  std::vector<std::string> names;
  for (const auto& l : model.links()) names.push_back(l.name);
  std::string sentence = "robot '" + model.name() + "' has no link '" + link + "' for the person's " + effector;
  if (auto near = nearest_name(link, names)) sentence += " (did you mean '" + *near + "'?)";
  throw Error(sentence);
}

}  // namespace

OtherBody::OtherBody(std::shared_ptr<const robot::RobotModel> model, const EffectorLinks& links)
    : model_(std::move(model)) {
  if (!model_) throw Error("OtherBody needs a robot model");
  right_hand_ = effector_link(*model_, links.right_hand, "right hand");
  left_hand_ = effector_link(*model_, links.left_hand, "left hand");
  head_ = effector_link(*model_, links.head, "head");
}

void OtherBody::follow(const OtherJointState& joints, OtherEffectors& out) {
  model_->forward_kinematics(joints.positions, link_poses_);
  out.time = joints.time;
  out.right_hand = link_poses_[right_hand_].translation();
  out.left_hand = link_poses_[left_hand_].translation();
  out.head = link_poses_[head_].translation();
}

}  // namespace selfsim::mapping
