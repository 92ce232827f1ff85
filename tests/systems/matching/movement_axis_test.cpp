// The Movement Axis Model and its distance, as the thesis defines them.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "selfsim/matching/movement_axis.hpp"

namespace selfsim::matching {
namespace {

std::vector<EffectorSample> line(const Eigen::Vector3d& from, const Eigen::Vector3d& to, int n) {
  std::vector<EffectorSample> out;
  for (int i = 0; i < n; ++i) {
    EffectorSample s;
    s.time = i * 0.01;
    s.points[0] = from + (to - from) * (static_cast<double>(i) / (n - 1));
    out.push_back(s);
  }
  return out;
}

TEST(MovementAxis, TheAxisRunsBetweenTheTwoSamplesFurthestApartFromTheEarlierOne) {
  auto samples = line({0, 0, 0}, {0.3, 0, 0}, 31);
  // An out-and-back: the furthest pair is still the line's two ends.
  for (const auto& s : line({0.3, 0, 0}, {0.1, 0, 0}, 21)) samples.push_back(s);
  const auto m = movement_axis_model(samples).effectors[0];
  EXPECT_NEAR(m.length, 0.3, 1e-12);
  EXPECT_NEAR(m.axis.x(), 1.0, 1e-12);
  EXPECT_GT(m.mean.x(), 0.15);
}

TEST(MovementAxis, DistanceIsMeansPlusLengthsPlusAngleTimesMeanLength) {
  const auto a = movement_axis_model(line({0, 0, 0}, {0.2, 0, 0}, 11));
  const auto b = movement_axis_model(line({0, 0.1, 0}, {0, 0.1, 0.4}, 11));
  const auto& ea = a.effectors[0];
  const auto& eb = b.effectors[0];
  const double expected = (ea.mean - eb.mean).norm() + 0.2 + (M_PI / 2) * 0.3;
  EXPECT_NEAR(movement_axis_distance(a, b), expected, 1e-12);
  EXPECT_DOUBLE_EQ(movement_axis_distance(a, a), 0.0);
  // Axes are lines: the same line travelled the other way is the same model.
  const auto back = movement_axis_model(line({0.2, 0, 0}, {0, 0, 0}, 11));
  EXPECT_NEAR(movement_axis_distance(a, back), 0.0, 1e-12);
  // At 45 degrees the angle term is pi/4 times the mean length.
  const auto tilted = movement_axis_model(line({0, 0, 0}, {0.2 / std::sqrt(2.0), 0.2 / std::sqrt(2.0), 0}, 11));
  EXPECT_NEAR(movement_axis_distance(a, tilted),
              (a.effectors[0].mean - tilted.effectors[0].mean).norm() + M_PI / 4 * 0.2, 1e-9);
}

TEST(MovementAxis, OneSampleOrIdenticalSamplesHaveAZeroAxisAndOnlyTheirMeansCount) {
  EffectorSample s;
  s.points[0] = Eigen::Vector3d(0.1, 0.2, 0.3);
  const std::vector<EffectorSample> one{s}, same(50, s);
  for (const auto& samples : {one, same}) {
    const auto m = movement_axis_model(samples);
    EXPECT_EQ(m.effectors[0].length, 0.0);
    EXPECT_TRUE(m.effectors[0].axis.isZero());
    EXPECT_TRUE(m.effectors[0].mean.isApprox(s.points[0]));
    const auto moving = movement_axis_model(line({0.1, 0.2, 0.3}, {0.1, 0.2, 0.5}, 3));
    EXPECT_NEAR(movement_axis_distance(m, moving), 0.1 + 0.2, 1e-12);
  }
  EXPECT_EQ(movement_axis_model({}).samples, 0u);
}

}  // namespace
}  // namespace selfsim::matching
