#include "selfsim/segmentable_actions/world_view.hpp"

namespace selfsim::segmentable_actions {

WorldView::~WorldView() = default;

const Value* WorldObject::property(std::string_view name) const {
  auto it = properties.find(name);
  return it == properties.end() ? nullptr : &it->second;
}

bool WorldObject::flag(std::string_view name) const {
  const Value* v = property(name);
  const bool* b = v ? std::get_if<bool>(v) : nullptr;
  return b != nullptr && *b;
}

std::optional<ObjectRef> WorldObject::relation(std::string_view name) const {
  const Value* v = property(name);
  const ObjectRef* ref = v ? std::get_if<ObjectRef>(v) : nullptr;
  if (ref == nullptr) return std::nullopt;
  return *ref;
}

const char* to_string(Agent agent) noexcept { return agent == Agent::Robot ? "robot" : "human"; }

}  // namespace selfsim::segmentable_actions
