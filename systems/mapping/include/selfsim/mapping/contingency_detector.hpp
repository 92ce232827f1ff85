// ContingencyDetector (thesis 3.1.4): tells, for one facial region, when the person is
// imitating the robot, so that only those moments train the region's face map. A movement
// of the person's features counts as an imitation when it starts soon after the robot
// starts moving that region (within response_window_s), when some feature leaves its rest
// by more than threshold_sd of that feature's standard deviation over everything seen (so
// the tracker's noise is no movement), and when stillness surrounds it: the features were
// still for stillness_s before, and settle again, within max_movement_s, into a held pose
// (constant motion is no response). The held pose is the sample. A feature that barely
// moves (a point no expression of the region moves much) has a spread of about the
// tracker's noise, so each threshold is also at least a multiple of that feature's noise,
// estimated from its tick-to-tick changes: else the noise alone would be movement, and the
// region never still. The features are first smoothed (their mean over smoothing_s), so
// that a small movement stands out of a noisy tracker.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <deque>
#include <optional>

namespace selfsim::mapping {

struct ContingencyOptions {
  double response_window_s = 2.0;  // the response starts at most this long after the robot's movement
  double threshold_sd = 0.5;       // a feature moved: it left its rest by this many of its standard deviations
  double stillness_s = 0.8;        // the stillness before a movement, and the settling after it
  double still_sd = 0.4;           // still: every feature's range over stillness_s within this many deviations
  double max_movement_s = 3.0;     // a movement that has not settled by then is constant motion
  std::size_t warm_up = 30;        // observations before the deviations are trusted
  double noise_moved = 5.0;        // a feature moved: also beyond this many of its noise deviations
  double noise_still = 6.0;        // still: also a range within this many noise deviations will do
  double smoothing_s = 0.2;        // each feature is its mean over this long (0: each reading alone)
};

struct ContingentResponse {
  double robot_start = 0.0;  // when the robot's movement it answers began
  double start = 0.0;        // when the person's movement began
  double settled = 0.0;      // when it came to rest
  Eigen::VectorXd pose;      // the features' mean over the settled stillness
};

class ContingencyDetector {
 public:
  explicit ContingencyDetector(ContingencyOptions options = {});

  // The robot started moving this region at `t`.
  void robot_moved(double t);
  // One observation of the region's features (always the same size). Returns the response
  // when a contingent movement has just settled.
  std::optional<ContingentResponse> observe(double t, const Eigen::Ref<const Eigen::VectorXd>& features);

  [[nodiscard]] std::size_t accepted() const noexcept { return accepted_; }
  [[nodiscard]] std::size_t not_contingent() const noexcept {
    return not_contingent_;
  }                                                                            // no robot movement just before
  [[nodiscard]] std::size_t not_still() const noexcept { return not_still_; }  // never settled
  [[nodiscard]] Eigen::VectorXd deviations() const;  // each feature's standard deviation so far
  [[nodiscard]] Eigen::VectorXd noise() const;       // each feature's noise deviation so far

 private:
  enum class State { Unsettled, Still, Moving };
  struct Sample {
    double t;
    Eigen::VectorXd x;
  };
  [[nodiscard]] bool still() const;
  [[nodiscard]] Eigen::VectorXd window_mean() const;
  [[nodiscard]] Eigen::VectorXd moved_limit() const;  // per feature: how far from rest is a movement

  ContingencyOptions options_;
  std::deque<Sample> recent_;  // the raw readings of the last smoothing_s
  std::deque<Sample> window_;  // the smoothed features of the last stillness_s
  std::deque<double> robot_starts_;
  Eigen::VectorXd mean_, m2_, rest_;
  Eigen::VectorXd step_squares_;  // the sum of squared tick-to-tick changes
  std::size_t steps_ = 0;
  std::size_t count_ = 0;
  State state_ = State::Unsettled;
  double moving_since_ = 0.0;
  std::size_t accepted_ = 0, not_contingent_ = 0, not_still_ = 0;
};

}  // namespace selfsim::mapping
