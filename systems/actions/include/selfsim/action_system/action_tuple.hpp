// An Action Tuple (thesis 1.4.3): a Trigger that says when it should become active, a
// Do Until that says when it is done, and the Action it runs while active. Trigger and
// Do Until are values in [0, 1] (a boolean is 0 or 1) so that a Probabilistic Action
// Group can weigh them and watch how they change. The tuple also keeps the arbitration
// state its group reads: whether it is active, for how long, and the recent trend of
// both values.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "selfsim/action_system/action.hpp"

namespace selfsim::action_system {

// A Trigger or Do Until: a value in [0, 1] (values outside are clamped).
using Signal = std::function<double(const ActionTick&)>;

[[nodiscard]] Signal always(double value);
[[nodiscard]] Signal never();

class ActionTuple {
 public:
  // A null action does nothing while active; an empty do_until never says done.
  ActionTuple(std::string name, Signal trigger, Signal do_until, std::unique_ptr<Action> action);
  ActionTuple(const ActionTuple&) = delete;
  ActionTuple& operator=(const ActionTuple&) = delete;
  virtual ~ActionTuple();

  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] Action* action() const noexcept { return action_.get(); }

  // The current values, clamped to [0, 1]. Override for tuples that compute them.
  [[nodiscard]] virtual double trigger(const ActionTick& tick) const;
  [[nodiscard]] virtual double do_until(const ActionTick& tick) const;

  // --- Arbitration state, maintained by the group ----------------------------------
  [[nodiscard]] bool active() const noexcept { return active_; }
  [[nodiscard]] std::uint64_t ticks_active() const noexcept { return ticks_active_; }  // this activation
  [[nodiscard]] std::uint64_t times_activated() const noexcept { return times_activated_; }
  [[nodiscard]] double last_trigger() const noexcept { return last_trigger_; }
  [[nodiscard]] double last_do_until() const noexcept { return last_do_until_; }
  // Exponentially smoothed change per tick of each value (positive: rising).
  [[nodiscard]] double trigger_trend() const noexcept { return trigger_trend_; }
  [[nodiscard]] double do_until_trend() const noexcept { return do_until_trend_; }

  // Evaluates trigger and do-until and updates their trends (once per tick).
  void sample(const ActionTick& tick, double smoothing);
  void activate(const ActionTick& tick);
  void run(const ActionTick& tick);
  void deactivate(const ActionTick& tick);

 private:
  std::string name_;
  Signal trigger_;
  Signal do_until_;
  std::unique_ptr<Action> action_;

  bool active_ = false;
  bool sampled_ = false;
  std::uint64_t ticks_active_ = 0;
  std::uint64_t times_activated_ = 0;
  double last_trigger_ = 0.0;
  double last_do_until_ = 0.0;
  double trigger_trend_ = 0.0;
  double do_until_trend_ = 0.0;
};

}  // namespace selfsim::action_system
