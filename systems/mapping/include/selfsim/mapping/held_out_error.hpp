// How well a learned zone map predicts poses it was not fitted to: the joint error in
// degrees (root mean square over the held-out poses and the zone's joints) and the error
// of the zone's effector in centimetres (mean over the poses of the distance between the
// effector with the mapped joints and with the joints the robot measured, the rest of the
// robot as measured). What `selfsim calibrate` prints and the mapping figures plot.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "selfsim/mapping/zone_file.hpp"
#include "selfsim/mapping/zone_mapper.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::mapping {

struct HeldOutError {
  std::size_t poses = 0;  // held-out poses scored
  double rms_deg = 0.0;
  double ee_cm = 0.0;  // 0 when the zone names no effector
};

// `robot`: per held-out sample, the robot's whole measured joint vector. Throws
// selfsim::Error for an untrained mapper, no samples, mismatched sizes or an effector the
// model lacks.
[[nodiscard]] HeldOutError held_out_error(const ZoneMapper& mapper, const ZoneDefinition& zone,
                                          const std::vector<TrainingSample>& samples,
                                          const std::vector<Eigen::VectorXd>& robot, const robot::RobotModel& model);

}  // namespace selfsim::mapping
