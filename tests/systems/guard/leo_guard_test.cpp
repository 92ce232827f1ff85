// The guard on Leo (configs/robots/leo): neutral pose, self-collisions naming the right
// links, limits, NaN, clamp versus reject, world objects and deliberate contact, events.
#include <gtest/gtest.h>

#include <type_traits>

#include "guard_test_util.hpp"
#include "selfsim/guard/collision_guard.hpp"
#include "selfsim/guard/guarded_command.hpp"

using namespace selfsim;
using namespace selfsim::guard;
using guard_test::leo;

namespace {

Eigen::VectorXd leo_pose(const std::map<std::string, double, std::less<>>& positions) {
  return leo().configuration(positions);
}

std::pair<std::string, std::string> sorted(const Verdict& v) { return std::minmax(v.body_a, v.body_b); }

}  // namespace

// Only the guard can make the command type drivers accept.
static_assert(!std::is_default_constructible_v<GuardedCommand>);
static_assert(!std::is_constructible_v<GuardedCommand, Eigen::VectorXd>);
static_assert(!std::is_constructible_v<GuardedCommand, Eigen::VectorXd, Eigen::VectorXd, double, std::uint64_t, bool>);
static_assert(std::is_copy_constructible_v<GuardedCommand>);

TEST(GuardLeo, NeutralPoseIsCollisionFree) {
  CollisionGuard guard(leo(), guard_test::leo_allowed());
  EXPECT_TRUE(guard.check_pose(leo().neutral_configuration()).ok());
  EXPECT_TRUE(guard.start(leo().neutral_configuration()).ok());
}

TEST(GuardLeo, AdjacentPairsLookThroughLinksWithoutGeometry) {
  const AllowedCollisions adjacent = adjacent_pairs(leo());
  EXPECT_TRUE(adjacent.contains("torso", "right_shoulder_roll_link"));  // via right_shoulder_pitch_link
  EXPECT_TRUE(adjacent.contains("right_hand", "right_thumb"));          // via right_thumb_base
  EXPECT_TRUE(adjacent.contains("neck", "head"));                       // via neck_roll_link
  EXPECT_TRUE(adjacent.contains("hips", "torso"));
  EXPECT_FALSE(adjacent.contains("torso", "right_upper_arm"));
  EXPECT_FALSE(adjacent.contains("right_hand", "left_hand"));
}

TEST(GuardLeo, RightHandIntoTorsoNamesThem) {
  CollisionGuard guard(leo(), guard_test::leo_allowed());
  const Eigen::VectorXd q = leo_pose(
      {{"right_shoulder_pitch", 0.3}, {"right_shoulder_yaw", 0.8}, {"right_elbow", 2.3}, {"right_wrist_pitch", 1.2}});
  // True contact: the hand is 3.8 cm deep in the torso.
  const Verdict v = guard.check_pose(q, 0.0);
  ASSERT_EQ(v.kind, VerdictKind::SelfCollision) << v.str();
  EXPECT_EQ(sorted(v), std::make_pair(std::string("right_hand"), std::string("torso")));
  EXPECT_NEAR(v.distance, -0.038, 0.002);
  // With the margin the forearm, 4 mm from the torso, is named first; both are listed.
  const Verdict m = guard.check_pose(q);
  ASSERT_EQ(m.kind, VerdictKind::SelfCollision) << m.str();
  EXPECT_EQ(std::min(m.body_a, m.body_b), "right_forearm");
  bool hand = false;
  for (const auto& c : guard.contacts(q, guard.options().margin)) {
    const auto& b = guard.bodies();
    hand |=
        std::minmax(b[c.body_a].name, b[c.body_b].name) == std::minmax(std::string("right_hand"), std::string("torso"));
  }
  EXPECT_TRUE(hand);
  EXPECT_EQ(v.str(), "self_collision " + v.body_a + " " + v.body_b);
}

TEST(GuardLeo, HandsIntoEachOtherNamesThem) {
  CollisionGuard guard(leo(), guard_test::leo_allowed());
  const Verdict v = guard.check_pose(leo_pose({{"right_shoulder_pitch", 1.2},
                                               {"right_shoulder_yaw", 1.0},
                                               {"right_elbow", 1.3},
                                               {"left_shoulder_pitch", 1.2},
                                               {"left_shoulder_yaw", 1.0},
                                               {"left_elbow", 1.3}}));
  ASSERT_EQ(v.kind, VerdictKind::SelfCollision) << v.str();
  EXPECT_EQ(sorted(v), std::make_pair(std::string("left_hand"), std::string("right_hand")));
}

TEST(GuardLeo, LimitViolationNamesTheJoint) {
  CollisionGuard guard(leo(), guard_test::leo_allowed());
  const Verdict v = guard.check_pose(leo_pose({{"right_elbow", 2.5}}));
  ASSERT_EQ(v.kind, VerdictKind::Limit);
  EXPECT_EQ(v.joint, "right_elbow");
  EXPECT_DOUBLE_EQ(v.value, 2.5);
  EXPECT_DOUBLE_EQ(v.bound, 2.3);
  EXPECT_EQ(v.str(), "limit right_elbow");
  const Verdict low = guard.check_pose(leo_pose({{"torso_pitch", -0.3}}));
  EXPECT_EQ(low.str(), "limit torso_pitch");
  EXPECT_DOUBLE_EQ(low.bound, -0.25);
}

TEST(GuardLeo, NanIsRejectedNeverCrashes) {
  CollisionGuard guard(leo(), guard_test::leo_allowed());
  Eigen::VectorXd q = leo().neutral_configuration();
  q[static_cast<Eigen::Index>(leo().dof_index("left_elbow"))] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(guard.check_pose(q).str(), "nan left_elbow");
  ASSERT_TRUE(guard.start(leo().neutral_configuration()).ok());
  const GuardDecision d = guard.submit(q, 0.01);
  EXPECT_FALSE(d.approved());
  EXPECT_EQ(d.verdict.str(), "nan left_elbow");
  EXPECT_TRUE(d.command.is_hold());
  EXPECT_EQ(d.command.positions(), leo().neutral_configuration());
  q[static_cast<Eigen::Index>(leo().dof_index("left_elbow"))] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(guard.submit(q, 0.01).verdict.str(), "nan left_elbow");
  EXPECT_EQ(guard.submit(leo().neutral_configuration(), std::nan("")).verdict.str(), "nan dt");
  EXPECT_EQ(guard.submit(leo().neutral_configuration(), 0.0).verdict.str(), "nan dt");
  EXPECT_THROW((void)guard.submit(Eigen::VectorXd::Zero(3), 0.01), GuardError);
}

TEST(GuardLeo, RejectPolicyRefusesLimitsAndVelocity) {
  CollisionGuard guard(leo(), guard_test::leo_allowed());
  ASSERT_TRUE(guard.start(leo().neutral_configuration()).ok());
  // right_elbow: velocity 2.5 rad/s; 0.1 rad in 0.01 s is 10 rad/s.
  const GuardDecision fast = guard.submit(leo_pose({{"right_elbow", 0.1}}), 0.01);
  EXPECT_EQ(fast.verdict.kind, VerdictKind::Velocity);
  EXPECT_EQ(fast.verdict.joint, "right_elbow");
  EXPECT_NEAR(fast.verdict.value, 10.0, 1e-9);
  EXPECT_DOUBLE_EQ(fast.verdict.bound, 2.5);
  const GuardDecision slow = guard.submit(leo_pose({{"right_elbow", 0.02}}), 0.01);
  EXPECT_TRUE(slow.approved()) << slow.verdict.str();
  EXPECT_FALSE(slow.clamped);
  EXPECT_EQ(slow.command.positions(), leo_pose({{"right_elbow", 0.02}}));
  EXPECT_EQ(slow.command.previous(), leo().neutral_configuration());
  const GuardDecision out = guard.submit(leo_pose({{"right_elbow", -0.01}}), 0.01);
  EXPECT_EQ(out.verdict.str(), "limit right_elbow");
  EXPECT_EQ(out.command.positions(), leo_pose({{"right_elbow", 0.02}}));  // holds the last safe pose
}

TEST(GuardLeo, ClampPolicyClampsLimitsButNeverCollisions) {
  GuardOptions options;
  options.limits = LimitPolicy::Clamp;
  CollisionGuard guard(leo(), guard_test::leo_allowed(), options);
  ASSERT_TRUE(guard.start(leo().neutral_configuration()).ok());
  const GuardDecision d = guard.submit(leo_pose({{"right_elbow", -0.5}}), 0.01);
  EXPECT_TRUE(d.approved());
  EXPECT_TRUE(d.clamped);
  EXPECT_DOUBLE_EQ(d.command.positions()[static_cast<Eigen::Index>(leo().dof_index("right_elbow"))], 0.0);
  const GuardDecision v = guard.submit(leo_pose({{"right_elbow", 1.0}}), 0.01);
  EXPECT_TRUE(v.approved());
  EXPECT_TRUE(v.clamped);
  EXPECT_NEAR(v.command.positions()[static_cast<Eigen::Index>(leo().dof_index("right_elbow"))], 0.025, 1e-12);
  // A collision is rejected whatever the policy: walk the hand into the torso slowly.
  const Eigen::VectorXd goal = leo_pose(
      {{"right_shoulder_pitch", 0.3}, {"right_shoulder_yaw", 0.8}, {"right_elbow", 2.3}, {"right_wrist_pitch", 1.2}});
  bool rejected = false;
  for (int i = 0; i < 400 && !rejected; ++i) {
    const GuardDecision step = guard.submit(goal, 0.01);
    if (!step.approved()) {
      rejected = true;
      EXPECT_EQ(step.verdict.kind, VerdictKind::SelfCollision);
      EXPECT_TRUE(step.command.is_hold());
    }
  }
  EXPECT_TRUE(rejected);
  EXPECT_TRUE(guard.check_pose(guard.last_safe()).ok());
}

TEST(GuardLeo, WorldObjectsAndDeliberateContact) {
  CollisionGuard guard(leo(), guard_test::leo_allowed());
  // The right index fingertip, reaching over the table.
  const Eigen::VectorXd reach =
      leo_pose({{"torso_pitch", 0.2}, {"right_shoulder_pitch", 0.4354}, {"right_elbow", 0.6}});
  const Eigen::Vector3d tip = leo().link_pose(reach, "right_fingertip").translation();
  WorldObject button{"button", robot::Cylinder{0.02, 0.01},
                     Eigen::Isometry3d(Eigen::Translation3d(tip.x(), tip.y(), tip.z() - 0.004)), 0.005};
  guard.add_object(button);
  const Verdict v = guard.check_pose(reach);
  ASSERT_EQ(v.kind, VerdictKind::WorldCollision) << v.str();
  EXPECT_EQ(v.body_b, "button");
  EXPECT_EQ(v.str(), "world_collision " + v.body_a + " button");
  // A press needs that contact: allow it for the fingertip's links.
  guard.allow_contact("right_index_finger_distal", "button");
  guard.allow_contact("right_index_finger", "button");
  const Verdict allowed = guard.check_pose(reach);
  if (!allowed.ok()) {
    EXPECT_NE(allowed.body_a, "right_index_finger_distal");
    EXPECT_NE(allowed.body_a, "right_index_finger");
  }
  // The human's hand as an obstacle with a 3 cm margin, moved in front of the chest.
  guard.add_object({"human_hand", robot::Sphere{0.04}, Eigen::Isometry3d(Eigen::Translation3d(1.0, 0, 0.3)), 0.03});
  ASSERT_TRUE(guard.start(leo().neutral_configuration()).ok());
  EXPECT_TRUE(guard.submit(leo().neutral_configuration(), 0.01).approved());
  guard.set_object_pose("human_hand", Eigen::Isometry3d(Eigen::Translation3d(0.12, 0, 0.3)));
  const GuardDecision d = guard.submit(leo().neutral_configuration(), 0.01);
  EXPECT_EQ(d.verdict.kind, VerdictKind::WorldCollision);
  EXPECT_EQ(d.verdict.body_b, "human_hand");
  guard.set_object_pose("human_hand", Eigen::Isometry3d(Eigen::Translation3d(1.0, 0, 0.3)));
  EXPECT_TRUE(guard.submit(leo().neutral_configuration(), 0.01).approved());
  EXPECT_THROW(guard.set_object_pose("human_hnd", Eigen::Isometry3d::Identity()), GuardError);
  EXPECT_THROW(guard.add_object(button), GuardError);
  EXPECT_THROW(guard.allow_contact("no_such_link", "button"), Error);
}

TEST(GuardLeo, RejectedEventNamesTheReason) {
  const Verdict v = Verdict::make_collision(VerdictKind::SelfCollision, "right_hand", "torso", -0.01, 0.005, 0.5);
  const nlohmann::json j = guard_rejected_payload(v, 42);
  EXPECT_EQ(j["reason"], "self_collision");
  EXPECT_EQ(j["link_a"], "right_hand");
  EXPECT_EQ(j["link_b"], "torso");
  EXPECT_EQ(j["sequence"], 42);
  EXPECT_EQ(j["text"], "self_collision right_hand torso");
  EXPECT_EQ(Verdict::make_limit("jaw", 0.6, 0.5).to_json()["joint"], "jaw");
  EXPECT_STREQ(kGuardRejectedEvent, "guard_rejected");
}
