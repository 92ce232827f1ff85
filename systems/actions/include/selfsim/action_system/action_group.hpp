// Action Groups (thesis 1.4.3): a group owns Action Tuples and decides, each tick, which
// of them are active and for how long, from their Triggers and Do Untils. The simple
// group activates every tuple whose trigger holds and deactivates each whose do-until
// says done; several may run at once. See ProbabilisticActionGroup for the one-at-a-time
// arbitration, and GroupAction for a tuple that embeds a group (hierarchy).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "selfsim/action_system/action_tuple.hpp"

namespace selfsim::action_system {

class ActionGroup {
 public:
  explicit ActionGroup(std::string name) : name_(std::move(name)) {}
  ActionGroup(const ActionGroup&) = delete;
  ActionGroup& operator=(const ActionGroup&) = delete;
  virtual ~ActionGroup();

  [[nodiscard]] const std::string& name() const noexcept { return name_; }

  // Adds a tuple (the group owns it); returns it for further setup.
  ActionTuple& add(std::unique_ptr<ActionTuple> tuple);
  ActionTuple& add(std::string name, Signal trigger, Signal do_until, std::unique_ptr<Action> action);

  [[nodiscard]] const std::vector<std::unique_ptr<ActionTuple>>& tuples() const noexcept { return tuples_; }
  [[nodiscard]] ActionTuple* find(const std::string& name) const;
  [[nodiscard]] std::vector<std::string> active_names() const;

  // One tick: arbitrate, then run the active tuples.
  virtual void update(const ActionTick& tick) = 0;
  // Deactivates every active tuple (the group's own tuple stopped).
  virtual void stop(const ActionTick& tick);

 protected:
  std::vector<std::unique_ptr<ActionTuple>> tuples_;

 private:
  std::string name_;
};

// Runs every tuple whose trigger reaches the threshold until its do-until does.
class SimpleActionGroup final : public ActionGroup {
 public:
  explicit SimpleActionGroup(std::string name, double threshold = 0.5)
      : ActionGroup(std::move(name)), threshold_(threshold) {}
  void update(const ActionTick& tick) override;

 private:
  double threshold_;
};

// A tuple's action that runs a whole group: hierarchy (thesis 1.4.3, last paragraph).
class GroupAction final : public Action {
 public:
  explicit GroupAction(std::unique_ptr<ActionGroup> group) : group_(std::move(group)) {}
  [[nodiscard]] ActionGroup& group() const noexcept { return *group_; }

  void update(const ActionTick& tick) override { group_->update(tick); }
  void end(const ActionTick& tick) override { group_->stop(tick); }

 private:
  std::unique_ptr<ActionGroup> group_;
};

}  // namespace selfsim::action_system
