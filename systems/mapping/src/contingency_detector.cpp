#include "selfsim/mapping/contingency_detector.hpp"

#include <algorithm>
#include <cmath>

#include "selfsim/util/error.hpp"

namespace selfsim::mapping {

ContingencyDetector::ContingencyDetector(ContingencyOptions options) : options_(options) {
  if (!(options_.response_window_s > 0) || !(options_.threshold_sd > 0) || !(options_.stillness_s > 0) ||
      !(options_.still_sd > 0) || !(options_.max_movement_s > 0) || !(options_.noise_moved >= 0) ||
      !(options_.noise_still >= 0) || !(options_.smoothing_s >= 0)) {
    throw Error("the contingency detector's window, thresholds and durations must be positive");
  }
}

void ContingencyDetector::robot_moved(double t) {
  robot_starts_.push_back(t);
  while (robot_starts_.size() > 16) robot_starts_.pop_front();
}

Eigen::VectorXd ContingencyDetector::deviations() const {
  if (count_ < 2) return Eigen::VectorXd::Zero(mean_.size());
  return (m2_ / static_cast<double>(count_ - 1)).cwiseSqrt();
}

Eigen::VectorXd ContingencyDetector::noise() const {
  if (steps_ == 0) return Eigen::VectorXd::Zero(mean_.size());
  // A difference of two independent noisy readings has twice the variance of one; a mean
  // of n readings has an n-th of it.
  const double n = static_cast<double>(std::max<std::size_t>(1, recent_.size()));
  return (step_squares_ / (2.0 * static_cast<double>(steps_) * n)).cwiseSqrt();
}

Eigen::VectorXd ContingencyDetector::moved_limit() const {
  return (options_.threshold_sd * deviations()).cwiseMax(options_.noise_moved * noise());
}

bool ContingencyDetector::still() const {
  if (window_.size() < 2 || window_.back().t - window_.front().t < 0.9 * options_.stillness_s) return false;
  Eigen::VectorXd lo = window_.front().x, hi = lo;
  for (const auto& s : window_) {
    lo = lo.cwiseMin(s.x);
    hi = hi.cwiseMax(s.x);
  }
  const Eigen::VectorXd limit = (options_.still_sd * deviations()).cwiseMax(options_.noise_still * noise());
  return ((hi - lo).array() <= limit.array()).all();
}

Eigen::VectorXd ContingencyDetector::window_mean() const {
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(window_.front().x.size());
  for (const auto& s : window_) sum += s.x;
  return sum / static_cast<double>(window_.size());
}

std::optional<ContingentResponse> ContingencyDetector::observe(double t,
                                                               const Eigen::Ref<const Eigen::VectorXd>& features) {
  if (count_ == 0) {
    mean_ = Eigen::VectorXd::Zero(features.size());
    m2_ = Eigen::VectorXd::Zero(features.size());
    step_squares_ = Eigen::VectorXd::Zero(features.size());
  } else if (features.size() != mean_.size()) {
    throw Error("the contingency detector was given " + std::to_string(features.size()) + " features, not " +
                std::to_string(mean_.size()));
  }
  if (!features.allFinite()) return std::nullopt;  // a tracker glitch is no movement
  // Welford's running mean and variance of each feature.
  if (!recent_.empty()) {
    step_squares_ += (features - recent_.back().x).cwiseAbs2();
    ++steps_;
  }
  // The tracker's noise smoothed away: each feature's mean over the last smoothing_s.
  recent_.push_back({t, features});
  while (recent_.size() > 1 && recent_.front().t <= t - options_.smoothing_s) recent_.pop_front();
  Eigen::VectorXd smooth = Eigen::VectorXd::Zero(features.size());
  for (const auto& r : recent_) smooth += r.x;
  smooth /= static_cast<double>(recent_.size());
  ++count_;
  const Eigen::VectorXd delta = smooth - mean_;
  mean_ += delta / static_cast<double>(count_);
  m2_ += delta.cwiseProduct(smooth - mean_);
  window_.push_back({t, smooth});
  while (window_.size() > 1 && window_.front().t < t - options_.stillness_s) window_.pop_front();
  if (count_ < options_.warm_up) return std::nullopt;

  const bool is_still = still();
  switch (state_) {
    case State::Unsettled:
      if (is_still) {
        state_ = State::Still;
        rest_ = window_mean();
      }
      return std::nullopt;
    case State::Still: {
      const Eigen::VectorXd limit = moved_limit();
      if (((smooth - rest_).cwiseAbs().array() > limit.array()).any()) {
        state_ = State::Moving;
        // The movement began when the feature that moved most left its rest, before it
        // crossed the threshold: after the last moment it was within a third of it (at
        // most half a second back).
        Eigen::Index k = 0;
        ((smooth - rest_).cwiseAbs().array() / limit.array()).maxCoeff(&k);
        moving_since_ = t;
        for (auto it = window_.rbegin(); it != window_.rend() && it->t >= t - 0.5; ++it) {
          if (std::abs(it->x[k] - rest_[k]) <= limit[k] / 3.0) break;
          moving_since_ = it->t;
        }
      } else if (is_still) {
        rest_ = window_mean();
      }
      return std::nullopt;
    }
    case State::Moving: {
      if (t - moving_since_ > options_.max_movement_s) {
        ++not_still_;
        state_ = State::Unsettled;
        return std::nullopt;
      }
      if (!is_still) return std::nullopt;
      // Settled: the movement began before the stillness that ends it. A pose no farther
      // from the last rest than the threshold was a blip of the tracker, not a movement.
      state_ = State::Still;
      const Eigen::VectorXd before = rest_;
      rest_ = window_mean();
      if (((rest_ - before).cwiseAbs().array() <= moved_limit().array()).all()) {
        return std::nullopt;
      }
      std::optional<double> answered;
      for (const double r : robot_starts_) {
        if (r <= moving_since_ && moving_since_ - r <= options_.response_window_s) answered = r;
      }
      if (!answered) {
        ++not_contingent_;
        return std::nullopt;
      }
      ++accepted_;
      return ContingentResponse{*answered, moving_since_, t, rest_};
    }
  }
  return std::nullopt;
}

}  // namespace selfsim::mapping
