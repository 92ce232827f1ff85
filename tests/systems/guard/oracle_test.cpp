// The guard against shapes whose distances are known analytically (data/oracle.urdf):
// a 0.2 m box (wall) at the origin, a 0.1 m cube mesh (slider) on a prismatic joint along
// x, so their gap is slide - 0.15; a sphere (arm) swinging on a circle of radius 0.5.
#include <gtest/gtest.h>

#include <numbers>

#include "guard_test_util.hpp"
#include "selfsim/guard/collision_guard.hpp"

using namespace selfsim;
using namespace selfsim::guard;

namespace {

const robot::RobotModel& oracle() {
  static const robot::RobotModel model = robot::RobotModel::load(guard_test::data("oracle.urdf"));
  return model;
}

Eigen::VectorXd pose(double slide, double swing = 0.0, double lift = 0.0) {
  return oracle().configuration({{"slide", slide}, {"swing", swing}, {"lift", lift}});
}

GuardOptions margin(double m) {
  GuardOptions o;
  o.margin = m;
  return o;
}

}  // namespace

TEST(GuardOracle, BoxAgainstCubeMeshDistanceIsExact) {
  CollisionGuard guard(oracle(), AllowedCollisions{}, margin(0.0));
  for (double x : {0.16, 0.2, 0.35, 0.6}) {
    const auto closest = guard.closest_pair(pose(x));
    EXPECT_NEAR(closest.distance, x - 0.15, 1e-6) << "slide " << x;
  }
}

TEST(GuardOracle, PenetrationDepthIsExact) {
  CollisionGuard guard(oracle(), AllowedCollisions{}, margin(0.0));
  for (double x : {0.149, 0.14, 0.12, 0.1}) {
    const Verdict v = guard.check_pose(pose(x));
    ASSERT_EQ(v.kind, VerdictKind::SelfCollision) << "slide " << x;
    EXPECT_EQ(std::min(v.body_a, v.body_b), "slider");
    EXPECT_EQ(std::max(v.body_a, v.body_b), "wall");
    EXPECT_NEAR(v.distance, x - 0.15, 1e-6) << "slide " << x;
  }
}

TEST(GuardOracle, MarginIsHonouredExactly) {
  CollisionGuard guard(oracle(), AllowedCollisions{}, margin(0.01));
  EXPECT_TRUE(guard.check_pose(pose(0.1601)).ok());       // gap 10.1 mm
  EXPECT_FALSE(guard.check_pose(pose(0.1599)).ok());      // gap 9.9 mm
  EXPECT_TRUE(guard.check_pose(pose(0.1599), 0.0).ok());  // true contact only
  // No hidden inflation: at margin 0 a gap of 0.1 mm is free.
  CollisionGuard exact(oracle(), AllowedCollisions{}, margin(0.0));
  EXPECT_TRUE(exact.check_pose(pose(0.1501)).ok());
  EXPECT_FALSE(exact.check_pose(pose(0.1499)).ok());
}

TEST(GuardOracle, SphereAgainstWorldBox) {
  CollisionGuard guard(oracle(), AllowedCollisions{}, margin(0.0));
  // The arm's sphere is at (0.5, 0, 1) at swing 0. A box of edge 0.1 centred at
  // (0.5, 0, 1 + z) has a gap of z - 0.1 to it.
  WorldObject box{"block", robot::Box{Eigen::Vector3d::Constant(0.1)},
                  Eigen::Isometry3d(Eigen::Translation3d(0.5, 0, 1.2)), 0.0};
  guard.add_object(box);
  EXPECT_NEAR(guard.closest_pair(pose(0.5)).distance, 0.1, 1e-6);
  guard.set_object_pose("block", Eigen::Isometry3d(Eigen::Translation3d(0.5, 0, 1.09)));
  const Verdict v = guard.check_pose(pose(0.5));
  ASSERT_EQ(v.kind, VerdictKind::WorldCollision);
  EXPECT_EQ(v.body_a, "arm");
  EXPECT_EQ(v.body_b, "block");
  EXPECT_NEAR(v.distance, -0.01, 1e-6);
  guard.remove_object("block");
  EXPECT_TRUE(guard.check_pose(pose(0.5)).ok());
  EXPECT_THROW(guard.remove_object("block"), GuardError);
}

TEST(GuardOracle, CylinderPrimitive) {
  CollisionGuard guard(oracle(), AllowedCollisions{}, margin(0.0));
  // post: cylinder r 0.03, length 0.2, axis z, centred at (0, -0.6, 0.3 + lift).
  WorldObject ball{"ball", robot::Sphere{0.05}, Eigen::Isometry3d(Eigen::Translation3d(0.1, -0.6, 0.3)), 0.0};
  guard.add_object(ball);
  EXPECT_NEAR(guard.closest_pair(pose(0.5)).distance, 0.1 - 0.03 - 0.05, 1e-6);
  // Above the cylinder's top cap (0.4): the sphere at z = 0.5 + 0.06 over the axis.
  guard.set_object_pose("ball", Eigen::Isometry3d(Eigen::Translation3d(0, -0.6, 0.46)));
  EXPECT_NEAR(guard.closest_pair(pose(0.5)).distance, 0.01, 1e-6);
  EXPECT_NEAR(guard.closest_pair(pose(0.5, 0, 0.05)).distance, -0.04, 1e-5);
}

TEST(GuardOracle, MotionCatchesFastSwingThroughObstacle) {
  GuardOptions options = margin(0.005);
  options.world_margin = 0.01;
  CollisionGuard guard(oracle(), AllowedCollisions{}, options);
  // An obstacle at (0, 0.5, 1): the arm's sphere passes through it at swing = pi / 2.
  guard.add_object(
      {"obstacle", robot::Box{Eigen::Vector3d::Constant(0.1)}, Eigen::Isometry3d(Eigen::Translation3d(0, 0.5, 1)), -1});
  const Eigen::VectorXd q0 = pose(0.5, 0.0), q1 = pose(0.5, 3.1);
  EXPECT_TRUE(guard.check_pose(q0).ok());
  EXPECT_TRUE(guard.check_pose(q1).ok());
  const Verdict v = guard.check_motion(q0, q1);
  ASSERT_EQ(v.kind, VerdictKind::WorldCollision) << v.str();
  EXPECT_EQ(v.body_a, "arm");
  EXPECT_EQ(v.body_b, "obstacle");
  EXPECT_GT(v.fraction, 0.3);
  EXPECT_LT(v.fraction, 0.7);
  // The same swing in one command (velocity checks off: a single fast tick).
  options.check_velocity = false;
  CollisionGuard stream(oracle(), AllowedCollisions{}, options);
  stream.add_object(
      {"obstacle", robot::Box{Eigen::Vector3d::Constant(0.1)}, Eigen::Isometry3d(Eigen::Translation3d(0, 0.5, 1)), -1});
  ASSERT_TRUE(stream.start(q0).ok());
  const GuardDecision d = stream.submit(q1, 0.01);
  EXPECT_FALSE(d.approved());
  EXPECT_EQ(d.verdict.kind, VerdictKind::WorldCollision);
  EXPECT_TRUE(d.command.is_hold());
  EXPECT_EQ(d.command.positions(), q0);
  // Swinging the other way round misses it.
  const GuardDecision back = stream.submit(pose(0.5, -3.1), 0.01);
  EXPECT_TRUE(back.approved()) << back.verdict.str();
}

TEST(GuardOracle, MotionNeverComesCloserThanMarginMinusTolerance) {
  // Dense check of the soundness claim: along every approved motion the true distance
  // stays above margin - tolerance.
  GuardOptions options = margin(0.01);
  CollisionGuard guard(oracle(), AllowedCollisions{}, options);
  CollisionGuard probe(oracle(), AllowedCollisions{}, margin(0.0));
  for (double x0 : {0.3, 0.6}) {
    for (double x1 : {0.1, 0.159, 0.165, 0.2}) {
      const Eigen::VectorXd q0 = pose(x0), q1 = pose(x1);
      const Verdict v = guard.check_motion(q0, q1);
      if (!v.ok()) continue;
      for (int i = 0; i <= 200; ++i) {
        const double s = i / 200.0;
        EXPECT_GT(probe.closest_pair(q0 + s * (q1 - q0)).distance, 0.01 - 0.005 - 1e-9);
      }
      EXPECT_GT(probe.closest_pair(q1).distance, 0.01);
    }
  }
}
