#include "selfsim/matching/dtw_matcher.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "selfsim/util/error.hpp"

namespace selfsim::matching {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The trajectory at `n` instants evenly spread over its duration (linear interpolation).
Eigen::Matrix<double, 9, Eigen::Dynamic> resample(const std::vector<EffectorSample>& samples, std::size_t n) {
  Eigen::Matrix<double, 9, Eigen::Dynamic> out(9, static_cast<Eigen::Index>(n));
  const double t0 = samples.front().time, t1 = samples.back().time;
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = n == 1 ? t0 : t0 + (t1 - t0) * static_cast<double>(i) / static_cast<double>(n - 1);
    while (k + 1 < samples.size() && samples[k + 1].time < t) ++k;
    const auto& a = samples[k];
    const auto& b = samples[std::min(k + 1, samples.size() - 1)];
    const double span = b.time - a.time;
    const double w = span > 0.0 ? std::clamp((t - a.time) / span, 0.0, 1.0) : 0.0;
    for (std::size_t e = 0; e < kEffectorCount; ++e) {
      out.block<3, 1>(static_cast<Eigen::Index>(3 * e), static_cast<Eigen::Index>(i)) =
          (1.0 - w) * a.points[e] + w * b.points[e];
    }
  }
  return out;
}

}  // namespace

DtwMatcher::DtwMatcher(std::shared_ptr<const OwnMovements> movements, const MatcherOptions& options)
    : movements_(std::move(movements)), options_(options), keys_(*movements_), points_(options.template_points) {
  if (points_ < 3) throw Error("matcher dtw: template_points must be at least 3");
  if (!(options_.confidence > 0.5 && options_.confidence < 1.0))
    throw Error("matcher dtw: confidence must be in (0.5, 1)");
  if (!(options_.cost_scale > 0.0)) throw Error("matcher dtw: cost_scale must be > 0");
  if (!(options_.unknown_cost > 0.0)) throw Error("matcher dtw: unknown_cost must be > 0");
  for (const auto& part : movements_->parts()) {
    auto t = resample(part.samples, points_);
    starts_.push_back(t.col(0));
    t.colwise() -= starts_.back();
    templates_.push_back(std::move(t));
  }
  start_cost_.assign(templates_.size(), 0.0);
  column_.assign(templates_.size(), Eigen::VectorXd::Constant(static_cast<Eigen::Index>(points_), kInf));
  previous_ = column_;
  begin(0.0);
}

void DtwMatcher::begin(double /*time*/) {
  alive_.assign(templates_.size(), 1);
  best_part_ = keys_.first_part;
  key_score_.assign(keys_.count() + 1, kInf);
  posterior_.assign(keys_.count() + 1, 0.0);
  led_.assign(keys_.count() + 1, 0);
  fresh_ = false;
  have_origin_ = false;
  state_ = MatchState{};
}

void DtwMatcher::add(const EffectorSample& sample) {
  if (!have_origin_) {
    origin_ = sample;
    have_origin_ = true;
    for (std::size_t p = 0; p < starts_.size(); ++p) {
      double c = 0.0;
      for (std::size_t e = 0; e < kEffectorCount; ++e) {
        c += (sample.points[e] - starts_[p].segment<3>(static_cast<Eigen::Index>(3 * e))).norm();
      }
      start_cost_[p] = options_.start_weight * c;
    }
  }
  latest_ = sample;
  fresh_ = true;
}

void DtwMatcher::score(std::size_t first, MatchState& state) {
  std::fill(key_score_.begin(), key_score_.end(), kInf);
  const double n = static_cast<double>(std::max<std::size_t>(1, state.observations));
  for (std::size_t p = 0; p < templates_.size(); ++p) {
    if (!alive_[p]) continue;
    const double s = column_[p].tail(static_cast<Eigen::Index>(points_ - first)).minCoeff() / n + start_cost_[p];
    const std::size_t key = keys_.key_of_part[p];
    if (s < key_score_[key]) {
      key_score_[key] = s;
      best_part_[key] = p;
    }
  }
  key_score_.back() = options_.unknown_cost;
  const double best = *std::min_element(key_score_.begin(), key_score_.end());
  double total = 0.0;
  for (std::size_t k = 0; k < key_score_.size(); ++k) {
    posterior_[k] = std::isfinite(key_score_[k]) ? std::exp(-(key_score_[k] - best) / options_.cost_scale) : 0.0;
    total += posterior_[k];
  }
  for (auto& p : posterior_) p /= total;
  std::size_t leader = key_score_.size() - 1;
  double runner = 0.0;
  for (std::size_t k = 0; k < posterior_.size(); ++k) {
    if (posterior_[k] > posterior_[leader]) leader = k;
  }
  for (std::size_t k = 0; k < posterior_.size(); ++k) {
    if (k != leader) runner = std::max(runner, posterior_[k]);
  }
  ++led_[leader];
  state.votes = led_[leader];
  state.margin = posterior_[leader] - runner;
  state.score = posterior_[leader];
  if (leader == key_score_.size() - 1) {
    state.candidate.reset();
  } else {
    state.candidate = best_part_[leader];
  }
}

MatchState DtwMatcher::observe(double time) {
  if (!fresh_) return state_;
  fresh_ = false;
  ++state_.observations;
  const bool first = state_.observations == 1;
  double best_mean = kInf;
  const auto points = static_cast<Eigen::Index>(points_);
  std::array<Eigen::Vector3d, kEffectorCount> moved;
  for (std::size_t e = 0; e < kEffectorCount; ++e) moved[e] = latest_.points[e] - origin_.points[e];
  for (std::size_t p = 0; p < templates_.size(); ++p) {
    if (!alive_[p]) continue;
    std::swap(column_[p], previous_[p]);
    Eigen::VectorXd& d = column_[p];
    const Eigen::VectorXd& before = previous_[p];
    const auto& tpl = templates_[p];
    for (Eigen::Index j = 0; j < points; ++j) {
      double reach;
      if (first) {
        reach = j == 0 ? 0.0 : kInf;
      } else {
        reach = before[j];
        if (j >= 1) reach = std::min(reach, before[j - 1]);
        if (j >= 2) reach = std::min(reach, before[j - 2]);
      }
      if (!std::isfinite(reach)) {
        d[j] = kInf;
        continue;
      }
      double c = 0.0;
      for (std::size_t e = 0; e < kEffectorCount; ++e) {
        c += (moved[e] - tpl.block<3, 1>(static_cast<Eigen::Index>(3 * e), j)).norm();
      }
      d[j] = reach + c;
    }
    best_mean = std::min(best_mean, d.minCoeff() / static_cast<double>(state_.observations) + start_cost_[p]);
  }
  if (state_.observations >= options_.min_dtw_observations) {
    const double n = static_cast<double>(state_.observations);
    for (std::size_t p = 0; p < templates_.size(); ++p) {
      if (alive_[p] && column_[p].minCoeff() / n + start_cost_[p] > best_mean + options_.beam) alive_[p] = 0;
    }
  }
  if (state_.decided) {
    state_.decided_now = false;
    return state_;
  }
  score(0, state_);
  if (state_.candidate && state_.observations >= options_.min_dtw_observations && state_.score >= options_.confidence) {
    state_.decided = state_.decided_now = true;
    state_.decided_at = time;
    state_.decision = state_.candidate;
  }
  return state_;
}

MatchState DtwMatcher::finish(double time) {
  if (state_.observations == 0) observe(time);
  // The verdict on the whole chunk: it must have reached its template's last fifth.
  score(points_ - std::max<std::size_t>(1, points_ / 5), state_);
  if (state_.observations < options_.min_dtw_observations) state_.candidate.reset();
  state_.conclude(time);
  return state_;
}

}  // namespace selfsim::matching
