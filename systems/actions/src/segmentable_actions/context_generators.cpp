#include "selfsim/segmentable_actions/context_generators.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "selfsim/segmentable_actions/error.hpp"

namespace selfsim::segmentable_actions {

ContextGenerator::~ContextGenerator() = default;

bool ContextGenerator::fill(Context& context, const WorldView& world, Agent agent) const {
  std::optional<FoundContext> found = generate(world, agent);
  if (!found) return false;
  for (auto& [key, value] : found->parameters) context.set_value(key, value);
  return true;
}

namespace {

std::string metres(double d) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g m", d);
  return buffer;
}

// The best object of `object_class` by `cost` (smaller is better; nullopt: not a
// candidate), ties broken by id (visit order is ascending id, and only a strictly
// smaller cost replaces the best).
template <typename Cost>
const WorldObject* best_of_class(const WorldView& world, const std::string& object_class, Cost cost, double& best) {
  const WorldObject* winner = nullptr;
  world.visit([&](const WorldObject& object) {
    if (object.object_class != object_class) return;
    std::optional<double> c = cost(object);
    if (!c) return;
    if (winner == nullptr || *c < best || (*c == best && object.id < winner->id)) {
      winner = &object;
      best = *c;
    }
  });
  return winner;
}

}  // namespace

NearestToHand::NearestToHand(std::string object_class, double radius, std::string key)
    : class_(std::move(object_class)), radius_(radius), key_(std::move(key)) {}

std::string NearestToHand::describe() const { return "nearest " + class_ + " to the hand within " + metres(radius_); }

std::optional<FoundContext> NearestToHand::generate(const WorldView& world, Agent agent) const {
  std::optional<AgentState> state = world.agent(agent);
  if (!state) return std::nullopt;
  double best = 0.0;
  const WorldObject* found = best_of_class(
      world, class_,
      [&](const WorldObject& o) -> std::optional<double> {
        const double d = (o.position - state->hand).norm();
        if (d > radius_) return std::nullopt;
        return d;
      },
      best);
  if (found == nullptr) return std::nullopt;
  return FoundContext{{{key_, Value{ObjectRef{found->id}}}},
                      found->id + " (" + class_ + ") " + metres(best) + " from the " + to_string(agent) + "'s hand",
                      best};
}

PointedAt::PointedAt(std::string object_class, double max_angle, std::string key)
    : class_(std::move(object_class)), max_angle_(max_angle), key_(std::move(key)) {}

std::string PointedAt::describe() const {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", max_angle_);
  return class_ + " pointed at within " + buffer + " rad";
}

std::optional<FoundContext> PointedAt::generate(const WorldView& world, Agent agent) const {
  std::optional<AgentState> state = world.agent(agent);
  if (!state || !state->pointing || state->pointing->norm() == 0.0) return std::nullopt;
  const Eigen::Vector3d direction = state->pointing->normalized();
  double best = 0.0;
  const WorldObject* found = best_of_class(
      world, class_,
      [&](const WorldObject& o) -> std::optional<double> {
        const Eigen::Vector3d to = o.position - state->hand;
        if (to.norm() == 0.0) return 0.0;
        const double angle = std::acos(std::clamp(direction.dot(to.normalized()), -1.0, 1.0));
        if (angle > max_angle_) return std::nullopt;
        return angle;
      },
      best);
  if (found == nullptr) return std::nullopt;
  return FoundContext{{{key_, Value{ObjectRef{found->id}}}},
                      found->id + " (" + class_ + ") pointed at by the " + to_string(agent),
                      best};
}

WithinReach::WithinReach(std::string object_class, std::string key)
    : class_(std::move(object_class)), key_(std::move(key)) {}

std::string WithinReach::describe() const { return class_ + " within reach"; }

std::optional<FoundContext> WithinReach::generate(const WorldView& world, Agent agent) const {
  std::optional<AgentState> state = world.agent(agent);
  if (!state) return std::nullopt;
  double best = 0.0;
  const WorldObject* found = best_of_class(
      world, class_,
      [&](const WorldObject& o) -> std::optional<double> {
        if ((o.position - state->base).norm() > state->reach) return std::nullopt;
        return (o.position - state->hand).norm();
      },
      best);
  if (found == nullptr) return std::nullopt;
  return FoundContext{{{key_, Value{ObjectRef{found->id}}}},
                      found->id + " (" + class_ + ") within the " + to_string(agent) + "'s reach",
                      best};
}

Related::Related(std::shared_ptr<const ContextGenerator> inner, std::string relation, std::string key)
    : inner_(std::move(inner)), relation_(std::move(relation)), key_(std::move(key)) {
  if (!inner_) throw SegmentableActionsError("context generator Related(" + relation_ + ") needs a generator to wrap");
}

std::string Related::describe() const { return "what the " + inner_->describe() + " " + relation_; }

std::optional<FoundContext> Related::generate(const WorldView& world, Agent agent) const {
  std::optional<FoundContext> found = inner_->generate(world, agent);
  if (!found) return std::nullopt;
  for (auto& [key, value] : found->parameters) {
    if (key != key_) continue;
    const ObjectRef* ref = std::get_if<ObjectRef>(&value);
    const WorldObject* object = ref ? world.find(ref->id) : nullptr;
    std::optional<ObjectRef> related = object ? object->relation(relation_) : std::nullopt;
    if (!related) return std::nullopt;
    found->summary = related->id + ", which " + found->summary + " " + relation_;
    value = Value{*related};
    return found;
  }
  return std::nullopt;
}

}  // namespace selfsim::segmentable_actions
