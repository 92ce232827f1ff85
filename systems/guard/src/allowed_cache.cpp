#include "selfsim/guard/allowed_cache.hpp"

#include <filesystem>

#include "selfsim/log.hpp"

namespace selfsim::guard {

std::shared_ptr<const AllowedCollisions> AllowedCollisionsCache::allowed(
    const std::shared_ptr<const robot::RobotModel>& model) {
  std::lock_guard lock(mutex_);
  auto& slot = allowed_[model.get()];
  if (slot) return slot;
  AllowedCollisions set = adjacent_pairs(*model);
  const std::filesystem::path file = default_allowed_file(model->source_file());
  bool loaded = false;
  if (std::filesystem::exists(file)) {
    AllowedFile stored = load_allowed_collisions(file);
    if (stored.model_hash == model_hash(*model)) {
      stored.allowed.check_links(*model, file.string());
      set.merge(stored.allowed);
      loaded = true;
    } else {
      log().warn(
          "{} was computed for another version of {}; computing the allowed set again "
          "(regenerate it with `selfsim guard allowed`)",
          file.string(), model->source_file().string());
    }
  } else {
    log().warn(
        "no allowed-collision file {} for {}; computing the allowed set now "
        "(store it with `selfsim guard allowed`)",
        file.string(), model->source_file().string());
  }
  if (!loaded) set.merge(compute_allowed_collisions(*model));
  slot = std::make_shared<const AllowedCollisions>(std::move(set));
  return slot;
}

}  // namespace selfsim::guard
