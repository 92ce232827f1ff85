// JointState: where the robot's joints are, as an actuator driver measured or applied
// them. Published on the bus (channel `robot.joint_state` by convention) by every
// actuator driver, virtual or real, so that a config can swap one for the other.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace selfsim::robot {

struct JointState {
  double time = 0.0;                   // run time of the measurement (s)
  Eigen::VectorXd positions;           // one per degree of freedom of the robot model
  Eigen::VectorXd velocities;          // same size; zero when the driver cannot tell
  std::uint64_t command_sequence = 0;  // the guard sequence of the last command applied
};

}  // namespace selfsim::robot
