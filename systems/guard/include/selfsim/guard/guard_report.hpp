// GuardReport: the guard component's answer to each JointTargets (channel
// `guard.reports` by convention), so the Motor System learns that a movement was refused
// and why, and where the robot is held.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace selfsim::guard {

struct GuardReport {
  std::uint64_t target_sequence = 0;  // the JointTargets::sequence this answers
  bool approved = true;
  std::string reason;         // the verdict in words when refused ("self_collision a b")
  Eigen::VectorXd last_safe;  // the pose the robot is held at (the last approved one)
};

}  // namespace selfsim::guard
