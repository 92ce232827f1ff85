#include "selfsim/segmentable_actions/condition.hpp"

#include "selfsim/segmentable_actions/error.hpp"

namespace selfsim::segmentable_actions {

Condition::Condition(Spec spec) : spec_(std::move(spec)) {
  if (spec_.name.empty()) throw SegmentableActionsError("a condition needs a name");
}

Condition::~Condition() = default;

std::string Condition::label(const Context& context) const {
  std::string text = spec_.name + "(";
  bool first = true;
  for (const std::string& key : spec_.parameters) {
    if (!first) text += ", ";
    first = false;
    std::optional<Value> v = context.is_active() ? context.find(key) : std::nullopt;
    text += v ? label_value(*v) : "?";
  }
  return text + ")";
}

PredicateCondition::PredicateCondition(Spec spec, Predicate predicate)
    : Condition(std::move(spec)), predicate_(std::move(predicate)) {
  if (!predicate_) throw SegmentableActionsError("condition '" + name() + "' has no evaluator");
}

bool PredicateCondition::is_met(const Context& context, const WorldView& world) const {
  return predicate_(context, world);
}

}  // namespace selfsim::segmentable_actions
