// A Condition (thesis 4.2, 4.5.1): a kind of Action Group that both detects some state
// and knows the Action Segments that bring it about. It can be queried (is_met: the
// evaluator, usually reading beliefs) or activated (the Executive tries its segments one
// by one, checking the evaluator after each, until it is met or the list is exhausted).
// Its parameters come from the Context Tree; `parameters()` names the keys it reads, so
// that messages can say "button_on(blue)" and the executive can recognise the same
// condition with the same parameters (a cycle). A Condition may open a sub-context for its
// children and bind parameters there (child_bindings: door -> its key).
//
// A Condition is immutable once made and is shared by every activation of it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "selfsim/context/context.hpp"
#include "selfsim/segmentable_actions/binding.hpp"
#include "selfsim/segmentable_actions/world_view.hpp"

namespace selfsim::segmentable_actions {

class Condition {
 public:
  struct Spec {
    std::string name;
    std::vector<std::string> parameters;  // context keys it reads, in label order
    std::vector<std::string> segments;    // segments to try first, in order (beside those whose goal it is)
    std::vector<Binding> child_bindings;  // the sub-context opened for each segment it runs
  };

  explicit Condition(Spec spec);
  Condition(const Condition&) = delete;
  Condition& operator=(const Condition&) = delete;
  virtual ~Condition();

  [[nodiscard]] const std::string& name() const noexcept { return spec_.name; }
  [[nodiscard]] const std::vector<std::string>& parameters() const noexcept { return spec_.parameters; }
  [[nodiscard]] const std::vector<std::string>& segments() const noexcept { return spec_.segments; }
  [[nodiscard]] const std::vector<Binding>& child_bindings() const noexcept { return spec_.child_bindings; }

  // The evaluator: is the condition met, for the parameters in `context`?
  [[nodiscard]] virtual bool is_met(const Context& context, const WorldView& world) const = 0;

  // "button_on(blue)": the name and the values of its parameters ("?" for a missing one).
  [[nodiscard]] std::string label(const Context& context) const;

 private:
  Spec spec_;
};

// A Condition whose evaluator is a function.
class PredicateCondition final : public Condition {
 public:
  using Predicate = std::function<bool(const Context&, const WorldView&)>;
  PredicateCondition(Spec spec, Predicate predicate);
  [[nodiscard]] bool is_met(const Context& context, const WorldView& world) const override;

 private:
  Predicate predicate_;
};

}  // namespace selfsim::segmentable_actions
