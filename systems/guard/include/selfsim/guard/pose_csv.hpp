// Pose files for `selfsim guard check`: CSV whose header row names joints (degrees of
// freedom of the model, any order); each further row is one pose, one value per column.
// Joints the header leaves out stay at 0. Empty lines are skipped; values are decimal
// numbers (`nan` and `inf` are read as such, and the guard then rejects the pose).
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "selfsim/robot/robot_model.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim::guard {

struct PoseTable {
  std::vector<std::string> columns;  // the header's joint names
  std::vector<Eigen::VectorXd> poses;
  std::vector<int> lines;  // the file line of each pose
};

// Throws InputError naming file:line:column for an unknown joint (with the nearest
// known name), a joint named twice, a row with the wrong number of values, or a value
// that is not a number.
[[nodiscard]] PoseTable read_pose_csv(const std::filesystem::path& file, const robot::RobotModel& model);
[[nodiscard]] PoseTable parse_pose_csv(const std::string& text, const std::string& source,
                                       const robot::RobotModel& model);

}  // namespace selfsim::guard
