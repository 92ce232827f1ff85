// The Action System of c5m (thesis 1.4.3): what an Action Tuple does while it is active.
// An Action is told when its tuple becomes active (begin), is run once per tick while
// active (update), and is told when its tuple stops (end). The simplest actions request a
// motion; a GroupAction runs a whole Action Group, which is how hierarchies are built.
#pragma once

#include <cstdint>
#include <functional>
#include <utility>

namespace selfsim {
class Context;
}

namespace selfsim::action_system {

// What an action, trigger or do-until sees on one tick.
struct ActionTick {
  std::uint64_t index = 0;     // the scheduler's tick number
  double dt = 0.0;             // seconds per tick
  Context* context = nullptr;  // the Context Tree node the group runs in (may be null)
};

class Action {
 public:
  Action() = default;
  Action(const Action&) = delete;
  Action& operator=(const Action&) = delete;
  virtual ~Action();

  virtual void begin(const ActionTick& /*tick*/) {}
  virtual void update(const ActionTick& tick) = 0;
  virtual void end(const ActionTick& /*tick*/) {}
};

// An action given as functions (any of them may be empty).
class FunctionAction final : public Action {
 public:
  using Step = std::function<void(const ActionTick&)>;
  explicit FunctionAction(Step update, Step begin = {}, Step end = {})
      : update_(std::move(update)), begin_(std::move(begin)), end_(std::move(end)) {}

  void begin(const ActionTick& tick) override;
  void update(const ActionTick& tick) override;
  void end(const ActionTick& tick) override;

 private:
  Step update_;
  Step begin_;
  Step end_;
};

}  // namespace selfsim::action_system
