// An Action Segment (thesis 4.3, 4.5.2): a kind of Action Tuple that wraps one action,
// usually a single motion with parameters. Instead of a Trigger it has Cannot Finish:
// a segment that cannot finish never starts, and one that becomes unable to finish while
// running ends in failure. Its Do Until is its own: the wrapped action says when it is
// done. Before the action runs, its preconditions are made to hold (each unmet one is
// activated; any failure ends the segment in failure without running the action). The
// Executive relays success or failure to the Condition that ran it.
//
// A segment is immutable and shared by every run; per-run state lives in a SegmentRun.
// A segment names its goal Condition; a Condition also tries every segment whose goal
// it is. Segments that perform motions list them, and the Repertoire registers them in
// the motion registry (thesis 5.1). The context generator module answers, from an
// agent's perspective, whether this segment's context is present and with which
// parameters (thesis 5.1.1); inference uses it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "selfsim/context/context.hpp"
#include "selfsim/segmentable_actions/binding.hpp"
#include "selfsim/segmentable_actions/context_generators.hpp"
#include "selfsim/segmentable_actions/motion_port.hpp"
#include "selfsim/segmentable_actions/world_view.hpp"

namespace selfsim::segmentable_actions {

// A precondition of a segment: a Condition by name, optionally evaluated and activated in
// a sub-context with these bindings ("holding_key with target := key_of(target)").
struct Precondition {
  std::string condition;
  std::vector<Binding> bindings;

  Precondition(std::string condition_name, std::vector<Binding> with = {})  // NOLINT: implicit from a name
      : condition(std::move(condition_name)), bindings(std::move(with)) {}
  Precondition(const char* condition_name) : condition(condition_name) {}  // NOLINT
};

// What the wrapped action sees each tick.
struct SegmentEnv {
  Context& context;
  const WorldView& world;
  MotionPort& motions;
  std::uint64_t tick;
  const std::string& segment;  // the segment's name (for MotionRequest::requester)
};

// The state of one run of a wrapped action.
struct RunStatus {
  enum class State { Running, Done, CannotFinish };
  State state = State::Running;
  std::string reason;  // CannotFinish: why

  [[nodiscard]] static RunStatus running() { return {}; }
  [[nodiscard]] static RunStatus done() { return {State::Done, {}}; }
  [[nodiscard]] static RunStatus cannot_finish(std::string why) { return {State::CannotFinish, std::move(why)}; }
};

// One run of a segment's wrapped action, made when the segment starts.
class SegmentRun {
 public:
  SegmentRun() = default;
  SegmentRun(const SegmentRun&) = delete;
  SegmentRun& operator=(const SegmentRun&) = delete;
  virtual ~SegmentRun();

  // Called once when the action starts (its preconditions hold); may already finish.
  [[nodiscard]] virtual RunStatus start(SegmentEnv& env) = 0;
  // Called each following tick until it is no longer Running.
  [[nodiscard]] virtual RunStatus update(SegmentEnv& env) = 0;
  // The run is abandoned (its activation was cancelled or failed elsewhere).
  virtual void abort(SegmentEnv& /*env*/) {}
};

class ActionSegment {
 public:
  struct Spec {
    std::string name;
    std::string goal;                                           // the Condition this segment is expected to make true
    std::vector<Precondition> preconditions;                    // made to hold, in order, before the action
    std::vector<std::string> motions;                           // motions it performs (the motion registry)
    std::shared_ptr<const ContextGenerator> context_generator;  // may be null
  };

  explicit ActionSegment(Spec spec);
  ActionSegment(const ActionSegment&) = delete;
  ActionSegment& operator=(const ActionSegment&) = delete;
  virtual ~ActionSegment();

  [[nodiscard]] const std::string& name() const noexcept { return spec_.name; }
  [[nodiscard]] const std::string& goal() const noexcept { return spec_.goal; }
  [[nodiscard]] const std::vector<Precondition>& preconditions() const noexcept { return spec_.preconditions; }
  [[nodiscard]] const std::vector<std::string>& motions() const noexcept { return spec_.motions; }
  [[nodiscard]] const std::shared_ptr<const ContextGenerator>& context_generator() const noexcept {
    return spec_.context_generator;
  }

  // Cannot Finish: why this segment cannot finish in this context, or nullopt. Asked
  // before it starts (after its preconditions hold) and every tick while it runs.
  [[nodiscard]] virtual std::optional<std::string> cannot_finish(const Context& context, const WorldView& world) const;

  // A nested compound action (thesis 7.1.1): if set, the wrapped action of this segment is
  // the activation of that Condition, with its whole hierarchy, and make_run() is unused.
  [[nodiscard]] virtual const Precondition* compound() const noexcept { return nullptr; }

  // A fresh run of the wrapped action.
  [[nodiscard]] virtual std::unique_ptr<SegmentRun> make_run() const = 0;

 private:
  Spec spec_;
};

// The usual wrapped action: one motion. The target object is read from `target_key`
// (empty: no target), a position from `position_key` (empty: none), and each entry of
// `parameter_keys` copies a context key into the request's parameters. Cannot Finish if
// a key is missing, the target is not in the world, or (when set) is not of
// `target_class`; while running, if the motion fails ("motion push on red_lock failed:
// guard rejected: ...") or takes longer than `timeout_ticks`.
struct MotionSpec {
  std::string motion;
  std::string target_key = "target";
  std::string target_class;  // empty: any
  std::string position_key;
  std::vector<std::pair<std::string, std::string>> parameter_keys;  // {request parameter, context key}
  std::uint64_t timeout_ticks = 10000;
};

class MotionSegment : public ActionSegment {
 public:
  // spec.motions is filled from `motion` when empty.
  MotionSegment(Spec spec, MotionSpec motion);

  [[nodiscard]] const MotionSpec& motion_spec() const noexcept { return motion_; }
  [[nodiscard]] std::optional<std::string> cannot_finish(const Context& context, const WorldView& world) const override;
  [[nodiscard]] std::unique_ptr<SegmentRun> make_run() const override;

  // The request this segment makes in `context` (throws ContextError if a key is missing).
  [[nodiscard]] MotionRequest make_request(const Context& context) const;

 private:
  MotionSpec motion_;
};

// A segment whose wrapped action is a whole compound action: the activation of another
// Condition (with optional bindings), so compound actions nest inside compound actions.
class CompoundSegment final : public ActionSegment {
 public:
  CompoundSegment(Spec spec, Precondition inner);
  [[nodiscard]] const Precondition* compound() const noexcept override { return &inner_; }
  [[nodiscard]] std::unique_ptr<SegmentRun> make_run() const override;

 private:
  Precondition inner_;
};

}  // namespace selfsim::segmentable_actions
