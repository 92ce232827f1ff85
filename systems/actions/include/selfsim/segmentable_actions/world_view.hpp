// The world as the robot believes it, read-only: what Conditions evaluate and context
// generator modules search. The Belief System implements it (one WorldObject per belief);
// until then testing/test_world.hpp does. Agents (the robot, the human) are given by
// where their hand is, where they point and how far they reach, so that the same module
// can answer from either perspective (thesis 5.1.1).
#pragma once

#include <Eigen/Core>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "selfsim/component/services.hpp"
#include "selfsim/context/value.hpp"

namespace selfsim::segmentable_actions {

// One object the robot believes in. Properties are named values: state flags such as
// lit, locked, open, held, and relations to other objects as ObjectRef values, e.g.
// lock_of = @red_lock (the lock that locks this button), key_of = @key_1 (this door's key).
struct WorldObject {
  std::string id;
  std::string object_class;  // "button", "lock", "door", "key", "block"
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::map<std::string, Value, std::less<>> properties;

  [[nodiscard]] const Value* property(std::string_view name) const;
  // A bool property; false if it is missing or not a bool.
  [[nodiscard]] bool flag(std::string_view name) const;
  // An ObjectRef property (a relation); nullopt if missing or not an object.
  [[nodiscard]] std::optional<ObjectRef> relation(std::string_view name) const;
};

// Whose perspective a question is asked from.
enum class Agent { Robot, Human };
[[nodiscard]] const char* to_string(Agent agent) noexcept;

struct AgentState {
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // where the agent stands (its shoulder, say)
  Eigen::Vector3d hand = Eigen::Vector3d::Zero();  // its (acting) hand
  std::optional<Eigen::Vector3d> pointing;         // direction of pointing from the hand, when pointing
  double reach = 0.6;                              // metres from base
};

class WorldView {
 public:
  WorldView() = default;
  WorldView(const WorldView&) = delete;
  WorldView& operator=(const WorldView&) = delete;
  virtual ~WorldView();

  // The object with this id, or nullptr. Valid until the world next changes.
  [[nodiscard]] virtual const WorldObject* find(std::string_view id) const = 0;
  // Calls `visit` for every object, in ascending id order.
  virtual void visit(const std::function<void(const WorldObject&)>& visit) const = 0;
  // Where an agent is; nullopt when it is not perceived.
  [[nodiscard]] virtual std::optional<AgentState> agent(Agent agent) const = 0;

  // The world as it was believed at run time `t` (s): what a context generator asks when
  // it needs the button's state when the hand arrived, not now. A view that keeps a
  // history answers from it (the latest state at or before t); the default keeps none and
  // answers with a copy of now, and says so in keeps_history().
  [[nodiscard]] virtual std::unique_ptr<const WorldView> at(double t) const;
  [[nodiscard]] virtual bool keeps_history() const { return false; }
};

// A frozen copy of a world: its objects (ascending id) and agents. What at() returns.
class WorldSnapshot final : public WorldView {
 public:
  WorldSnapshot() = default;
  // Copies every object and both agents of `world` now.
  explicit WorldSnapshot(const WorldView& world, double t = 0.0);

  double t = 0.0;                    // run time it shows (s)
  std::vector<WorldObject> objects;  // ascending id
  std::optional<AgentState> robot, human;

  [[nodiscard]] const WorldObject* find(std::string_view id) const override;
  void visit(const std::function<void(const WorldObject&)>& visit) const override;
  [[nodiscard]] std::optional<AgentState> agent(Agent agent) const override;
};

// The recent past of a world, for views that keep history: record() after every update,
// at(t) the latest snapshot at or before t (the oldest kept if t is before it; nullptr if
// nothing was recorded). Keeps the last `span_s` seconds.
class WorldHistory {
 public:
  explicit WorldHistory(double span_s = 10.0) : span_s_(span_s) {}
  void record(const WorldView& now, double t);
  [[nodiscard]] std::unique_ptr<const WorldView> at(double t) const;
  [[nodiscard]] std::size_t size() const noexcept { return kept_.size(); }
  [[nodiscard]] double span_s() const noexcept { return span_s_; }

 private:
  double span_s_;
  std::deque<std::shared_ptr<const WorldSnapshot>> kept_;
};

}  // namespace selfsim::segmentable_actions

// The run's WorldView is an unnamed declared service (Setup::provide / Setup::require).
namespace selfsim {
template <>
struct ServiceProvidedBy<segmentable_actions::WorldView> {
  static constexpr const char* text =
      "belief.system with world_view: true (the world as believed) or world.virtual with world_view: true "
      "(the simulator's ground truth) provides it";
};
}  // namespace selfsim
