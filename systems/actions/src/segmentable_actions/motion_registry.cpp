#include "selfsim/segmentable_actions/motion_registry.hpp"

#include <algorithm>

namespace selfsim::segmentable_actions {

void MotionRegistry::add(const std::shared_ptr<const ActionSegment>& segment) {
  if (!segment) return;
  for (const std::string& motion : segment->motions()) {
    auto& list = by_motion_[motion];
    if (std::find(list.begin(), list.end(), segment) == list.end()) list.push_back(segment);
  }
}

bool MotionRegistry::remove(const std::string& segment_name) {
  bool removed = false;
  for (auto it = by_motion_.begin(); it != by_motion_.end();) {
    auto& list = it->second;
    const auto before = list.size();
    std::erase_if(list, [&](const auto& s) { return s->name() == segment_name; });
    removed = removed || list.size() != before;
    it = list.empty() ? by_motion_.erase(it) : std::next(it);
  }
  return removed;
}

std::vector<std::shared_ptr<const ActionSegment>> MotionRegistry::performing(const std::string& motion) const {
  auto it = by_motion_.find(motion);
  if (it == by_motion_.end()) return {};
  return it->second;
}

std::vector<std::string> MotionRegistry::motions() const {
  std::vector<std::string> names;
  for (const auto& [motion, list] : by_motion_) names.push_back(motion);
  return names;
}

std::size_t MotionRegistry::size() const {
  std::size_t n = 0;
  for (const auto& [motion, list] : by_motion_) n += list.size();
  return n;
}

}  // namespace selfsim::segmentable_actions
