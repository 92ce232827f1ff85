// BeliefWorldView: the world as the robot believes it (segmentable_actions::WorldView),
// made from a BeliefSnapshot. One WorldObject per belief: id (the belief's), class,
// position; properties lit (bool) when known, color (string, also as colour) when known
// and belief (the belief's id). Beliefs of class "hand" with an agent are not objects but
// where that agent's hand is (the most recently updated one: a moving hand leaves beliefs
// behind until they are culled). Call update() with each new snapshot; pointers from
// find() stay valid until the next update().
//
// With task knowledge (TaskKnowledge: per colour a class and what it locks) an object
// whose colour is known gets the class the knowledge gives (vision labels every button
// "button") and the task's name for it: the object is shown under the colour's key in the
// task file ("red"), the name the robot was told, which is also how the guard's world
// model and the transcript call it. It gets relations to the objects of the related
// colours, with the property names of the ground-truth view (plugins/virtual_world) that
// actions/buttons reads: a lock gets locks = @NAME (the object it locks), the object it
// locks gets lock_of = @NAME (its lock), and every object the knowledge names gets locked
// (bool): true when its lock is believed lit. When several beliefs have one colour, the
// most recently updated (the lowest id on a tie) takes the name and the relations; the
// others keep their belief ids.
//
// It keeps its own past: each update() records the world it shows at the snapshot's time
// in a WorldHistory (the last history_s seconds), which at(t) answers from.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>

#include "selfsim/belief_system/belief_system.hpp"
#include "selfsim/belief_system/task_knowledge.hpp"
#include "selfsim/segmentable_actions/world_view.hpp"

namespace selfsim::belief_system {

struct BeliefWorldViewOptions {
  // Where each agent stands and how far it reaches; its hand comes from the beliefs (or,
  // for the human, from update()'s `human`). An agent with no hand is not perceived.
  segmentable_actions::AgentState human;
  segmentable_actions::AgentState robot;
  double history_s = 10.0;                    // seconds of the past at() can answer from
  std::shared_ptr<const TaskKnowledge> task;  // nullptr: none (classes as perceived, no relations)
};

class BeliefWorldView final : public segmentable_actions::WorldView {
 public:
  BeliefWorldView(segmentable_actions::AgentState human = {}, segmentable_actions::AgentState robot = {});
  explicit BeliefWorldView(BeliefWorldViewOptions options);

  // The world of `snapshot`, recorded in the history at snapshot.t. `human`: the human
  // agent as perceived by other means (the person's mapped effectors); when given it is
  // the human agent and human hand beliefs are not used for it.
  void update(const BeliefSnapshot& snapshot, const std::optional<segmentable_actions::AgentState>& human = {});

  [[nodiscard]] const segmentable_actions::WorldObject* find(std::string_view id) const override;
  void visit(const std::function<void(const segmentable_actions::WorldObject&)>& visit) const override;
  [[nodiscard]] std::optional<segmentable_actions::AgentState> agent(segmentable_actions::Agent agent) const override;

  // The world as it was shown at run time t: the latest update at or before t (the oldest
  // kept if t is before it; a copy of now before the first update).
  [[nodiscard]] std::unique_ptr<const segmentable_actions::WorldView> at(double t) const override;
  [[nodiscard]] bool keeps_history() const override { return true; }

  [[nodiscard]] const segmentable_actions::WorldHistory& history() const noexcept { return history_; }
  [[nodiscard]] const BeliefWorldViewOptions& options() const noexcept { return options_; }

 private:
  void relate(const BeliefSnapshot& snapshot);
  // The object's id: the task's name for the belief standing for its colour, else the belief's id.
  [[nodiscard]] std::string name_of(const BeliefState& belief) const;

  BeliefWorldViewOptions options_;
  std::optional<segmentable_actions::AgentState> human_agent_;
  std::optional<segmentable_actions::AgentState> robot_agent_;
  std::map<std::string, segmentable_actions::WorldObject, std::less<>> objects_;
  std::map<std::string, const BeliefState*, std::less<>> by_colour_;  // scratch of update()
  segmentable_actions::WorldHistory history_;
};

}  // namespace selfsim::belief_system
