#include "selfsim/robot/model_cache.hpp"

#include <filesystem>

#include "selfsim/log.hpp"

namespace selfsim::robot {

std::shared_ptr<const RobotModel> RobotModelCache::load(const RobotModelRef& ref, const std::string& component) {
  if (ref.model_path.empty()) {
    throw Error("component '" + component + "' needs the robot model, but the config has no robot: block "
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

std::shared_ptr<const guard::AllowedCollisions> RobotModelCache::allowed(
    const std::shared_ptr<const RobotModel>& model) {
  std::lock_guard lock(mutex_);
  auto& slot = allowed_[model.get()];
  if (slot) return slot;
  guard::AllowedCollisions set = guard::adjacent_pairs(*model);
  const std::filesystem::path file = guard::default_allowed_file(model->source_file());
  bool loaded = false;
  if (std::filesystem::exists(file)) {
    guard::AllowedFile stored = guard::load_allowed_collisions(file);
    if (stored.model_hash == guard::model_hash(*model)) {
      stored.allowed.check_links(*model, file.string());
      set.merge(stored.allowed);
      loaded = true;
    } else {
      log().warn("{} was computed for another version of {}; computing the allowed set again "
                  "(regenerate it with `selfsim guard allowed`)",
                  file.string(), model->source_file().string());
    }
  } else {
    log().warn("no allowed-collision file {} for {}; computing the allowed set now "
                "(store it with `selfsim guard allowed`)",
                file.string(), model->source_file().string());
  }
  if (!loaded) set.merge(guard::compute_allowed_collisions(*model));
  slot = std::make_shared<const guard::AllowedCollisions>(std::move(set));
  return slot;
}

}  // namespace selfsim::robot
