// The virtual human's body: its skeleton's rotation orders, the arm's inverse kinematics
// against the BVH skeleton's forward kinematics, and reach limits.
#include <gtest/gtest.h>

#include <random>

#include "body.hpp"

namespace selfsim::virtual_human {
namespace {

TEST(EulerAngles, RecoverEveryOrderTheSkeletonUses) {
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> angle(-1.4, 1.4);
  for (const std::string order : {"ZXY", "XZY", "XYZ", "YXZ", "ZYX", "YZX"}) {
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector3d a(angle(random), angle(random), angle(random));
      const auto axis = [&](char c) {
        return c == 'X' ? Eigen::Vector3d::UnitX() : c == 'Y' ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
      };
      const Eigen::Matrix3d r = (Eigen::AngleAxisd(a[0], axis(order[0])) * Eigen::AngleAxisd(a[1], axis(order[1])) *
                                 Eigen::AngleAxisd(a[2], axis(order[2])))
                                    .toRotationMatrix();
      EXPECT_LT((euler_angles(r, order) - a).norm(), 1e-9) << order;
    }
  }
}

TEST(Body, SkeletonHasPerJointRotationOrders) {
  const Body body{BodyProportions{}};
  const auto& joints = body.skeleton().joints();
  ASSERT_EQ(joints.size(), 9u);
  EXPECT_EQ(joints[0].name, "hips");
  EXPECT_EQ(joints[0].channels.size(), 6u);
  EXPECT_EQ(joints[*body.skeleton().find_joint("right_shoulder")].rotation_order(), "XZY");
  EXPECT_EQ(joints[*body.skeleton().find_joint("right_elbow")].rotation_order(), "XYZ");
  EXPECT_EQ(body.channel_count(), 6u + 8u * 3u);
  EXPECT_TRUE(body.channel("right_elbow.Xrotation"));
}

TEST(Body, ReachPutsTheHandWhereAsked) {
  const Body body{BodyProportions{}};
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> x(0.25, 0.85), y(-0.30, 0.30), z(0.03, 0.35);
  int reached = 0;
  for (int k = 0; k < 200; ++k) {
    const HandPose target = HandPose::facing(Eigen::Vector3d(x(random), y(random), z(random)),
                                             Eigen::Vector3d(-1, 0.2 * (k % 3 - 1), -0.1), Eigen::Vector3d(0, 0, 1));
    const auto values = body.reach(target, body.neutral());
    if (!values) continue;
    ++reached;
    const Segments s = body.segments(*values);
    EXPECT_LT((s.right_hand.palm - target.palm).norm(), 1e-9) << k;
    EXPECT_LT((s.right_hand.axes - target.axes).norm(), 1e-9) << k;
    EXPECT_NEAR((s.right_elbow - s.right_shoulder).norm(), body.proportions().upper_arm, 1e-9);
    EXPECT_NEAR((s.right_wrist - s.right_elbow).norm(), body.proportions().forearm, 1e-9);
    EXPECT_LT(s.right_elbow.z(), s.right_shoulder.z() + 0.05) << "the elbow stays low, as a person's does";
  }
  EXPECT_GT(reached, 190) << "the whole table top near the person is within reach";
}

TEST(Body, LeansOnlyWhenTheArmIsNotLongEnough) {
  const Body body{BodyProportions{}};
  const std::size_t lean = *body.channel("hips.Xrotation");
  const auto near = body.reach(HandPose::facing({0.80, 0.15, 0.11}, {-1, 0, 0}, {0, 0, 1}), body.neutral());
  const auto far = body.reach(HandPose::facing({0.30, -0.05, 0.04}, {-1, 0, 0}, {0, 0, 1}), body.neutral());
  ASSERT_TRUE(near && far);
  EXPECT_NEAR((*near)[lean], 0.0, 1e-9);
  EXPECT_GT((*far)[lean], 10.0) << "reaching across the table bends the torso forward (degrees)";
}

TEST(Body, RefusesWhatItCannotReach) {
  const Body body{BodyProportions{}};
  EXPECT_FALSE(body.reach(HandPose::facing({-0.30, 0.0, 0.05}, {-1, 0, 0}, {0, 0, 1}), body.neutral()));
  BodyProportions bad;
  bad.upper_arm = -0.1;
  EXPECT_THROW(Body{bad}, Error);
}

TEST(Body, NeutralStandsWhereItIsTold) {
  BodyProportions p;
  p.stand_at = {1.1, 0.2};
  const Body body{p};
  const Segments s = body.segments(body.neutral());
  EXPECT_LT((s.hips - Eigen::Vector3d(1.1, 0.2, p.hip_height)).norm(), 1e-12);
  EXPECT_NEAR(s.right_shoulder.y(), 0.2 + p.shoulder_half_width, 1e-12) << "the person's right is +y, facing the robot";
  EXPECT_GT(s.head.z(), s.right_shoulder.z());
}

}  // namespace
}  // namespace selfsim::virtual_human
