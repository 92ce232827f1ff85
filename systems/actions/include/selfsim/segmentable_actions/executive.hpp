// The Executive: runs activations of Conditions over many ticks (motions take time).
// Activating a Condition makes it met (thesis 4.4): flow of control moves down the
// hierarchy (a Condition runs one of its Action Segments; the segment first activates its
// unmet preconditions, each running its own segments) until a segment can run its
// wrapped action, and back up as goals are reached. Within one tick, planning proceeds
// until a motion is requested and waits for it; nothing blocks.
//
// Parameters flow through the Context Tree: an activation runs in its own sub-context of
// the context it was given, a Condition with child bindings opens a sub-context for each
// segment it runs, and a precondition with bindings is evaluated and activated in its own
// sub-context. Every sub-context ends when its part of the hierarchy finishes, so a
// child's values never reach its parent or a sibling.
//
// Failures name the chain: "activation of button_on(blue) failed: push_button:
// precondition button_unlocked(blue) could not be met: unlock_button: motion push on
// red_lock failed: guard rejected: ...". A Condition that requires itself with the same
// parameters is a cycle and fails the whole activation at once: "cycle in preconditions:
// button_on(blue) <- push_button <- button_unlocked(blue) <- ... <- button_on(blue)".
//
// Deterministic: it counts ticks, never reads a clock, and draws no random numbers.
// Used from one thread (the tick thread).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "selfsim/context/context.hpp"
#include "selfsim/segmentable_actions/motion_port.hpp"
#include "selfsim/segmentable_actions/repertoire.hpp"
#include "selfsim/segmentable_actions/world_view.hpp"

namespace selfsim::segmentable_actions {

using ActivationId = std::uint64_t;

enum class ActivationState { Running, Succeeded, Failed };
[[nodiscard]] const char* to_string(ActivationState state) noexcept;

enum class FailureKind {
  None,
  Unachievable,  // every way was tried and failed
  Cycle,         // a condition required itself with the same parameters
  Error,         // an exception from a condition or segment, a context that ended, too deep
};
[[nodiscard]] const char* to_string(FailureKind kind) noexcept;

struct ActivationReport {
  ActivationId id = 0;
  std::string label;  // "button_on(blue)"
  ActivationState state = ActivationState::Running;
  FailureKind failure = FailureKind::None;
  std::string message;             // "button_on(blue) achieved" / "activation of ... failed: ..."
  std::vector<std::string> trace;  // what happened, in order (when tracing is on)
  std::uint64_t started_tick = 0;
  std::uint64_t finished_tick = 0;
  std::uint64_t motions_requested = 0;
};

struct ExecutiveOptions {
  bool trace = true;                // keep ActivationReport::trace
  std::size_t max_depth = 4096;     // conditions and segments on one path
  int precondition_passes = 3;      // re-tries when achieving one precondition undid another
  std::size_t kept_reports = 1000;  // reports of finished activations kept (oldest dropped)
};

class Executive {
 public:
  Executive(std::shared_ptr<const Repertoire> repertoire, std::shared_ptr<const WorldView> world,
            std::shared_ptr<MotionPort> motions, ExecutiveOptions options = {});
  Executive(const Executive&) = delete;
  Executive& operator=(const Executive&) = delete;
  ~Executive();

  // Query: is the Condition met for the parameters in `context`? Throws
  // SegmentableActionsError for an unknown condition.
  [[nodiscard]] bool query(const std::string& condition, const Context& context) const;

  // Starts making `condition` met. The activation runs in a new sub-context of `parent`
  // holding `parameters`; `parent` must stay open while it runs (if it ends, the
  // activation fails). Nothing happens until the next tick(). Throws
  // SegmentableActionsError for an unknown condition.
  [[nodiscard]] ActivationId activate(const std::string& condition, Context& parent,
                                      std::vector<std::pair<std::string, Value>> parameters = {});

  // One tick: advances every running activation as far as it can go without waiting.
  void tick();
  [[nodiscard]] std::uint64_t ticks() const noexcept;

  // Abandons an activation: its motion is cancelled, its contexts end, it reads as Failed.
  void cancel(ActivationId id);

  [[nodiscard]] const ActivationReport& report(ActivationId id) const;  // throws for an unknown id
  [[nodiscard]] bool running(ActivationId id) const;
  [[nodiscard]] std::size_t running_count() const;
  // Reports of the activations that finished since the last call, in finishing order.
  [[nodiscard]] std::vector<ActivationReport> take_finished();

  // For tests and tools: ticks (calling `between` after each tick, e.g. to advance a test
  // world) until the activation finishes or `max_ticks` have passed.
  const ActivationReport& run_until_done(ActivationId id, std::uint64_t max_ticks,
                                         const std::function<void()>& between = {});

  [[nodiscard]] const Repertoire& repertoire() const noexcept;
  [[nodiscard]] const WorldView& world() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace selfsim::segmentable_actions
