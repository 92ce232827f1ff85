// The Motor System's error: a bad pose graph, an unknown movement, blend parameters out
// of range. Every message names the pose, the movement or the joint.
#pragma once

#include "selfsim/util/error.hpp"

namespace selfsim::motor_system {

class MotorError : public Error {
 public:
  using Error::Error;
  ~MotorError() override;  // defined in the core: see selfsim::Error
};

}  // namespace selfsim::motor_system
