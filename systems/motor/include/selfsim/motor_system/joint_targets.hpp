// JointTargets: what the Motor System asks the guard for, once per tick (channel
// `motor.targets` by convention). Only the guard turns them into commands
// (guard::GuardedCommand) that actuator drivers accept.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace selfsim::motor_system {

// A deliberate contact the current movement makes (a fingertip on the button it pushes):
// the guard lets this link touch this world object while the targets ask for it.
struct ContactAllowance {
  std::string link;
  std::string object;

  friend bool operator==(const ContactAllowance&, const ContactAllowance&) = default;
};

struct JointTargets {
  std::uint64_t sequence = 0;  // increases by one per published target
  Eigen::VectorXd positions;   // one per degree of freedom of the robot model
  std::vector<ContactAllowance> contacts;
  std::string movement;  // the movement being played ("" when holding)
  std::string pose;      // the pose it is at or heading to
};

}  // namespace selfsim::motor_system
