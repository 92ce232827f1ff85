// RobotModelCache: the run's robot models, loaded once and shared (a selfsim::Services
// entry). The motor system, the guard, the virtual world and the drivers of one run all
// use the same RobotModel object for the config's `robot:` block, and the same
// allowed-collision set.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "selfsim/component/component.hpp"
#include "selfsim/guard/allowed_collisions.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::robot {

class RobotModelCache {
 public:
  // The model the config names. Throws Error naming `component` when the config has no
  // `robot:` block, or the loader's error for a bad URDF.
  [[nodiscard]] std::shared_ptr<const RobotModel> load(const RobotModelRef& ref, const std::string& component);

  // The allowed-collision set for `model`: its adjacent pairs plus the computed set
  // stored beside the URDF (STEM.allowed.yaml) when that file matches the URDF's hash;
  // computed now (and logged as a warning) when it is missing or stale.
  [[nodiscard]] std::shared_ptr<const guard::AllowedCollisions> allowed(const std::shared_ptr<const RobotModel>& model);

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const RobotModel>> models_;
  std::map<const RobotModel*, std::shared_ptr<const guard::AllowedCollisions>> allowed_;
};

}  // namespace selfsim::robot
