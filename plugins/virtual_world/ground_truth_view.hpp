// GroundTruthView: the virtual world as a segmentable_actions::WorldView, for action
// libraries to evaluate their conditions in when no Belief System stands between them and
// the world (tests, demos of the button task). Each button is one object: id = its id,
// class "lock" if it locks another button and "button" otherwise, position = the centre
// of its cap's top now, properties lit (bool: on), locked (bool), color (string) and,
// for a button with a lock, lock_of (ObjectRef to the lock), for a lock, locks (ObjectRef
// to the button it locks) — the names actions/buttons/buttons_library.cpp reads. Each
// sliding door is one object too: id = its id, class "door", position = the centre of its
// panel's top face now, properties open (bool), locked (bool, false: nothing locks a door)
// and color. Which button locks which comes from the world file (the interface's
// ButtonState does not carry it); the rest from the WorldState. Agents are given by the
// component each step. Objects are kept in ascending id, buttons and doors together.
// It keeps a history (WorldHistory, the last history_s seconds): every update() records
// the world at the tick's time, and at(t) answers with the latest record at or before t.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "selfsim/segmentable_actions/world_view.hpp"
#include "selfsim/world/virtual_world.hpp"
#include "world_file.hpp"

namespace selfsim::world {

class GroundTruthView final : public segmentable_actions::WorldView {
 public:
  // One object per button and per door of `state` (each in ascending id, as WorldState
  // keeps them), with the locks of `file`, whose buttons and doors are the same in the same
  // order (BulletWorld's file()). Throws WorldError when they are not.
  GroundTruthView(const WorldFile& file, const WorldState& state, double history_s = 10.0);

  // Copies the buttons' and doors' state and the agents, and records them in the history at
  // run time `t` (s): the tick's time.
  void update(const WorldState& state, const std::optional<segmentable_actions::AgentState>& robot,
              const std::optional<segmentable_actions::AgentState>& human, double t);

  [[nodiscard]] const segmentable_actions::WorldObject* find(std::string_view id) const override;
  void visit(const std::function<void(const segmentable_actions::WorldObject&)>& visit) const override;
  [[nodiscard]] std::optional<segmentable_actions::AgentState> agent(segmentable_actions::Agent agent) const override;
  // The world as it was at run time t, from the history (a copy of now before any update).
  [[nodiscard]] std::unique_ptr<const segmentable_actions::WorldView> at(double t) const override;
  [[nodiscard]] bool keeps_history() const override { return true; }

 private:
  std::vector<segmentable_actions::WorldObject> objects_;  // ascending id
  // Where each object's state is: the button or door of that index in the WorldState.
  struct Source {
    bool door = false;
    std::size_t index = 0;
  };
  std::vector<Source> sources_;  // parallel to objects_
  std::optional<segmentable_actions::AgentState> robot_;
  std::optional<segmentable_actions::AgentState> human_;
  segmentable_actions::WorldHistory history_;
};

}  // namespace selfsim::world
