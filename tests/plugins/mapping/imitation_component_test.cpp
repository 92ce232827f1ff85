// motor.imitate on Leo: the targets it gives the guard move toward the person's mapped pose
// no faster than the speed allows, only in the joints the map drives; a refusal puts them
// at the guard's last safe pose and holds the joints behind the link it names while the
// other arm goes on following.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../../support/component_rig.hpp"
#include "../../support/events.hpp"
#include "selfsim/guard/guard_report.hpp"
#include "selfsim/mapping/other_body.hpp"
#include "selfsim/motor_system/joint_targets.hpp"
#include "selfsim/robot/joint_state.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace {

using selfsim::RobotModelRef;
using selfsim::test_support::ComponentRig;
using ::testing::HasSubstr;

const std::string kPlugin = std::string(SELFSIM_PLUGIN_DIR) + "/selfsim_mapping.so";
const std::string kLeo = std::string(SELFSIM_SOURCE_DIR) + "/configs/robots/leo/leo.urdf";
constexpr double kDt = 0.01;

const selfsim::robot::RobotModel& leo() {
  static const auto model = selfsim::robot::RobotModel::load(kLeo);
  return model;
}
Eigen::Index dof(const char* joint) { return static_cast<Eigen::Index>(leo().dof_index(joint)); }

// The person with both arms raised, as a body map that drives the arms gives it.
selfsim::mapping::OtherJointState person() {
  selfsim::mapping::OtherJointState p;
  p.positions = leo().neutral_configuration();
  p.mapped.assign(leo().dof(), 0);
  for (const char* j : {"right_shoulder_pitch", "right_elbow", "left_shoulder_pitch", "left_elbow"}) {
    p.positions[dof(j)] = 1.0;
    p.mapped[static_cast<std::size_t>(dof(j))] = 1;
  }
  p.positions[dof("neck_yaw")] = 0.5;  // not mapped this frame: not followed
  return p;
}

TEST(ImitationComponent, FollowsTheMappedJointsNoFasterThanItsSpeed) {
  ComponentRig rig(kPlugin, "motor.imitate", {{"speed", 0.5}, {"smoothing_s", 0.0}}, "imitate",
                   RobotModelRef{kLeo, {}});
  auto in = rig.produce<selfsim::mapping::OtherJointState>("human.joint_state");
  auto out = rig.consume<selfsim::motor_system::JointTargets>("motor.targets");
  rig.start();
  Eigen::VectorXd last = leo().neutral_configuration();
  for (std::uint64_t k = 0; k < 300; ++k) {
    rig.tick(k, kDt, [&] { in.publish(person()); });
    const auto& t = *out.latest();
    EXPECT_EQ(t.sequence, k + 1);
    const Eigen::VectorXd step = (t.positions - last).cwiseAbs();
    EXPECT_LE((step.array() - 0.5 * leo().velocity_limits().array() * kDt).maxCoeff(), 1e-12) << "tick " << k;
    last = t.positions;
  }
  EXPECT_NEAR(last[dof("right_shoulder_pitch")], 1.0, 1e-9) << "reached within 3 s";
  EXPECT_NEAR(last[dof("left_elbow")], 1.0, 1e-9);
  EXPECT_EQ(last[dof("neck_yaw")], leo().neutral_configuration()[dof("neck_yaw")]) << "not mapped: not followed";
  EXPECT_EQ(selfsim::test_support::of_type(rig.events(), "imitation_started").size(), 1u);
}

TEST(ImitationComponent, ARefusalHoldsTheArmBehindTheNamedLinkAndTheOtherArmFollows) {
  ComponentRig rig(kPlugin, "motor.imitate", {{"speed", 1.0}, {"smoothing_s", 0.0}, {"retry_s", 0.5}}, "imitate",
                   RobotModelRef{kLeo, {}});
  auto in = rig.produce<selfsim::mapping::OtherJointState>("human.joint_state");
  auto reports = rig.produce<selfsim::guard::GuardReport>("guard.reports");
  auto out = rig.consume<selfsim::motor_system::JointTargets>("motor.targets");
  rig.start();
  rig.tick(0, kDt, [&] { in.publish(person()); });
  const Eigen::VectorXd safe = leo().neutral_configuration();
  rig.tick(1, kDt, [&] {
    in.publish(person());
    reports.publish({out.latest()->sequence, false, "world_collision right_fingertip table", safe});
  });
  for (std::uint64_t k = 2; k < 40; ++k) rig.tick(k, kDt, [&] { in.publish(person()); });
  const Eigen::VectorXd held = out.latest()->positions;
  EXPECT_EQ(held[dof("right_shoulder_pitch")], safe[dof("right_shoulder_pitch")]) << "held at the safe pose";
  EXPECT_EQ(held[dof("right_elbow")], safe[dof("right_elbow")]);
  EXPECT_GT(held[dof("left_shoulder_pitch")], safe[dof("left_shoulder_pitch")] + 0.3) << "the left arm follows";
  for (std::uint64_t k = 40; k < 120; ++k) rig.tick(k, kDt, [&] { in.publish(person()); });
  EXPECT_GT(out.latest()->positions[dof("right_shoulder_pitch")], 0.5) << "and after retry_s the right arm tries again";
  const auto refused = selfsim::test_support::of_type(rig.events(), "imitation_refused");
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_THAT(refused[0].payload["reason"].get<std::string>(), HasSubstr("right_fingertip"));
}

TEST(ImitationComponent, AJointLeoLacksIsRefused) {
  try {
    ComponentRig rig(kPlugin, "motor.imitate", {{"joints", std::vector<std::string>{"right_elbw"}}}, "imitate",
                     RobotModelRef{kLeo, {}});
    FAIL() << "a joint Leo lacks";
  } catch (const selfsim::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("'right_elbw'"));
  }
}

}  // namespace
