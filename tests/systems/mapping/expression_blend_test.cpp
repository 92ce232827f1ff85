// Reading an expression: a face in the robot's joints as the closest non-negative blend of
// its own expressions (weights summing to 1); and why the face is mapped region by region:
// networks trained only on symmetric babbling (both brows together) still read one raised
// brow, which a whole-face network cannot, and the blend names it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "selfsim/mapping/expression_blend.hpp"
#include "selfsim/mapping/face_network.hpp"
#include "selfsim/util/error.hpp"

namespace {

namespace mapping = selfsim::mapping;

// Four face joints: left brow, right brow, mouth corners, jaw.
const std::vector<mapping::Expression> kExpressions = {{"neutral", Eigen::Vector4d(0, 0, 0, 0)},
                                                       {"brows_up", Eigen::Vector4d(1, 1, 0, 0)},
                                                       {"left_brow_up", Eigen::Vector4d(1, 0, 0, 0)},
                                                       {"smile", Eigen::Vector4d(0.2, 0.2, 1, 0.1)},
                                                       {"surprise", Eigen::Vector4d(1, 1, -0.2, 1)}};

double weight_of(const mapping::ExpressionBlend& b, const std::string& name) {
  for (const auto& [n, w] : b.weights) {
    if (n == name) return w;
  }
  return -1;
}

TEST(ExpressionBlend, AMixOfTheRobotsExpressionsIsReadAsThatMix) {
  const Eigen::VectorXd face = 0.7 * kExpressions[3].joints + 0.3 * kExpressions[4].joints;
  const auto blend = mapping::blend_expressions(kExpressions, face);
  EXPECT_EQ(blend.strongest(), "smile");
  EXPECT_NEAR(weight_of(blend, "smile"), 0.7, 1e-6);
  EXPECT_NEAR(weight_of(blend, "surprise"), 0.3, 1e-6);
  EXPECT_LT(blend.rms, 1e-6);
  double sum = 0;
  for (const auto& [n, w] : blend.weights) {
    EXPECT_GE(w, 0.0) << n;
    sum += w;
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
}

TEST(ExpressionBlend, AFaceBeyondEveryExpressionIsItsNearestBlend) {
  const auto blend = mapping::blend_expressions(kExpressions, Eigen::Vector4d(-0.5, -0.5, -1, 0));
  for (const auto& [n, w] : blend.weights) EXPECT_GE(w, 0.0) << n << ": never a negative share";
  EXPECT_EQ(blend.strongest(), "neutral");
  EXPECT_GT(blend.rms, 0.1);
  EXPECT_THROW((void)mapping::blend_expressions({}, Eigen::Vector4d::Zero()), selfsim::Error);
  EXPECT_THROW((void)mapping::blend_expressions(kExpressions, Eigen::Vector3d::Zero()), selfsim::Error);
}

TEST(NonNegativeLeastSquares, MatchesTheUnconstrainedSolutionWhenItIsPositive) {
  Eigen::MatrixXd a(4, 2);
  a << 1, 0, 0, 1, 1, 1, 2, -1;
  const Eigen::Vector2d x(0.5, 2.0);
  EXPECT_TRUE(mapping::non_negative_least_squares(a, a * x).isApprox(x, 1e-10));
  const Eigen::Vector2d clipped = mapping::non_negative_least_squares(a, a * Eigen::Vector2d(-1.0, 2.0));
  EXPECT_EQ(clipped[0], 0.0);
  EXPECT_GT(clipped[1], 0.0);
}

// A brow's two feature points (x, y each) as the tracker sees them: raised and bent outward
// as the brow's joint rises, with the tracker's noise.
Eigen::Vector4d brow_points(double joint, double side, std::mt19937_64& random) {
  std::normal_distribution<double> noise(0.0, 0.003);
  return {side * (0.5 + 0.05 * joint * joint) + noise(random), -0.8 - 0.15 * joint + noise(random),
          side * (0.9 + 0.08 * joint) + noise(random), -0.7 - 0.1 * std::sqrt(joint + 0.01) + noise(random)};
}

TEST(ExpressionBlend, RegionsMappedApartReadOneRaisedBrowThatBabblingNeverShowed) {
  // Babbling moved both brows together: 30 samples, brows from 0 to 1.
  std::mt19937_64 random(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd left_x(4, 30), right_x(4, 30), both_x(8, 30), left_y(1, 30), right_y(1, 30), both_y(2, 30);
  for (int s = 0; s < 30; ++s) {
    const double brows = u(random);
    left_x.col(s) = brow_points(brows, 1.0, random);
    right_x.col(s) = brow_points(brows, -1.0, random);
    both_x.col(s) << left_x.col(s), right_x.col(s);
    left_y(0, s) = right_y(0, s) = brows;
    both_y.col(s) << brows, brows;
  }
  mapping::FaceNetwork left, right, whole;
  (void)left.fit(left_x, left_y);
  (void)right.fit(right_x, right_y);
  (void)whole.fit(both_x, both_y);

  // The person raises the left brow only.
  const Eigen::Vector4d lx = brow_points(1.0, 1.0, random), rx = brow_points(0.0, -1.0, random);
  Eigen::VectorXd l(1), r(1), w(2), in(8);
  left.map(lx, l);
  right.map(rx, r);
  in << lx, rx;
  whole.map(in, w);
  EXPECT_NEAR(l[0], 1.0, 0.15);
  EXPECT_NEAR(r[0], 0.0, 0.15);
  EXPECT_GT(std::abs(w[0] - 1.0) + std::abs(w[1]), 0.3) << "the whole face never saw the brows apart";

  const auto blend = mapping::blend_expressions(kExpressions, Eigen::Vector4d(l[0], r[0], 0, 0));
  EXPECT_EQ(blend.strongest(), "left_brow_up");
}

}  // namespace
