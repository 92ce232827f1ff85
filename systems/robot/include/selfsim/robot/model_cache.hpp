// RobotModelCache: the run's robot models, loaded once and shared (a selfsim::Services
// entry). The motor system, the guard, the virtual world and the drivers of one run all
// use the same RobotModel object for the config's `robot:` block (their allowed-collision
// set is shared the same way by guard::AllowedCollisionsCache).
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "selfsim/component/component.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::robot {

class RobotModelCache {
 public:
  // The model the config names. Throws Error naming `component` when the config has no
  // `robot:` block, or the loader's error for a bad URDF.
  [[nodiscard]] std::shared_ptr<const RobotModel> load(const RobotModelRef& ref, const std::string& component);

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const RobotModel>> models_;
};

}  // namespace selfsim::robot
