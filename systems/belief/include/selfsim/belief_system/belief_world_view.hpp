// BeliefWorldView: the world as the robot believes it (segmentable_actions::WorldView),
// made from a BeliefSnapshot. One WorldObject per belief (id, class, position; properties
// lit (bool) and colour (string) when known); beliefs of class "hand" with an agent are
// not objects but where that agent's hand is. Call update() with each new snapshot;
// pointers from find() stay valid until the next update().
#pragma once

#include <map>
#include <optional>
#include <string>

#include "selfsim/belief_system/belief_system.hpp"
#include "selfsim/segmentable_actions/world_view.hpp"

namespace selfsim::belief_system {

class BeliefWorldView final : public segmentable_actions::WorldView {
 public:
  // `human`, `robot`: where each agent stands and how far it reaches (its hand comes from
  // the beliefs; an agent with no hand belief is not perceived).
  BeliefWorldView(segmentable_actions::AgentState human = {}, segmentable_actions::AgentState robot = {});

  void update(const BeliefSnapshot& snapshot);

  [[nodiscard]] const segmentable_actions::WorldObject* find(std::string_view id) const override;
  void visit(const std::function<void(const segmentable_actions::WorldObject&)>& visit) const override;
  [[nodiscard]] std::optional<segmentable_actions::AgentState> agent(segmentable_actions::Agent agent) const override;

 private:
  segmentable_actions::AgentState human_;
  segmentable_actions::AgentState robot_;
  std::optional<Eigen::Vector3d> human_hand_;
  std::optional<Eigen::Vector3d> robot_hand_;
  std::map<std::string, segmentable_actions::WorldObject, std::less<>> objects_;
};

}  // namespace selfsim::belief_system
