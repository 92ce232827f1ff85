#include "selfsim/robot/model_cache.hpp"

#include <filesystem>

#include "selfsim/log.hpp"

namespace selfsim::robot {

std::shared_ptr<const RobotModel> RobotModelCache::load(const RobotModelRef& ref, const std::string& component) {
  if (ref.model_path.empty()) {
    throw Error("component '" + component +
                "' needs the robot model, but the config has no robot: block "
                "(add robot: {model: robots/leo/leo.urdf})");
  }
  std::lock_guard lock(mutex_);
  auto& slot = models_[ref.model_path];
  if (!slot) {
    LoadOptions options;
    for (const auto& [name, dir] : ref.package_paths) options.package_paths.emplace(name, dir);
    slot = std::make_shared<const RobotModel>(RobotModel::load(ref.model_path, options));
  }
  return slot;
}

}  // namespace selfsim::robot
