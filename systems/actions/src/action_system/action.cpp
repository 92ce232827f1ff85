#include "selfsim/action_system/action.hpp"

namespace selfsim::action_system {

Action::~Action() = default;

void FunctionAction::begin(const ActionTick& tick) {
  if (begin_) begin_(tick);
}
void FunctionAction::update(const ActionTick& tick) {
  if (update_) update_(tick);
}
void FunctionAction::end(const ActionTick& tick) {
  if (end_) end_(tick);
}

}  // namespace selfsim::action_system
