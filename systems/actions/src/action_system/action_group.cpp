#include "selfsim/action_system/action_group.hpp"

#include "selfsim/util/error.hpp"

namespace selfsim::action_system {

ActionGroup::~ActionGroup() = default;

ActionTuple& ActionGroup::add(std::unique_ptr<ActionTuple> tuple) {
  if (!tuple) throw Error("action group '" + name_ + "': cannot add a null action tuple");
  if (find(tuple->name())) {
    throw Error("action group '" + name_ + "' already has an action tuple named '" + tuple->name() + "'");
  }
  tuples_.push_back(std::move(tuple));
  return *tuples_.back();
}

ActionTuple& ActionGroup::add(std::string name, Signal trigger, Signal do_until, std::unique_ptr<Action> action) {
  return add(
      std::make_unique<ActionTuple>(std::move(name), std::move(trigger), std::move(do_until), std::move(action)));
}

ActionTuple* ActionGroup::find(const std::string& name) const {
  for (const auto& t : tuples_) {
    if (t->name() == name) return t.get();
  }
  return nullptr;
}

std::vector<std::string> ActionGroup::active_names() const {
  std::vector<std::string> names;
  for (const auto& t : tuples_) {
    if (t->active()) names.push_back(t->name());
  }
  return names;
}

void ActionGroup::stop(const ActionTick& tick) {
  for (const auto& t : tuples_) t->deactivate(tick);
}

void SimpleActionGroup::update(const ActionTick& tick) {
  for (const auto& t : tuples_) {
    t->sample(tick, 1.0);
    if (t->active() && t->last_do_until() >= threshold_) {
      t->deactivate(tick);
    } else if (!t->active() && t->last_trigger() >= threshold_ && t->last_do_until() < threshold_) {
      t->activate(tick);
    }
  }
  for (const auto& t : tuples_) t->run(tick);
}

}  // namespace selfsim::action_system
