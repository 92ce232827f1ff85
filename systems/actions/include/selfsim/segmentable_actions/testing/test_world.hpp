// A small world for tests and examples, standing in for the Belief System (WorldView)
// and the Motor System behind the guard (MotionPort) until they exist. A motion takes
// `motion_ticks` calls of tick() and then applies its effect:
//   push on a button      it turns on (lit), unless it is locked
//   push on a lock        the lock toggles (on), and every button whose lock_of it is
//                         becomes locked or unlocked with it
//   pick_up on a key      the key is held
//   unlock on a door      with parameter key: unlocks it if that key is held and is the
//                         door's key_of; fails otherwise
//   open on a door        it opens; fails if it is locked
//   move_block on a block to a position: moves it there; fails if another block is there
// reject() makes motions fail like a guard rejection. Every request is logged.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "selfsim/segmentable_actions/motion_port.hpp"
#include "selfsim/segmentable_actions/world_view.hpp"

namespace selfsim::segmentable_actions::testing {

class TestWorld final : public WorldView, public MotionPort {
 public:
  struct Options {
    int motion_ticks = 3;           // ticks a motion runs before its effect
    double block_tolerance = 0.05;  // a block this close to a place occupies it
  };
  TestWorld();
  explicit TestWorld(Options options);

  // --- Building the world ---------------------------------------------------------
  WorldObject& add(WorldObject object);  // replaces an object of the same id
  WorldObject& add_button(const std::string& id, const Eigen::Vector3d& position, bool lit = false);
  // A lock for `button` (its property locks = @button; the button's lock_of = @id); on =
  // locked.
  WorldObject& add_lock(const std::string& id, const std::string& button, const Eigen::Vector3d& position,
                        bool on = true);
  WorldObject& add_door(const std::string& id, const std::string& key, const Eigen::Vector3d& position,
                        bool locked = true);
  WorldObject& add_key(const std::string& id, const Eigen::Vector3d& position);
  WorldObject& add_block(const std::string& id, const Eigen::Vector3d& position);
  bool remove(const std::string& id);
  [[nodiscard]] WorldObject& object(const std::string& id);  // throws Error if missing
  void set_agent(Agent agent, AgentState state);
  // The next `times` requests of `motion` (on `target`, or on anything if empty) fail at
  // once with `reason`, like a guard rejection; times < 0: every one.
  void reject(const std::string& motion, const std::string& target, const std::string& reason, int times = -1);
  void clear_rejections();

  // --- Time -----------------------------------------------------------------------------
  void tick();
  [[nodiscard]] std::uint64_t ticks() const noexcept { return ticks_; }

  // --- What happened --------------------------------------------------------------------
  [[nodiscard]] const std::vector<MotionRequest>& requests() const noexcept { return requests_; }
  // Each request as "motion target" ("push red_lock"), in order.
  [[nodiscard]] std::vector<std::string> motion_log() const;
  // Every object's properties and position as text, sorted: for comparing two runs.
  [[nodiscard]] std::string state_text() const;

  // --- WorldView ------------------------------------------------------------------------
  [[nodiscard]] const WorldObject* find(std::string_view id) const override;
  void visit(const std::function<void(const WorldObject&)>& visit) const override;
  [[nodiscard]] std::optional<AgentState> agent(Agent agent) const override;

  // --- MotionPort -----------------------------------------------------------------------
  [[nodiscard]] MotionId request(const MotionRequest& request) override;
  [[nodiscard]] MotionStatus status(MotionId id) const override;
  void cancel(MotionId id) override;

 private:
  struct Motion {
    MotionRequest request;
    MotionStatus status;
    int remaining = 0;
  };
  // The effect of a finished motion; nullopt on success, else the failure reason.
  std::optional<std::string> apply(const MotionRequest& request);

  Options options_;
  std::map<std::string, WorldObject, std::less<>> objects_;
  std::map<Agent, AgentState> agents_;
  struct Rejection {
    std::string motion;
    std::string target;
    std::string reason;
    int times = -1;
  };
  std::vector<Rejection> rejections_;
  std::vector<MotionRequest> requests_;
  std::map<MotionId, Motion> motions_;
  MotionId next_id_ = 1;
  std::uint64_t ticks_ = 0;
};

}  // namespace selfsim::segmentable_actions::testing
