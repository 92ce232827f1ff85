#include "selfsim/mapping/contingency_detector.hpp"

#include <cmath>

#include "selfsim/util/error.hpp"

namespace selfsim::mapping {

ContingencyDetector::ContingencyDetector(ContingencyOptions options) : options_(options) {
  if (!(options_.response_window_s > 0) || !(options_.threshold_sd > 0) || !(options_.stillness_s > 0) ||
      !(options_.still_sd > 0) || !(options_.max_movement_s > 0)) {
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

bool ContingencyDetector::still() const {
  if (window_.size() < 2 || window_.back().t - window_.front().t < 0.9 * options_.stillness_s) return false;
  Eigen::VectorXd lo = window_.front().x, hi = lo;
  for (const auto& s : window_) {
    lo = lo.cwiseMin(s.x);
    hi = hi.cwiseMax(s.x);
  }
  const Eigen::VectorXd limit = options_.still_sd * deviations();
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
  } else if (features.size() != mean_.size()) {
    throw Error("the contingency detector was given " + std::to_string(features.size()) + " features, not " +
                std::to_string(mean_.size()));
  }
  if (!features.allFinite()) return std::nullopt;  // a tracker glitch is no movement
  // Welford's running mean and variance of each feature.
  ++count_;
  const Eigen::VectorXd delta = features - mean_;
  mean_ += delta / static_cast<double>(count_);
  m2_ += delta.cwiseProduct(features - mean_);
  window_.push_back({t, features});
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
      const Eigen::VectorXd limit = options_.threshold_sd * deviations();
      if (((features - rest_).cwiseAbs().array() > limit.array()).any()) {
        state_ = State::Moving;
        moving_since_ = t;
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
      if (((rest_ - before).cwiseAbs().array() <= (options_.threshold_sd * deviations()).array()).all()) {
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
