#include "selfsim/inference/simulation_context.hpp"

#include "selfsim/segmentable_actions/binding.hpp"

namespace selfsim::inference {

namespace sa = segmentable_actions;

SimulationContext::SimulationContext(ContextTree& tree, const std::string& name, Candidate candidate)
    : root_(tree.begin_root(name)), candidate_(std::move(candidate)) {
  for (const auto& [key, value] : candidate_.context.parameters) root_->set_value(key, value);
}

GoalVerdict SimulationContext::evaluate(const sa::Repertoire& repertoire, const sa::WorldView& world) const {
  GoalVerdict verdict;
  const sa::ActionSegment& segment = *candidate_.segment;
  verdict.goal = segment.goal();
  auto goal = repertoire.condition(segment.goal());
  if (!goal) {
    verdict.label = segment.goal();
    verdict.problem = "no loaded action library defines " + segment.name() + "'s goal '" + segment.goal() + "'";
    return verdict;
  }
  verdict.label = goal->label(*root_);
  verdict.met = goal->is_met(*root_, world);
  for (const sa::Precondition& pre : segment.preconditions()) {
    auto condition = repertoire.condition(pre.condition);
    if (!condition) {
      verdict.problem =
          "no loaded action library defines " + segment.name() + "'s precondition '" + pre.condition + "'";
      continue;
    }
    if (pre.bindings.empty()) {
      if (!condition->is_met(*root_, world)) verdict.unmet.push_back({pre.condition, condition->label(*root_), {}});
      continue;
    }
    sa::BoundValues bound = sa::resolve_bindings(pre.bindings, *root_, world);
    if (bound.error) {
      verdict.problem = pre.condition + " cannot be asked for the person: " + *bound.error;
      continue;
    }
    ContextScope sub = root_->begin_context(pre.condition);
    for (const auto& [key, value] : bound.values) sub->set_value(key, value);
    if (!condition->is_met(*sub, world)) {
      verdict.unmet.push_back({pre.condition, condition->label(*sub), std::move(bound.values)});
    }
  }
  return verdict;
}

std::string describe_parameters(const std::vector<std::pair<std::string, Value>>& parameters) {
  std::string text;
  for (const auto& [key, value] : parameters) {
    if (!text.empty()) text += ", ";
    text += key + "=" + sa::label_value(value);
  }
  return text;
}

}  // namespace selfsim::inference
