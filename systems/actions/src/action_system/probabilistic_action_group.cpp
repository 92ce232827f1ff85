#include "selfsim/action_system/probabilistic_action_group.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "selfsim/util/error.hpp"

namespace selfsim::action_system {

ProbabilisticActionGroup::ProbabilisticActionGroup(std::string name, ProbabilisticOptions options)
    : ActionGroup(std::move(name)), options_(options), rng_(options.seed) {
  if (!(options_.trend_smoothing > 0.0 && options_.trend_smoothing <= 1.0)) {
    throw Error("probabilistic action group '" + this->name() + "': trend_smoothing must be in (0, 1]");
  }
  if (!(options_.fatigue_ticks > 0.0)) {
    throw Error("probabilistic action group '" + this->name() + "': fatigue_ticks must be positive");
  }
  if (!(options_.challenge_margin >= 0.0)) {
    throw Error("probabilistic action group '" + this->name() + "': challenge_margin must not be negative");
  }
}

double ProbabilisticActionGroup::uniform() {
  return static_cast<double>(rng_() >> 11) * 0x1.0p-53;  // not std::uniform_real_distribution: portable
}

double ProbabilisticActionGroup::score(const ActionTuple& t) const {
  double s = t.last_trigger() + options_.trend_gain * (t.trigger_trend() - t.do_until_trend());
  if (t.active()) {
    s += options_.persistence * (1.0 - static_cast<double>(t.ticks_active()) / options_.fatigue_ticks);
  }
  return std::max(0.0, s);
}

bool ProbabilisticActionGroup::candidate(const ActionTuple& t) const {
  return t.last_do_until() < options_.done_threshold && t.last_trigger() > options_.floor && score(t) > options_.floor;
}

void ProbabilisticActionGroup::update(const ActionTick& tick) {
  ActionTuple* running = nullptr;
  for (const auto& t : tuples_) {
    t->sample(tick, options_.trend_smoothing);
    if (t->active()) running = t.get();
  }

  // The running tuple stops when it is done or its trigger has fallen.
  if (running != nullptr &&
      (running->last_do_until() >= options_.done_threshold || running->last_trigger() <= options_.floor)) {
    running->deactivate(tick);
    running = nullptr;
  }

  // Otherwise it keeps running unless a competitor clearly outscores it.
  if (running != nullptr) {
    const double held = score(*running);
    bool challenged = false;
    for (const auto& t : tuples_) {
      if (t.get() != running && candidate(*t) && score(*t) > held + options_.challenge_margin) {
        challenged = true;
        break;
      }
    }
    if (!challenged) {
      running->run(tick);
      return;
    }
  }

  // Arbitration: one draw among the candidates (the challenged running tuple included).
  std::vector<std::pair<ActionTuple*, double>> candidates;
  double total = 0.0;
  for (const auto& t : tuples_) {
    if (!candidate(*t)) continue;
    const double w = std::pow(score(*t), options_.sharpness);
    candidates.emplace_back(t.get(), w);
    total += w;
  }

  ActionTuple* winner = nullptr;
  if (!candidates.empty() && total > 0.0) {
    double pick = uniform() * total;
    winner = candidates.back().first;
    for (const auto& [tuple, weight] : candidates) {
      if (pick < weight) {
        winner = tuple;
        break;
      }
      pick -= weight;
    }
  }

  if (winner != running) {
    if (running) running->deactivate(tick);
    if (winner) winner->activate(tick);
  }
  if (winner) winner->run(tick);
}

}  // namespace selfsim::action_system
