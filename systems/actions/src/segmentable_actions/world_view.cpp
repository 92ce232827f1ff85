#include "selfsim/segmentable_actions/world_view.hpp"

#include <algorithm>

namespace selfsim::segmentable_actions {

WorldView::~WorldView() = default;

std::unique_ptr<const WorldView> WorldView::at(double t) const { return std::make_unique<WorldSnapshot>(*this, t); }

WorldSnapshot::WorldSnapshot(const WorldView& world, double time)
    : t(time), robot(world.agent(Agent::Robot)), human(world.agent(Agent::Human)) {
  world.visit([&](const WorldObject& o) { objects.push_back(o); });
}

const WorldObject* WorldSnapshot::find(std::string_view id) const {
  auto it = std::lower_bound(objects.begin(), objects.end(), id,
                             [](const WorldObject& o, std::string_view key) { return o.id < key; });
  return it != objects.end() && it->id == id ? &*it : nullptr;
}

void WorldSnapshot::visit(const std::function<void(const WorldObject&)>& visit) const {
  for (const auto& o : objects) visit(o);
}

std::optional<AgentState> WorldSnapshot::agent(Agent agent) const { return agent == Agent::Robot ? robot : human; }

namespace {
// A shared snapshot seen through a WorldView of its own (at() hands out unique views).
class SharedSnapshotView final : public WorldView {
 public:
  explicit SharedSnapshotView(std::shared_ptr<const WorldSnapshot> s) : s_(std::move(s)) {}
  [[nodiscard]] const WorldObject* find(std::string_view id) const override { return s_->find(id); }
  void visit(const std::function<void(const WorldObject&)>& visit) const override { s_->visit(visit); }
  [[nodiscard]] std::optional<AgentState> agent(Agent agent) const override { return s_->agent(agent); }

 private:
  std::shared_ptr<const WorldSnapshot> s_;
};
}  // namespace

void WorldHistory::record(const WorldView& now, double t) {
  kept_.push_back(std::make_shared<WorldSnapshot>(now, t));
  while (kept_.size() > 1 && kept_.front()->t < t - span_s_) kept_.pop_front();
}

std::unique_ptr<const WorldView> WorldHistory::at(double t) const {
  if (kept_.empty()) return nullptr;
  auto it = std::upper_bound(kept_.begin(), kept_.end(), t,
                             [](double time, const std::shared_ptr<const WorldSnapshot>& s) { return time < s->t; });
  if (it == kept_.begin()) return std::make_unique<SharedSnapshotView>(kept_.front());
  return std::make_unique<SharedSnapshotView>(*std::prev(it));
}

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
