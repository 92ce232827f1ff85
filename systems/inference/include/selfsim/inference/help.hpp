// Help on the person's failure (thesis 5.2.2), decided from the goal's verdict in the
// simulation context:
//   acknowledge            the goal is met: the robot nods
//   ignore                 a recognised motion no action fits (decided before any goal)
//   redo                   the goal failed and every precondition held: the robot makes the
//                          goal met itself, on the person's objects
//   achieve_preconditions  the goal failed with preconditions unmet: the robot makes only
//                          those hold (starting from the simulation context), then holds
//                          off so the person can finish
//   point                  what the robot would act on is beyond its reach: it points at it
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "selfsim/inference/simulation_context.hpp"

namespace selfsim::inference {

enum class HelpStrategy { Acknowledge, Ignore, Redo, AchievePreconditions, Point };
[[nodiscard]] const char* to_string(HelpStrategy strategy) noexcept;

// A Condition the robot activates to help, with the parameters of its activation.
struct HelpActivation {
  std::string condition;
  std::string label;
  std::vector<std::pair<std::string, Value>> parameters;
};

struct HelpDecision {
  HelpStrategy strategy = HelpStrategy::Ignore;
  std::string reason;                       // a sentence for the transcript
  std::vector<HelpActivation> activations;  // redo: the goal; achieve_preconditions: the unmet ones
  std::optional<ObjectRef> object;          // the object that matters (acted on, or pointed at)
};

// Where the robot can act: objects farther than `reach` from `base` are out of reach.
struct RobotReach {
  Eigen::Vector3d base = Eigen::Vector3d(0.0, 0.0, 0.0);
  double reach = 0.75;
};

// The help for a goal evaluated in `simulation`. The object a help acts on is the first
// object its activation's condition binds for its children (button_unlocked(blue) acts on
// lock_of(blue)), else the first object among its parameters, else the person's target.
[[nodiscard]] HelpDecision decide_help(const GoalVerdict& verdict, const SimulationContext& simulation,
                                       const segmentable_actions::Repertoire& repertoire,
                                       const segmentable_actions::WorldView& world, const RobotReach& robot);

}  // namespace selfsim::inference
