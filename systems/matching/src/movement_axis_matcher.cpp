#include "selfsim/matching/movement_axis_matcher.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "selfsim/util/error.hpp"

namespace selfsim::matching {

PartKeys::PartKeys(const OwnMovements& movements) {
  const auto& parts = movements.parts();
  key_of_part.resize(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i) {
    std::size_t key = first_part.size();
    for (std::size_t k = 0; k < first_part.size(); ++k) {
      const auto& f = parts[first_part[k]];
      if (f.movement == parts[i].movement) {
        key = k;
        break;
      }
    }
    if (key == first_part.size()) first_part.push_back(i);
    key_of_part[i] = key;
  }
}

MovementAxisMatcher::MovementAxisMatcher(std::shared_ptr<const OwnMovements> movements, const MatcherOptions& options)
    : movements_(std::move(movements)), options_(options), keys_(*movements_) {
  if (options_.min_observations < 1) throw Error("matcher movement_axis: min_observations must be at least 1");
  if (!(options_.majority > 0.5 && options_.majority <= 1.0)) {
    throw Error("matcher movement_axis: majority must be in (0.5, 1]");
  }
  for (const auto& part : movements_->parts()) models_.push_back(movement_axis_model(part.samples));
  begin(0.0);
}

void MovementAxisMatcher::begin(double /*time*/) {
  builder_.reset();
  votes_.assign(keys_.count() + 1, 0);
  nearest_part_ = keys_.first_part;
  has_observed_ = false;
  state_ = MatchState{};
}

void MovementAxisMatcher::add(const EffectorSample& sample) { builder_.add(sample); }

void MovementAxisMatcher::lead(MatchState& state) const {
  const std::size_t none = keys_.count();
  std::size_t leader = none, runner = 0;
  for (std::size_t k = 0; k < votes_.size(); ++k) {
    if (leader == none ? votes_[k] > votes_[none] : votes_[k] > votes_[leader]) leader = k;
  }
  for (std::size_t k = 0; k < votes_.size(); ++k) {
    if (k != leader) runner = std::max(runner, votes_[k]);
  }
  state.votes = votes_[leader];
  state.margin = state.observations == 0 ? 0.0
                                         : static_cast<double>(votes_[leader] - std::min(runner, votes_[leader])) /
                                               static_cast<double>(state.observations);
  if (leader == none) {
    state.candidate.reset();
  } else {
    state.candidate = nearest_part_[leader];
  }
}

MatchState MovementAxisMatcher::observe(double time) {
  if (builder_.size() == 0) return state_;
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_part = 0;
  const auto& model = builder_.model();
  // Branch and bound: the angle terms are never negative, so the means' and lengths' terms
  // alone bound the distance from below (rounding included: the sums are taken in the same
  // order as movement_axis_distance's), and a model they already put no nearer than the
  // best so far is passed over without its angles.
  std::array<double, kEffectorCount> cheap{};
  for (std::size_t i = 0; i < models_.size(); ++i) {
    const MovementAxisModel& other = models_[i];
    double bound = 0.0;
    for (std::size_t e = 0; e < kEffectorCount; ++e) {
      const AxisModel& a = model.effectors[e];
      const AxisModel& b = other.effectors[e];
      cheap[e] = (a.mean - b.mean).norm() + std::abs(a.length - b.length);
      bound += cheap[e];
    }
    if (!(bound < best)) continue;
    // As axis_distance and movement_axis_distance compute it, from the same terms.
    double d = 0.0;
    for (std::size_t e = 0; e < kEffectorCount; ++e) {
      const AxisModel& a = model.effectors[e];
      const AxisModel& b = other.effectors[e];
      double term = cheap[e];
      if (a.length > 0.0 && b.length > 0.0) {
        const double angle = std::acos(std::clamp(std::abs(a.axis.dot(b.axis)), 0.0, 1.0));
        term += angle * 0.5 * (a.length + b.length);
      }
      d += term;
    }
    if (d < best) {
      best = d;
      best_part = i;
    }
  }
  ++state_.observations;
  observed_ = model;
  has_observed_ = true;
  if (models_.empty() || best > options_.max_distance) {
    ++votes_.back();
  } else {
    const std::size_t key = keys_.key_of_part[best_part];
    ++votes_[key];
    nearest_part_[key] = best_part;
  }
  if (state_.decided) {
    state_.decided_now = false;
    return state_;
  }
  lead(state_);
  state_.score = best;
  if (state_.candidate && state_.observations >= options_.min_observations &&
      static_cast<double>(state_.votes) >= options_.majority * static_cast<double>(state_.observations)) {
    state_.decided = state_.decided_now = true;
    state_.decided_at = time;
    state_.decision = state_.candidate;
  }
  return state_;
}

MatchState MovementAxisMatcher::finish(double time) {
  if (state_.observations == 0) observe(time);
  lead(state_);
  const bool majority =
      state_.candidate && state_.observations >= options_.min_observations &&
      static_cast<double>(state_.votes) >= options_.majority * static_cast<double>(state_.observations);
  if (!majority) state_.candidate.reset();
  state_.conclude(time);
  return state_;
}

std::vector<std::pair<std::string, double>> MovementAxisMatcher::scores() const {
  std::vector<std::pair<std::string, double>> out;
  std::vector<double> key_distance(keys_.count(), std::numeric_limits<double>::infinity());
  if (has_observed_) {
    for (std::size_t i = 0; i < models_.size(); ++i) {
      auto& d = key_distance[keys_.key_of_part[i]];
      d = std::min(d, movement_axis_distance(observed_, models_[i]));
    }
  }
  for (std::size_t k = 0; k < keys_.count(); ++k) {
    out.emplace_back(movements_->parts()[keys_.first_part[k]].movement, key_distance[k]);
  }
  out.emplace_back("none", options_.max_distance);
  return out;
}

}  // namespace selfsim::matching
