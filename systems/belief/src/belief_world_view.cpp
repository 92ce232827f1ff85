#include "selfsim/belief_system/belief_world_view.hpp"

#include <cmath>

#include "selfsim/util/error.hpp"

namespace selfsim::belief_system {

namespace sa = segmentable_actions;

namespace {
bool is_agent_hand(const BeliefState& b) { return b.object_class == "hand" && !b.agent.empty(); }
}  // namespace

BeliefWorldView::BeliefWorldView(sa::AgentState human, sa::AgentState robot)
    : BeliefWorldView(BeliefWorldViewOptions{human, robot, 10.0, nullptr}) {}

BeliefWorldView::BeliefWorldView(BeliefWorldViewOptions options)
    : options_(std::move(options)), history_(options_.history_s) {
  if (!(options_.history_s >= 0.0) || !std::isfinite(options_.history_s)) {
    throw Error("the belief world view's history_s must be a finite number of seconds, at least 0");
  }
}

void BeliefWorldView::update(const BeliefSnapshot& snapshot, const std::optional<sa::AgentState>& human) {
  objects_.clear();
  human_agent_.reset();
  robot_agent_.reset();
  const TaskKnowledge* task = options_.task.get();
  // The belief that stands for each colour: the most recently updated (the lowest id on a
  // tie: the snapshot is in ascending id order).
  by_colour_.clear();
  if (task != nullptr) {
    for (const BeliefState& b : snapshot.beliefs) {
      if (is_agent_hand(b) || b.colour_name.empty() || task->find(b.colour_name) == nullptr) continue;
      auto [it, fresh] = by_colour_.emplace(b.colour_name, &b);
      if (!fresh && b.updated_t > it->second->updated_t) it->second = &b;
    }
  }
  double human_seen = -1.0, robot_seen = -1.0;
  for (const BeliefState& b : snapshot.beliefs) {
    if (is_agent_hand(b)) {
      // A moving hand leaves beliefs behind until they are culled: the latest seen is the hand.
      if (!b.position) continue;
      const bool robot = b.agent == "robot";
      double& seen = robot ? robot_seen : human_seen;
      if (b.updated_t < seen) continue;
      seen = b.updated_t;
      auto& agent = robot ? robot_agent_ : human_agent_;
      agent = robot ? options_.robot : options_.human;
      agent->hand = *b.position;
      continue;
    }
    sa::WorldObject o;
    o.id = name_of(b);
    o.object_class = b.object_class;
    if (task != nullptr) {
      if (const ObjectKnowledge* k = task->find(b.colour_name)) o.object_class = k->object_class;
    }
    if (b.position) o.position = *b.position;
    if (b.lit) o.properties.emplace("lit", Value{*b.lit});
    if (!b.colour_name.empty()) {
      o.properties.emplace("color", Value{b.colour_name});
      o.properties.emplace("colour", Value{b.colour_name});
    }
    o.properties.emplace("belief", Value{b.id});
    objects_.emplace(o.id, std::move(o));
  }
  if (task != nullptr) relate(snapshot);
  by_colour_.clear();  // its pointers are into `snapshot`
  if (human) human_agent_ = *human;
  history_.record(*this, snapshot.t);
}

std::string BeliefWorldView::name_of(const BeliefState& b) const {
  auto it = by_colour_.find(b.colour_name);
  if (it == by_colour_.end() || it->second != &b) return b.id;
  const ObjectKnowledge* k = options_.task ? options_.task->find(b.colour_name) : nullptr;
  return k != nullptr && !k->name.empty() ? k->name : b.colour_name;
}

void BeliefWorldView::relate(const BeliefSnapshot& snapshot) {
  const TaskKnowledge& task = *options_.task;
  for (const BeliefState& b : snapshot.beliefs) {
    const ObjectKnowledge* k = task.find(b.colour_name);
    if (k == nullptr || is_agent_hand(b)) continue;
    sa::WorldObject& o = objects_.find(name_of(b))->second;
    bool locked = false;
    if (!k->locks.empty()) {
      if (auto it = by_colour_.find(k->locks); it != by_colour_.end()) {
        o.properties.emplace("locks", Value{ObjectRef{name_of(*it->second)}});
      }
    }
    if (!k->locked_by.empty()) {
      if (auto it = by_colour_.find(k->locked_by); it != by_colour_.end()) {
        o.properties.emplace("lock_of", Value{ObjectRef{name_of(*it->second)}});
        locked = it->second->lit.value_or(false);
      }
    }
    o.properties.emplace("locked", Value{locked});
    if (k->slides && b.position)
      o.properties.emplace("open", Value{k->slides->slid(*b.position) >= k->slides->open_after});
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
  return agent == sa::Agent::Robot ? robot_agent_ : human_agent_;
}

std::unique_ptr<const sa::WorldView> BeliefWorldView::at(double t) const {
  if (auto past = history_.at(t)) return past;
  return WorldView::at(t);
}

}  // namespace selfsim::belief_system
