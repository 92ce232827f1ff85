#include "selfsim/mapping/held_out_error.hpp"

#include <cmath>
#include <numbers>

#include "selfsim/util/error.hpp"

namespace selfsim::mapping {

HeldOutError held_out_error(const ZoneMapper& mapper, const ZoneDefinition& zone,
                            const std::vector<TrainingSample>& samples, const std::vector<Eigen::VectorXd>& robot,
                            const robot::RobotModel& model) {
  const std::string& name = zone.layout.zone;
  if (!mapper.trained()) throw Error("the map of zone '" + name + "' is not trained: nothing to score");
  if (samples.empty()) throw Error("zone '" + name + "' has no held-out poses to score its map on");
  if (robot.size() != samples.size()) {
    throw Error("zone '" + name + "': " + std::to_string(samples.size()) + " held-out samples but " +
                std::to_string(robot.size()) + " robot joint vectors");
  }
  std::vector<Eigen::Index> dofs;
  for (const auto& joint : zone.layout.joints) dofs.push_back(static_cast<Eigen::Index>(model.dof_index(joint)));
  const bool has_effector = !zone.effector.empty();
  const std::size_t effector = has_effector ? model.link_index(zone.effector) : 0;

  HeldOutError out;
  out.poses = samples.size();
  Eigen::VectorXd mapped(static_cast<Eigen::Index>(dofs.size()));
  std::vector<Eigen::Isometry3d> links;
  double squared = 0.0, distance = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    mapper.map_checked(samples[i].reading, mapped);
    squared += (mapped - samples[i].joints).squaredNorm();
    if (!has_effector) continue;
    if (robot[i].size() != static_cast<Eigen::Index>(model.dof())) {
      throw Error("zone '" + name + "': a held-out robot joint vector has " + std::to_string(robot[i].size()) +
                  " values; " + model.name() + " has " + std::to_string(model.dof()));
    }
    model.forward_kinematics(robot[i], links);
    const Eigen::Vector3d actual = links[effector].translation();
    Eigen::VectorXd q = robot[i];
    for (std::size_t j = 0; j < dofs.size(); ++j) q[dofs[j]] = mapped[static_cast<Eigen::Index>(j)];
    model.forward_kinematics(q, links);
    distance += (links[effector].translation() - actual).norm();
  }
  const double count = static_cast<double>(samples.size());
  out.rms_deg = std::sqrt(squared / (count * static_cast<double>(dofs.size()))) * 180.0 / std::numbers::pi;
  out.ee_cm = has_effector ? 100.0 * distance / count : 0.0;
  return out;
}

}  // namespace selfsim::mapping
