// The Probabilistic Action Group (thesis 1.4.3): exactly one tuple runs at a time, chosen
// each tick at random (seeded, so runs repeat exactly) among the tuples whose score is
// above a floor, with probability proportional to score^sharpness. A tuple's score is
//
//   trigger + trend_gain * (trigger trend - do-until trend)
//     + (for the running tuple) persistence * (1 - ticks_active / fatigue_ticks)
//
// so a running tuple is favoured at first and less so the longer it runs (and disfavoured
// past fatigue_ticks), a rising trigger helps a challenger, and a do-until that is
// approaching done lets others take over. A tuple whose do-until reaches done_threshold
// stops, and is not chosen again until its do-until falls back below it.
#pragma once

#include <cstdint>
#include <random>

#include "selfsim/action_system/action_group.hpp"

namespace selfsim::action_system {

struct ProbabilisticOptions {
  std::uint64_t seed = 1;
  double persistence = 1.0;      // bonus of the running tuple when it starts
  double fatigue_ticks = 200;    // ticks after which that bonus has become zero
  double trend_gain = 5.0;       // weight of the recent change of trigger and do-until
  double trend_smoothing = 0.3;  // weight of the newest change in the trends, (0, 1]
  double sharpness = 4.0;        // exponent: higher is closer to always taking the best
  double floor = 0.05;           // a score at or below this is not a candidate
  double done_threshold = 0.5;   // do-until at or above this: done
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

  ProbabilisticOptions options_;
  std::mt19937_64 rng_;
};

}  // namespace selfsim::action_system
