#include "selfsim/mapping/body_mapper.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "selfsim/util/error.hpp"

namespace selfsim::mapping {

BodyMapper::BodyMapper(const robot::RobotModel& model, std::vector<std::unique_ptr<ZoneMapper>> zones) {
  if (zones.empty()) throw Error("a body map of robot '" + model.name() + "' needs at least one zone");
  std::map<std::string, std::string> zone_of_joint;
  for (auto& mapper : zones) {
    if (!mapper || !mapper->trained())
      throw Error("a body map of robot '" + model.name() + "' was given an untrained zone");
    const ZoneLayout& layout = mapper->layout();
    if (layout.robot != model.name()) {
      throw Error("zone '" + layout.zone + "' was trained for robot '" + layout.robot + "', not '" + model.name() +
                  "'");
    }
    Zone zone{.mapper = nullptr, .assembler = ReadingAssembler(layout.channels)};
    for (const auto& joint : layout.joints) {
      const auto dof = model.find_dof(joint);
      if (!dof) {
        throw Error("zone '" + layout.zone + "' maps joint '" + joint + "', which robot '" + model.name() +
                    "' does not have as a degree of freedom");
      }
      if (auto [it, fresh] = zone_of_joint.emplace(joint, layout.zone); !fresh) {
        throw Error("joint '" + joint + "' is in two zones: '" + it->second + "' and '" + layout.zone + "'");
      }
      zone.dofs.push_back(*dof);
    }
    zone.reading.resize(static_cast<Eigen::Index>(layout.channels.size()));
    zone.joints.resize(static_cast<Eigen::Index>(layout.joints.size()));
    zone.mapper = std::move(mapper);
    zones_.push_back(std::move(zone));
  }
  // Rest: zero, or the nearest limit when zero is outside a joint's range.
  rest_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model.dof()));
  const auto& dof_joints = model.dof_joints();
  for (std::size_t i = 0; i < dof_joints.size(); ++i) {
    const auto& limits = model.joints()[dof_joints[i]].limits;
    rest_[static_cast<Eigen::Index>(i)] = std::clamp(0.0, limits.lower, limits.upper);
  }
}

void BodyMapper::set_rest(const Eigen::VectorXd& rest) {
  if (rest.size() != rest_.size() || !rest.allFinite()) {
    throw Error("the rest pose of a body map needs " + std::to_string(rest_.size()) + " finite joint positions, not " +
                std::to_string(rest.size()));
  }
  rest_ = rest;
}

bool BodyMapper::map(const mocap::MocapFrame& frame, OtherJointState& out) {
  if (out.positions.size() != rest_.size()) {
    out.positions = rest_;
    out.mapped.assign(static_cast<std::size_t>(rest_.size()), 0);
  }
  std::fill(out.mapped.begin(), out.mapped.end(), std::uint8_t{0});
  skipped_.clear();
  bool any = false;
  for (std::size_t z = 0; z < zones_.size(); ++z) {
    Zone& zone = zones_[z];
    if (!zone.assembler.assemble(frame, zone.reading)) {
      skipped_.push_back(z);
      continue;
    }
    zone.mapper->map(zone.reading, zone.joints);
    if (!zone.joints.allFinite()) {  // a map never gives this from finite readings; refuse it anyway
      skipped_.push_back(z);
      continue;
    }
    for (std::size_t j = 0; j < zone.dofs.size(); ++j) {
      out.positions[static_cast<Eigen::Index>(zone.dofs[j])] = zone.joints[static_cast<Eigen::Index>(j)];
      out.mapped[zone.dofs[j]] = 1;
    }
    ++zone.mapped;
    any = true;
  }
  out.time = frame.t;
  if (any) out.frame = frames_++;
  return any;
}

std::vector<BodyMapper::ZoneStatus> BodyMapper::status() const {
  std::vector<ZoneStatus> out;
  for (const auto& zone : zones_) {
    out.push_back({zone.mapper->layout().zone, zone.mapped,
                   zone.assembler.dropped_missing() + zone.assembler.dropped_non_finite(),
                   zone.assembler.last_problem()});
  }
  return out;
}

}  // namespace selfsim::mapping
