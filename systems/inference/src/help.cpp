#include "selfsim/inference/help.hpp"

#include <cstdio>

#include "selfsim/segmentable_actions/binding.hpp"

namespace selfsim::inference {

namespace sa = segmentable_actions;

const char* to_string(HelpStrategy strategy) noexcept {
  switch (strategy) {
    case HelpStrategy::Acknowledge:
      return "acknowledge";
    case HelpStrategy::Ignore:
      return "ignore";
    case HelpStrategy::Redo:
      return "redo";
    case HelpStrategy::AchievePreconditions:
      return "achieve_preconditions";
    case HelpStrategy::Point:
      return "point";
  }
  return "?";
}

namespace {

std::optional<ObjectRef> first_object(const std::vector<std::pair<std::string, Value>>& values) {
  for (const auto& [key, value] : values) {
    if (const auto* ref = std::get_if<ObjectRef>(&value)) return *ref;
  }
  return std::nullopt;
}

// The object an activation of `activation` from `simulation` acts on.
std::optional<ObjectRef> acted_on(const HelpActivation& activation, const SimulationContext& simulation,
                                  const sa::Repertoire& repertoire, const sa::WorldView& world) {
  ContextScope sub = simulation.context().begin_context("reach_" + activation.condition);
  for (const auto& [key, value] : activation.parameters) sub->set_value(key, value);
  if (auto condition = repertoire.condition(activation.condition); condition && !condition->child_bindings().empty()) {
    sa::BoundValues bound = sa::resolve_bindings(condition->child_bindings(), *sub, world);
    if (!bound.error) {
      // The child's own target first: button_unlocked binds button := target, target := lock_of(target).
      for (const auto& [key, value] : bound.values) {
        if (key == "target") {
          if (const auto* ref = std::get_if<ObjectRef>(&value)) return *ref;
        }
      }
      if (auto ref = first_object(bound.values)) return ref;
    }
  }
  if (auto ref = first_object(activation.parameters)) return ref;
  if (auto target = sub->try_get<ObjectRef>("target")) return target;
  return first_object(simulation.candidate().context.parameters);
}

std::string metres(double d) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f m", d);
  return buffer;
}

}  // namespace

HelpDecision decide_help(const GoalVerdict& verdict, const SimulationContext& simulation,
                         const sa::Repertoire& repertoire, const sa::WorldView& world, const RobotReach& robot) {
  HelpDecision decision;
  const std::string& segment = simulation.candidate().segment->name();
  if (verdict.met) {
    decision.strategy = HelpStrategy::Acknowledge;
    decision.reason = "the person's " + segment + " achieved " + verdict.label;
    decision.object = first_object(simulation.candidate().context.parameters);
    return decision;
  }
  if (!verdict.problem.empty() && verdict.unmet.empty()) {
    decision.strategy = HelpStrategy::Ignore;
    decision.reason = "the goal could not be judged: " + verdict.problem;
    return decision;
  }
  if (verdict.unmet.empty()) {
    decision.strategy = HelpStrategy::Redo;
    decision.reason = "the person's " + segment + " did not achieve " + verdict.label +
                      " although its preconditions held, so the robot does it for them";
    decision.activations.push_back({verdict.goal, verdict.label, {}});
  } else {
    decision.strategy = HelpStrategy::AchievePreconditions;
    std::string labels;
    for (const auto& u : verdict.unmet) {
      labels += (labels.empty() ? "" : ", ") + u.label;
      decision.activations.push_back({u.condition, u.label, u.parameters});
    }
    decision.reason = verdict.label + " failed because " + labels +
                      " did not hold; the robot makes it hold and leaves the rest to the person";
  }
  // What the robot would act on first decides whether it can help with its hands.
  decision.object = acted_on(decision.activations.front(), simulation, repertoire, world);
  if (decision.object) {
    const sa::WorldObject* object = world.find(decision.object->id);
    if (object != nullptr) {
      const double distance = (object->position - robot.base).norm();
      if (distance > robot.reach) {
        decision.reason += "; but " + object->id + " is " + metres(distance) + " from the robot, beyond its reach of " +
                           metres(robot.reach) + ", so it points at it";
        decision.strategy = HelpStrategy::Point;
        decision.activations.clear();
      }
    }
  }
  return decision;
}

}  // namespace selfsim::inference
