#include "selfsim/belief_system/belief_world_view.hpp"

namespace selfsim::belief_system {

namespace sa = segmentable_actions;

BeliefWorldView::BeliefWorldView(sa::AgentState human, sa::AgentState robot) : human_(human), robot_(robot) {}

void BeliefWorldView::update(const BeliefSnapshot& snapshot) {
  objects_.clear();
  human_hand_.reset();
  robot_hand_.reset();
  for (const BeliefState& b : snapshot.beliefs) {
    if (b.object_class == "hand" && !b.agent.empty()) {
      if (b.position) (b.agent == "robot" ? robot_hand_ : human_hand_) = b.position;
      continue;
    }
    sa::WorldObject o;
    o.id = b.id;
    o.object_class = b.object_class;
    if (b.position) o.position = *b.position;
    if (b.lit) o.properties.emplace("lit", Value{*b.lit});
    if (!b.colour_name.empty()) o.properties.emplace("colour", Value{b.colour_name});
    objects_.emplace(o.id, std::move(o));
  }
}

const sa::WorldObject* BeliefWorldView::find(std::string_view id) const {
  auto it = objects_.find(id);
  return it == objects_.end() ? nullptr : &it->second;
}

void BeliefWorldView::visit(const std::function<void(const sa::WorldObject&)>& visit) const {
  for (const auto& [id, o] : objects_) visit(o);
}

std::optional<sa::AgentState> BeliefWorldView::agent(sa::Agent agent) const {
  const auto& hand = agent == sa::Agent::Robot ? robot_hand_ : human_hand_;
  if (!hand) return std::nullopt;
  sa::AgentState state = agent == sa::Agent::Robot ? robot_ : human_;
  state.hand = *hand;
  return state;
}

}  // namespace selfsim::belief_system
