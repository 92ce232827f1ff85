#include "selfsim/action_system/action_tuple.hpp"

#include <algorithm>

namespace selfsim::action_system {

namespace {
double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }
}  // namespace

Signal always(double value) {
  return [value](const ActionTick&) { return value; };
}
Signal never() { return always(0.0); }

ActionTuple::ActionTuple(std::string name, Signal trigger, Signal do_until, std::unique_ptr<Action> action)
    : name_(std::move(name)),
      trigger_(std::move(trigger)),
      do_until_(std::move(do_until)),
      action_(std::move(action)) {}

ActionTuple::~ActionTuple() = default;

double ActionTuple::trigger(const ActionTick& tick) const { return trigger_ ? clamp01(trigger_(tick)) : 0.0; }
double ActionTuple::do_until(const ActionTick& tick) const { return do_until_ ? clamp01(do_until_(tick)) : 0.0; }

void ActionTuple::sample(const ActionTick& tick, double smoothing) {
  const double t = trigger(tick);
  const double d = do_until(tick);
  if (sampled_) {
    trigger_trend_ = (1.0 - smoothing) * trigger_trend_ + smoothing * (t - last_trigger_);
    do_until_trend_ = (1.0 - smoothing) * do_until_trend_ + smoothing * (d - last_do_until_);
  }
  sampled_ = true;
  last_trigger_ = t;
  last_do_until_ = d;
}

void ActionTuple::activate(const ActionTick& tick) {
  if (active_) return;
  active_ = true;
  ticks_active_ = 0;
  ++times_activated_;
  if (action_) action_->begin(tick);
}

void ActionTuple::run(const ActionTick& tick) {
  if (!active_) return;
  ++ticks_active_;
  if (action_) action_->update(tick);
}

void ActionTuple::deactivate(const ActionTick& tick) {
  if (!active_) return;
  active_ = false;
  if (action_) action_->end(tick);
}

}  // namespace selfsim::action_system
