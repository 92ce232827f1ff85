// The simulation context (thesis 5.2.1): a root of the Context Tree apart from the robot's
// own execution context, filled by the inferred segment's context generator with the
// parameters the person is using (the button near their hand written to the key the
// robot's own push_button reads). Queried there, the segment's goal Condition says whether
// the person succeeded, and each precondition whether it held; help activations start from
// it, so the robot acts on the same objects as the person. The root ends with the object.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "selfsim/context/context_tree.hpp"
#include "selfsim/inference/candidates.hpp"

namespace selfsim::inference {

// A precondition of the inferred segment that did not hold for the person.
struct UnmetPrecondition {
  std::string condition;  // "button_unlocked"
  std::string label;      // "button_unlocked(blue)"
  // The values its bindings give (the parameters to activate it with; empty: it reads the
  // simulation context's own keys).
  std::vector<std::pair<std::string, Value>> parameters;
};

// The goal, evaluated for the person.
struct GoalVerdict {
  std::string goal;   // the condition's name
  std::string label;  // "button_on(blue)"
  bool met = false;
  std::vector<UnmetPrecondition> unmet;  // in the segment's order
  std::string problem;                   // why it could not be evaluated ("" when it was)
};

class SimulationContext {
 public:
  // Opens root `name` in `tree` (throws ContextError on a clash) and writes the
  // candidate's parameters into it.
  SimulationContext(ContextTree& tree, const std::string& name, Candidate candidate);
  SimulationContext(const SimulationContext&) = delete;
  SimulationContext& operator=(const SimulationContext&) = delete;

  [[nodiscard]] Context& context() const { return *root_; }
  [[nodiscard]] const Candidate& candidate() const noexcept { return candidate_; }
  [[nodiscard]] const std::string& name() const { return root_->name(); }

  // The segment's goal and preconditions, queried in this context against `world`.
  [[nodiscard]] GoalVerdict evaluate(const segmentable_actions::Repertoire& repertoire,
                                     const segmentable_actions::WorldView& world) const;

 private:
  ContextScope root_;
  Candidate candidate_;
};

// "target=blue" for logs: the parameters as label_value shows them, joined by ", ".
[[nodiscard]] std::string describe_parameters(const std::vector<std::pair<std::string, Value>>& parameters);

}  // namespace selfsim::inference
