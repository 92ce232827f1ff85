// The run's shared Action System (one per run, a selfsim::Services entry): the
// Repertoire every action library adds to, the Context Tree with the robot's execution
// root ("robot"), and the Executive once a world and a motion port are bound. Other
// components provide those as declared services (world.virtual the WorldView,
// motor.pose_graph the MotionPort); the action library components require them, bind
// them when they start and tick the executive once per scheduler tick, whichever of
// them runs first. Every consumer sees the finished activations: tick() returns those of
// the tick to each caller with that tick's index, and finished_since() hands out the
// recent ones after a cursor, for a consumer that does not call every tick. Made on first
// use (Services::get), with no provider component.
#pragma once

#include <cstdint>
#include <deque>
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

  // Ticks the executive for scheduler tick `index` on the first call with that index;
  // later calls with the same index do not tick again. Returns the activations that
  // finished on that tick to every caller with that index, so that each consumer (the library components, an inference
  // component that activated a help condition) sees its own reports. `ticked`, when given, says whether this call was
  // the one that ticked: the one caller that should announce them.
  std::vector<ActivationReport> tick(std::uint64_t index, bool* ticked = nullptr);

  // The reports finished after `cursor` (0 at first) and the cursor to pass next time,
  // for a consumer that does not call tick() every tick. Keeps the last kKeptReports;
  // `missed` counts the ones after `cursor` that are no longer kept.
  struct Finished {
    std::vector<ActivationReport> reports;
    std::uint64_t cursor = 0;
    std::uint64_t missed = 0;
  };
  [[nodiscard]] Finished finished_since(std::uint64_t cursor) const;
  static constexpr std::size_t kKeptReports = 256;

 private:
  // Declaration order: the executive (and its contexts) end before the robot root and tree.
  ContextTree tree_;
  ContextScope robot_;
  std::shared_ptr<Repertoire> repertoire_;
  mutable std::mutex mutex_;
  std::shared_ptr<const WorldView> world_;
  std::shared_ptr<MotionPort> motions_;
  std::unique_ptr<Executive> executive_;
  bool ticked_ = false;
  std::uint64_t last_index_ = 0;
  std::vector<ActivationReport> last_finished_;  // of tick last_index_
  std::deque<ActivationReport> kept_;            // the last kKeptReports, oldest first
  std::uint64_t finished_count_ = 0;             // every report finished so far (the cursor)
};

}  // namespace selfsim::segmentable_actions
