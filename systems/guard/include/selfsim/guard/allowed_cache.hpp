// AllowedCollisionsCache: the run's allowed-collision sets, one per robot model, computed
// or read once and shared (a selfsim::Services entry beside robot::RobotModelCache), so
// the guard and the tools that check the same robot skip the same pairs.
#pragma once

#include <map>
#include <memory>
#include <mutex>

#include "selfsim/guard/allowed_collisions.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::guard {

class AllowedCollisionsCache {
 public:
  // The allowed-collision set for `model`: its adjacent pairs plus the computed set
  // stored beside the URDF (STEM.allowed.yaml) when that file matches the URDF's hash;
  // computed now (and logged as a warning) when it is missing or stale.
  [[nodiscard]] std::shared_ptr<const AllowedCollisions> allowed(const std::shared_ptr<const robot::RobotModel>& model);

 private:
  std::mutex mutex_;
  std::map<const robot::RobotModel*, std::shared_ptr<const AllowedCollisions>> allowed_;
};

}  // namespace selfsim::guard
