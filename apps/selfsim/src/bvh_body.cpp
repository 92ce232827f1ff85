#include "bvh_body.hpp"

#include "selfsim/mapping/mapping_file.hpp"

namespace selfsim::cli {

void add_bvh_body_options(CLI::App& command, BvhBodyOptions& options) {
  command
      .add_option("--mapper", options.mappers,
                  "retarget (any humanoid skeleton, no calibration) or mapping files, one per zone (repeatable)")
      ->capture_default_str();
  command.add_option("--up", options.up,
                     "retarget: the file's up axis (x, y, z, -x, -y, -z; default: from the frames)");
  command.add_flag("--left-handed", options.left_handed, "retarget: the file's frame is left-handed (mirror it)");
  command.add_option("--units", options.units, "Mapping files: the file's length unit (m, cm, mm, inch)")
      ->capture_default_str();
}

BvhBody::BvhBody(const mocap::BvhClip& clip, std::shared_ptr<const robot::RobotModel> model,
                 const BvhBodyOptions& options)
    : clip_(clip), model_(std::move(model)), body_(model_, mapping::EffectorLinks{}) {
  if (options.mappers.size() == 1 && options.mappers[0] == "retarget") {
    mapping::RetargetOptions r;
    r.up = options.up;
    if (options.left_handed) r.left_handed = true;
    retargeter_ = std::make_unique<mapping::Retargeter>(clip, model_, mapping::RetargetRobot{}, r);
    return;
  }
  suit_ = std::make_unique<mocap::SuitMapping>(clip, std::map<std::string, std::string>{},
                                               mocap::units_to_metres(options.units));
  std::vector<std::unique_ptr<mapping::ZoneMapper>> zones;
  for (const auto& f : options.mappers) zones.push_back(mapping::load_mapping(f));
  mapper_ = std::make_unique<mapping::BodyMapper>(*model_, std::move(zones));
  frame_.channels = suit_->channels();
}

bool BvhBody::frame(std::size_t f, mapping::OtherJointState& joints, mapping::OtherEffectors& effectors) {
  const double t = static_cast<double>(f) * clip_.frame_time();
  if (retargeter_) {
    retargeter_->map(clip_.frame(f), joints.positions);
    joints.mapped.assign(model_->dof(), 1);
  } else {
    frame_.t = t;
    suit_->apply(clip_.frame(f), frame_.values);
    if (!mapper_->map(frame_, joints)) return false;
  }
  joints.time = t;
  body_.follow(joints, effectors);
  return true;
}

std::string BvhBody::describe() const {
  if (retargeter_) {
    const auto& r = retargeter_->roles();
    const auto& j = clip_.joints();
    return "retargeting (arms from " + j[r.right.shoulder].name + "/" + j[r.right.elbow].name + "/" +
           j[r.right.wrist].name + " and " + j[r.left.shoulder].name + "/" + j[r.left.elbow].name + "/" +
           j[r.left.wrist].name + ")";
  }
  std::string s = "the learned maps";
  for (const auto& z : mapper_->status()) {
    if (z.dropped > 0)
      s += "\n  zone " + z.zone + ": " + std::to_string(z.dropped) + " frames skipped: " + z.last_problem;
  }
  return s;
}

}  // namespace selfsim::cli
