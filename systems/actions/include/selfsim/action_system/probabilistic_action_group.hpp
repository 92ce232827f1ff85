// The Probabilistic Action Group (thesis 1.4.3): exactly one tuple runs at a time, and the
// group arbitrates between its tuples "by taking into account how long each has run, and
// how various Trigger and Do Until values have changed recently". A tuple's score is
//
//   trigger + trend_gain * (trigger trend - do-until trend)
//     + (for the running tuple) persistence * (1 - ticks_active / fatigue_ticks)
//
// The running tuple keeps running until one of these happens, and only then does the
// group arbitrate:
//   - its do-until says done (reaches done_threshold): it stops;
//   - its trigger falls (to floor or below): it stops;
//   - a competitor challenges it: some other candidate's score exceeds the running
//     tuple's score by more than challenge_margin. That is a competitor whose trigger
//     rises clearly (its trend adds to its score), or one facing a running tuple that has
//     tired (its persistence bonus shrinks the longer it runs and turns negative past
//     fatigue_ticks).
// Arbitrating draws one tuple at random (seeded, so runs repeat exactly) among the
// candidates -- tuples whose do-until is below done_threshold, whose trigger is above
// floor and whose score is above floor -- with probability proportional to
// score^sharpness; a challenged running tuple takes part with its own score and, drawn
// again, keeps running (not restarted: its fatigue goes on, so it is challenged again
// until it yields). When nothing runs, the group arbitrates every tick. A tuple that
// stopped because it was done is not chosen again until its do-until falls back below
// done_threshold. The random number generator is used only when arbitrating.
#pragma once

#include <cstdint>
#include <random>

#include "selfsim/action_system/action_group.hpp"

namespace selfsim::action_system {

struct ProbabilisticOptions {
  std::uint64_t seed = 1;
  double persistence = 1.0;       // bonus of the running tuple when it starts
  double fatigue_ticks = 200;     // ticks after which that bonus has become zero
  double trend_gain = 5.0;        // weight of the recent change of trigger and do-until
  double trend_smoothing = 0.3;   // weight of the newest change in the trends, (0, 1]
  double sharpness = 4.0;         // exponent: higher is closer to always taking the best
  double floor = 0.05;            // a score at or below this is not a candidate
  double done_threshold = 0.5;    // do-until at or above this: done
  double challenge_margin = 0.1;  // a competitor's score must exceed the running one's by this
};

class ProbabilisticActionGroup final : public ActionGroup {
 public:
  explicit ProbabilisticActionGroup(std::string name, ProbabilisticOptions options = {});

  void update(const ActionTick& tick) override;

  // The score used this tick (after update), for tests and logs.
  [[nodiscard]] double score(const ActionTuple& tuple) const;
  [[nodiscard]] const ProbabilisticOptions& options() const noexcept { return options_; }

 private:
  [[nodiscard]] double uniform();  // in [0, 1), the same on every platform
  [[nodiscard]] bool candidate(const ActionTuple& tuple) const;

  ProbabilisticOptions options_;
  std::mt19937_64 rng_;
};

}  // namespace selfsim::action_system
