// The run's shared Action System (one per run, a selfsim::Services entry): the
// Repertoire every action library adds to, the Context Tree with the robot's execution
// root ("robot"), and the Executive once a world and a motion port are bound. Other
// components provide those as declared services (world.virtual the WorldView,
// motor.pose_graph the MotionPort); the action library components require them, bind
// them when they start and tick the executive once per scheduler tick, whichever of
// them runs first. Made on first use (Services::get), with no provider component.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "selfsim/context/context_tree.hpp"
#include "selfsim/segmentable_actions/executive.hpp"
#include "selfsim/segmentable_actions/repertoire.hpp"

namespace selfsim::segmentable_actions {

class ActionSystemService {
 public:
  ActionSystemService();
  ActionSystemService(const ActionSystemService&) = delete;
  ActionSystemService& operator=(const ActionSystemService&) = delete;
  ~ActionSystemService();

  [[nodiscard]] Repertoire& repertoire() noexcept { return *repertoire_; }
  [[nodiscard]] const std::shared_ptr<Repertoire>& repertoire_ptr() const noexcept { return repertoire_; }
  [[nodiscard]] ContextTree& contexts() noexcept { return tree_; }
  [[nodiscard]] Context& robot_context() { return *robot_; }

  // Makes the executive on the first call; later calls with the same objects return it,
  // with others throw SegmentableActionsError.
  Executive& bind(std::shared_ptr<const WorldView> world, std::shared_ptr<MotionPort> motions,
                  ExecutiveOptions options = {});
  [[nodiscard]] Executive* executive() noexcept;

  // Ticks the executive for scheduler tick `index`; repeated calls with the same index do
  // nothing. Returns the activations that finished (to the caller that ticked).
  std::vector<ActivationReport> tick(std::uint64_t index);

 private:
  // Declaration order: the executive (and its contexts) end before the robot root and tree.
  ContextTree tree_;
  ContextScope robot_;
  std::shared_ptr<Repertoire> repertoire_;
  std::mutex mutex_;
  std::shared_ptr<const WorldView> world_;
  std::shared_ptr<MotionPort> motions_;
  std::unique_ptr<Executive> executive_;
  bool ticked_ = false;
  std::uint64_t last_index_ = 0;
};

}  // namespace selfsim::segmentable_actions
