#include "selfsim/segmentable_actions/condition_tuple.hpp"

#include <optional>

#include "selfsim/segmentable_actions/error.hpp"

namespace selfsim::segmentable_actions {

namespace {

// The shared state of one condition tuple: its current activation, if any.
struct TupleState {
  Executive& executive;
  std::string condition;
  std::vector<std::pair<std::string, Value>> parameters;
  std::optional<ActivationId> activation;
  ContextScope scope;  // the parameters, in a sub-context of the group's context

  Context& context_of(const action_system::ActionTick& tick) {
    if (tick.context == nullptr) {
      throw SegmentableActionsError("condition tuple '" + condition + "' runs in a group without a context");
    }
    if (!scope.is_active()) {
      scope = tick.context->begin_context(condition);
      for (const auto& [key, value] : parameters) scope->set_value(key, value);
    }
    return *scope;
  }
  bool met(const action_system::ActionTick& tick) { return executive.query(condition, context_of(tick)); }
};

class ActivateCondition final : public action_system::Action {
 public:
  explicit ActivateCondition(std::shared_ptr<TupleState> state) : state_(std::move(state)) {}
  void begin(const action_system::ActionTick& tick) override {
    state_->activation = state_->executive.activate(state_->condition, state_->context_of(tick));
  }
  void update(const action_system::ActionTick& /*tick*/) override {}  // the executive ticks it
  void end(const action_system::ActionTick& /*tick*/) override {
    if (state_->activation && state_->executive.running(*state_->activation)) {
      state_->executive.cancel(*state_->activation);
    }
  }

 private:
  std::shared_ptr<TupleState> state_;
};

}  // namespace

std::unique_ptr<action_system::ActionTuple> make_condition_tuple(
    Executive& executive, std::string condition, std::vector<std::pair<std::string, Value>> parameters) {
  auto state = std::make_shared<TupleState>(TupleState{executive, condition, std::move(parameters), {}, {}});
  action_system::Signal trigger = [state](const action_system::ActionTick& tick) {
    return state->met(tick) ? 0.0 : 1.0;
  };
  action_system::Signal do_until = [state](const action_system::ActionTick& tick) {
    if (state->met(tick)) return 1.0;
    return state->activation && !state->executive.running(*state->activation) ? 1.0 : 0.0;
  };
  return std::make_unique<action_system::ActionTuple>(std::move(condition), std::move(trigger), std::move(do_until),
                                                      std::make_unique<ActivateCondition>(state));
}

}  // namespace selfsim::segmentable_actions
