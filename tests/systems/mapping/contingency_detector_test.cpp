// The contingency detector on a simulated region of the face: the person answers the
// robot's movements by moving two features to a new pose and holding it. An answer within
// two seconds is a sample, with the held pose; a late one, one the robot never asked for,
// constant motion and the tracker's noise are not.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "selfsim/mapping/contingency_detector.hpp"

namespace {

using selfsim::mapping::ContingencyDetector;
using selfsim::mapping::ContingentResponse;

constexpr double kDt = 1.0 / 30.0;  // a face tracker at 30 Hz

struct Move {
  double at;           // when the person starts moving
  Eigen::Vector2d to;  // the pose it moves to (px) and holds
};

// Runs `seconds` of the person's features (noise 0.3 px), moving smoothly over 0.5 s at each
// move; the robot's movements start at `robot`.
std::vector<ContingentResponse> run(const std::vector<Move>& moves, const std::vector<double>& robot, double seconds,
                                    ContingencyDetector& detector,
                                    const std::function<Eigen::Vector2d(double)>& wobble = {}) {
  std::mt19937_64 random(5);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::vector<ContingentResponse> out;
  Eigen::Vector2d from = Eigen::Vector2d::Zero(), to = from;
  double moved_at = -10.0;
  std::size_t next_move = 0, next_robot = 0;
  for (double t = 0; t < seconds; t += kDt) {
    while (next_robot < robot.size() && robot[next_robot] <= t) detector.robot_moved(robot[next_robot++]);
    if (next_move < moves.size() && moves[next_move].at <= t) {
      const double s = std::clamp((t - moved_at) / 0.5, 0.0, 1.0);
      from = from + (to - from) * s;
      to = moves[next_move++].to;
      moved_at = t;
    }
    const double s = std::clamp((t - moved_at) / 0.5, 0.0, 1.0);
    Eigen::Vector2d x = from + (to - from) * (s * s * (3 - 2 * s));
    if (wobble) x += wobble(t);
    x += Eigen::Vector2d(noise(random), noise(random));
    if (auto r = detector.observe(t, x)) out.push_back(*r);
  }
  return out;
}

// A babbling session: the robot moves every 4 s, the person answers 0.6 s later.
TEST(ContingencyDetector, AnAnswerWithinTwoSecondsIsASampleWithItsHeldPose) {
  ContingencyDetector detector;
  std::vector<Move> moves;
  std::vector<double> robot;
  const std::vector<Eigen::Vector2d> poses = {{8, 0}, {0, -6}, {-7, 5}, {3, 9}, {0, 0}, {-5, -5}};
  for (std::size_t k = 0; k < poses.size(); ++k) {
    robot.push_back(2.0 + 4.0 * static_cast<double>(k));
    moves.push_back({robot.back() + 0.6, poses[k]});
  }
  const auto responses = run(moves, robot, 28.0, detector);
  // The first two movements teach the detector how far the features move (its thresholds are
  // relative to their spread); every answer after is a sample.
  ASSERT_GE(responses.size(), poses.size() - 2);
  for (const auto& r : responses) {
    EXPECT_GE(r.start - r.robot_start, 0.0);
    EXPECT_LE(r.start - r.robot_start, 2.0);
    const std::size_t k = static_cast<std::size_t>(std::lround((r.robot_start - 2.0) / 4.0));
    EXPECT_LT((r.pose - poses[k]).norm(), 0.5) << "the held pose, at " << r.settled;
  }
  EXPECT_EQ(detector.not_contingent(), 0u);
}

TEST(ContingencyDetector, ALateAnswerAndAnUnaskedMovementAreNotSamples) {
  ContingencyDetector detector;
  // Warm up with two contingent answers, then one 3 s late, then one the robot never asked for.
  const auto responses =
      run({{2.6, {8, 0}}, {6.6, {0, -6}}, {13.0, {-7, 5}}, {18.0, {3, 9}}}, {2.0, 6.0, 10.0}, 24.0, detector);
  for (const auto& r : responses) EXPECT_LT(r.start, 12.0) << "only the answers in time";
  EXPECT_GE(detector.not_contingent(), 2u);
}

TEST(ContingencyDetector, ConstantMotionAndNoiseAreNoAnswer) {
  ContingencyDetector detector;
  std::vector<double> robot;
  for (double t = 1.0; t < 30.0; t += 2.0) robot.push_back(t);
  const auto moving = run({}, robot, 30.0, detector,
                          [](double t) { return Eigen::Vector2d(6 * std::sin(2.0 * t), 4 * std::cos(1.3 * t)); });
  EXPECT_TRUE(moving.empty()) << "a face that never stops answers nothing";
  ContingencyDetector quiet;
  EXPECT_TRUE(run({}, robot, 30.0, quiet).empty()) << "the tracker's noise is no movement";
}

// A face region's features: some move with the answer, one never does (only the tracker's
// noise moves it), and the answers are only a few times the noise. The still feature must
// not keep the region from being still, nor the noise read as movement.
TEST(ContingencyDetector, AFeatureThatNeverMovesAndANoisyTrackerStillGiveTheAnswers) {
  ContingencyDetector detector;
  std::mt19937_64 random(2);
  std::normal_distribution<double> noise(0.0, 0.04);
  const std::vector<double> poses = {0.25, -0.2, 0.1, 0.3, -0.1, 0.2, 0.0};
  std::vector<ContingentResponse> out;
  double from = 0.0, to = 0.0, moved_at = -10.0;
  std::size_t next = 0;
  for (double t = 0; t < 4.5 * static_cast<double>(poses.size()) + 2.0; t += kDt) {
    const double robot = 2.0 + 4.5 * static_cast<double>(next);
    if (next < poses.size() && t >= robot) {
      detector.robot_moved(robot);
      from = from + (to - from) * std::clamp((t - moved_at) / 0.5, 0.0, 1.0);
      to = poses[next++];
      moved_at = t + 0.8;  // the person answers 0.8 s later
    }
    const double s = std::clamp((t - moved_at) / 0.5, 0.0, 1.0);
    const double x = from + (to - from) * (s * s * (3 - 2 * s));
    Eigen::Vector3d features(x + noise(random), 0.5 * x + noise(random), 1.0 + noise(random));
    if (auto r = detector.observe(t, features)) out.push_back(*r);
  }
  EXPECT_GE(out.size(), poses.size() - 2) << "every answer after the first couple";
  for (const auto& r : out) {
    EXPECT_LE(r.start - r.robot_start, 1.2) << "the answer's start, where it left its rest";
    EXPECT_GE(r.start - r.robot_start, 0.6);
  }
  EXPECT_EQ(detector.not_contingent(), 0u) << "no noise read as a movement";
}

}  // namespace
