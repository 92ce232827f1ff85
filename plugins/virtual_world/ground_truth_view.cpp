#include "ground_truth_view.hpp"

#include <algorithm>
#include <string>
#include <utility>

namespace selfsim::world {

namespace sa = segmentable_actions;

GroundTruthView::GroundTruthView(const WorldFile& file, const WorldState& state, double history_s)
    : history_(history_s) {
  if (file.buttons.size() != state.buttons.size() || file.doors.size() != state.doors.size()) {
    throw WorldError("the ground-truth world view of '" + file.path + "' was given " +
                     std::to_string(state.buttons.size()) + " buttons' and " + std::to_string(state.doors.size()) +
                     " doors' state for the world file's " + std::to_string(file.buttons.size()) + " and " +
                     std::to_string(file.doors.size()) + "; make it from the world that loaded that file");
  }
  std::vector<std::pair<sa::WorldObject, Source>> made;
  for (std::size_t i = 0; i < state.buttons.size(); ++i) {
    const ButtonState& b = state.buttons[i];
    const ButtonSpec& spec = file.buttons[i];
    if (spec.id != b.id) {
      throw WorldError("the ground-truth world view of '" + file.path + "' was given button '" + b.id +
                       "' where the world file has '" + spec.id + "'; make it from the world that loaded that file");
    }
    sa::WorldObject o;
    o.id = b.id;
    o.object_class = spec.locks.empty() ? "button" : "lock";
    o.position = b.top - Eigen::Vector3d(0, 0, b.depth);
    o.properties.emplace("lit", Value{b.on});
    o.properties.emplace("locked", Value{b.locked});
    o.properties.emplace("color", Value{b.color});
    if (!spec.locked_by.empty()) o.properties.emplace("lock_of", Value{ObjectRef{spec.locked_by}});
    if (!spec.locks.empty()) o.properties.emplace("locks", Value{ObjectRef{spec.locks}});
    made.emplace_back(std::move(o), Source{false, i});
  }
  for (std::size_t i = 0; i < state.doors.size(); ++i) {
    const DoorState& d = state.doors[i];
    if (file.doors[i].id != d.id) {
      throw WorldError("the ground-truth world view of '" + file.path + "' was given door '" + d.id +
                       "' where the world file has '" + file.doors[i].id +
                       "'; make it from the world that loaded that file");
    }
    sa::WorldObject o;
    o.id = d.id;
    o.object_class = "door";
    o.position = d.top();
    o.properties.emplace("open", Value{d.open});
    o.properties.emplace("locked", Value{false});
    o.properties.emplace("color", Value{d.color});
    made.emplace_back(std::move(o), Source{true, i});
  }
  // Ids are unique across buttons and doors (the world file checks it).
  std::sort(made.begin(), made.end(), [](const auto& a, const auto& b) { return a.first.id < b.first.id; });
  for (auto& [object, source] : made) {
    objects_.push_back(std::move(object));
    sources_.push_back(source);
  }
}

void GroundTruthView::update(const WorldState& state, const std::optional<sa::AgentState>& robot,
                             const std::optional<sa::AgentState>& human, double t) {
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    sa::WorldObject& o = objects_[i];
    const Source& source = sources_[i];
    if (source.door) {
      if (source.index >= state.doors.size()) continue;
      const DoorState& d = state.doors[source.index];
      o.position = d.top();
      o.properties.find("open")->second = d.open;
    } else {
      if (source.index >= state.buttons.size()) continue;
      const ButtonState& b = state.buttons[source.index];
      o.position = b.top - Eigen::Vector3d(0, 0, b.depth);
      o.properties.find("lit")->second = b.on;
      o.properties.find("locked")->second = b.locked;
    }
  }
  robot_ = robot;
  human_ = human;
  history_.record(*this, t);
}

std::unique_ptr<const sa::WorldView> GroundTruthView::at(double t) const {
  if (history_.size() == 0) return WorldView::at(t);
  return history_.at(t);
}

const sa::WorldObject* GroundTruthView::find(std::string_view id) const {
  auto it = std::lower_bound(objects_.begin(), objects_.end(), id,
                             [](const sa::WorldObject& o, std::string_view key) { return o.id < key; });
  return it != objects_.end() && it->id == id ? &*it : nullptr;
}

void GroundTruthView::visit(const std::function<void(const sa::WorldObject&)>& visit) const {
  for (const auto& o : objects_) visit(o);
}

std::optional<sa::AgentState> GroundTruthView::agent(sa::Agent agent) const {
  return agent == sa::Agent::Robot ? robot_ : human_;
}

}  // namespace selfsim::world
