// The face map of one region: a 7-node network learns a bent map from feature points to
// joints from a few dozen samples, better than a straight line can, the same on every run;
// bad samples are refused; the feature points it reads do not change when the face moves,
// grows or tilts in the image.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "selfsim/mapping/face_network.hpp"
#include "selfsim/util/error.hpp"

namespace {

using selfsim::mapping::FaceNetwork;

// Three joints from six feature coordinates, bent (a smile pulls the corners up and out).
Eigen::Vector3d joints_of(const Eigen::VectorXd& x) {
  return {0.8 * std::tanh(1.5 * x[0] - x[1]) + 0.1 * x[2], 0.5 * x[3] * x[3] - 0.3 * x[4], std::sin(x[5]) + 0.2 * x[0]};
}

Eigen::MatrixXd inputs(int n, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return Eigen::MatrixXd::NullaryExpr(6, n, [&] { return u(random); });
}
Eigen::MatrixXd outputs(const Eigen::MatrixXd& x) {
  Eigen::MatrixXd y(3, x.cols());
  for (Eigen::Index s = 0; s < x.cols(); ++s) y.col(s) = joints_of(x.col(s));
  return y;
}
double rms(const FaceNetwork& net, const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  Eigen::VectorXd out(y.rows());
  double sq = 0;
  for (Eigen::Index s = 0; s < x.cols(); ++s) {
    net.map(x.col(s), out);
    sq += (out - y.col(s)).squaredNorm();
  }
  return std::sqrt(sq / static_cast<double>(y.size()));
}

TEST(FaceNetwork, LearnsABentMapBetterThanALine) {
  const Eigen::MatrixXd x = inputs(60, 1), y = outputs(x), test_x = inputs(200, 2), test_y = outputs(test_x);
  FaceNetwork net;
  const auto report = net.fit(x, y);
  EXPECT_EQ(report.samples, 60u);
  EXPECT_EQ(net.inputs(), 6);
  EXPECT_EQ(net.outputs(), 3);
  const double network = rms(net, test_x, test_y);
  // The best straight line (least squares with an intercept) on the same samples.
  Eigen::MatrixXd a(x.cols(), 7);
  a << x.transpose(), Eigen::VectorXd::Ones(x.cols());
  const Eigen::MatrixXd coefficients = a.colPivHouseholderQr().solve(y.transpose());
  Eigen::MatrixXd b(test_x.cols(), 7);
  b << test_x.transpose(), Eigen::VectorXd::Ones(test_x.cols());
  const double line =
      std::sqrt((b * coefficients - test_y.transpose()).squaredNorm() / static_cast<double>(test_y.size()));
  EXPECT_LT(network, 0.6 * line) << "network " << network << ", line " << line;
  EXPECT_LT(network, 0.1);
}

TEST(FaceNetwork, TheSameSeedTrainsTheSameNetwork) {
  const Eigen::MatrixXd x = inputs(30, 3), y = outputs(x);
  FaceNetwork a, b;
  (void)a.fit(x, y);
  (void)b.fit(x, y);
  Eigen::VectorXd ya(3), yb(3);
  a.map(x.col(0), ya);
  b.map(x.col(0), yb);
  EXPECT_EQ(ya, yb);
}

TEST(FaceNetwork, BadSamplesAreRefusedAndLeaveItUntrained) {
  FaceNetwork net;
  Eigen::MatrixXd x = inputs(10, 4), y = outputs(x);
  EXPECT_THROW((void)net.fit(x, y.leftCols(9)), selfsim::Error);
  EXPECT_THROW((void)net.fit(x.leftCols(1), y.leftCols(1)), selfsim::Error);
  x(2, 3) = std::nan("");
  EXPECT_THROW((void)net.fit(x, y), selfsim::Error);
  EXPECT_FALSE(net.trained());
}

selfsim::mocap::FaceFrame face(const Eigen::Vector2d& shift, double scale, double roll) {
  selfsim::mocap::FaceFrame f;
  f.names = std::make_shared<std::vector<std::string>>(
      std::vector<std::string>{"nose_tip", "left_eye_inner", "right_eye_inner", "left_mouth_corner", "upper_lip"});
  const std::vector<Eigen::Vector2d> canonical = {{0, 0}, {15, -30}, {-15, -30}, {25, 30}, {0, 22}};
  const Eigen::Rotation2Dd turn(roll);
  for (const auto& p : canonical) f.points.push_back(shift + scale * (turn * p));
  return f;
}

TEST(FaceNetwork, FeaturePointsAreTheSameWhereverTheFaceIsAndHoweverTilted) {
  const std::vector<std::string> mouth = {"left_mouth_corner", "upper_lip"};
  const auto reference = selfsim::mapping::normalised_face_points(face({320, 240}, 1.0, 0.0), mouth);
  const auto moved = selfsim::mapping::normalised_face_points(face({100, 400}, 1.7, 0.4), mouth);
  ASSERT_TRUE(reference && moved);
  EXPECT_TRUE(reference->isApprox(*moved, 1e-12));
  EXPECT_NEAR((*reference)[0], 25.0 / 30.0, 1e-12) << "in eye-corner distances from the nose tip";
  EXPECT_FALSE(selfsim::mapping::normalised_face_points(face({0, 0}, 1, 0), {"left_brow_inner"}).has_value());
}

}  // namespace
