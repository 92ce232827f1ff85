// world.virtual with the pointer robot: a fingertip pushed into a cap toggles the button
// at the press depth and not before, a second press toggles it back, the red button locks
// the blue one, a fast motion presses like a slow one, the human's hand presses too, and
// the events, the state channel, the obstacles and the world view say so.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "harness.hpp"
#include "selfsim/segmentable_actions/world_view.hpp"

namespace selfsim::world_test {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// Cap tops at rest (buttons_world()).
const Eigen::Vector3d kGreen(0.36, -0.30, 0.03);
const Eigen::Vector3d kBlue(0.34, -0.17, 0.03);
const Eigen::Vector3d kRed(0.27, -0.06, 0.03);

struct Pressing : ::testing::Test {
  Pressing() : h(write("buttons.yaml", buttons_world()), pointer_urdf()) {}

  // Puts the fingertip `depth` below the cap top at rest of the button at `top`.
  void push(const Eigen::Vector3d& top, double depth) { h.finger_step(top.x(), top.y(), top.z() - depth); }
  void hover(const Eigen::Vector3d& top) { h.finger_step(top.x(), top.y(), top.z() + 0.03); }
  // Down and back up: one press.
  void press(const Eigen::Vector3d& top) {
    hover(top);
    push(top, 0.008);
    hover(top);
  }

  WorldHarness h;
};

TEST_F(Pressing, TogglesAtThePressDepthAndNotBefore) {
  hover(kGreen);
  push(kGreen, 0.003);
  EXPECT_NEAR(h.button("green").depth, 0.003, 1e-5);  // the cap follows the fingertip down
  push(kGreen, 0.0059);
  EXPECT_NEAR(h.button("green").depth, 0.0059, 1e-5);
  EXPECT_FALSE(h.button("green").on);
  EXPECT_TRUE(h.events.of("button_toggled").empty());

  push(kGreen, 0.0061);
  EXPECT_TRUE(h.button("green").on);
  const auto toggled = h.events.of("button_toggled");
  ASSERT_EQ(toggled.size(), 1u);
  EXPECT_EQ(toggled[0].payload["button"], "green");
  EXPECT_EQ(toggled[0].payload["on"], true);
  EXPECT_EQ(toggled[0].payload["by"], "right_fingertip");
  EXPECT_EQ(toggled[0].payload["agent"], "robot");
  EXPECT_EQ(toggled[0].source, "world");

  // Held down, and pushed to the bottom: still one press; the cap stops at its travel.
  push(kGreen, 0.009);
  push(kGreen, 0.02);
  EXPECT_DOUBLE_EQ(h.button("green").depth, 0.010);
  EXPECT_EQ(h.events.of("button_toggled").size(), 1u);
  hover(kGreen);
  EXPECT_EQ(h.button("green").depth, 0.0);  // released: back at rest
  EXPECT_TRUE(h.button("green").on);
  EXPECT_FALSE(h.button("blue").on);
  EXPECT_FALSE(h.button("red").on);
}

TEST_F(Pressing, ASecondPressTogglesBackOnlyAfterTheCapCameBackAboveTheReleaseDepth) {
  press(kGreen);
  ASSERT_TRUE(h.button("green").on);
  push(kGreen, 0.008);
  EXPECT_FALSE(h.button("green").on);

  push(kGreen, 0.004);  // back up, but not above the release depth: not re-armed
  push(kGreen, 0.008);
  EXPECT_FALSE(h.button("green").on);
  push(kGreen, 0.002);  // above it: re-armed
  push(kGreen, 0.008);
  EXPECT_TRUE(h.button("green").on);
  std::vector<bool> states;
  for (const auto& e : h.events.of("button_toggled")) states.push_back(e.payload["on"]);
  EXPECT_THAT(states, ElementsAre(true, false, true));
}

TEST_F(Pressing, TheRedButtonLocksTheBlueOneUntilItIsPressedAgain) {
  press(kRed);
  ASSERT_TRUE(h.button("red").on);
  EXPECT_TRUE(h.button("blue").locked);
  auto lock = h.events.of("button_lock_changed");
  ASSERT_EQ(lock.size(), 1u);
  EXPECT_EQ(lock[0].payload["button"], "blue");
  EXPECT_EQ(lock[0].payload["locked"], true);
  EXPECT_EQ(lock[0].payload["lock"], "red");

  // Blue does not move or toggle, however long it is pushed; the attempt is reported once.
  hover(kBlue);
  push(kBlue, 0.008);
  push(kBlue, 0.009);
  push(kBlue, 0.008);
  EXPECT_EQ(h.button("blue").depth, 0.0);
  EXPECT_FALSE(h.button("blue").on);
  EXPECT_EQ(h.events.of("button_toggled").size(), 1u);  // red's only
  auto blocked = h.events.of("button_blocked");
  ASSERT_EQ(blocked.size(), 1u);
  EXPECT_EQ(blocked[0].payload["button"], "blue");
  EXPECT_EQ(blocked[0].payload["locked_by"], "red");
  EXPECT_EQ(blocked[0].payload["by"], "right_fingertip");
  hover(kBlue);
  push(kBlue, 0.008);  // a second attempt
  EXPECT_EQ(h.events.of("button_blocked").size(), 2u);
  hover(kBlue);

  press(kRed);  // red off: blue is free
  EXPECT_FALSE(h.button("red").on);
  EXPECT_FALSE(h.button("blue").locked);
  lock = h.events.of("button_lock_changed");
  ASSERT_EQ(lock.size(), 2u);
  EXPECT_EQ(lock[1].payload["locked"], false);

  press(kBlue);
  EXPECT_TRUE(h.button("blue").on);
}

TEST_F(Pressing, AFastMotionThroughTheCapPressesLikeASlowOne) {
  // Straight down from 4 cm above the cap to 1.5 cm into the button and back, in as few as
  // one step each way: one press at any rate.
  for (int steps : {1, 2, 7, 40}) {
    SCOPED_TRACE(steps);
    WorldHarness w(write("buttons.yaml", buttons_world()), pointer_urdf());
    auto go = [&](double from, double to) {
      for (int i = 1; i <= steps; ++i) {
        const double z = from + (to - from) * i / steps;
        w.finger_step(kGreen.x(), kGreen.y(), z);
      }
    };
    go(kGreen.z() + 0.04, kGreen.z() - 0.015);
    EXPECT_TRUE(w.button("green").on);
    go(kGreen.z() - 0.015, kGreen.z() + 0.04);
    EXPECT_EQ(w.events.of("button_toggled").size(), 1u);
    EXPECT_EQ(w.button("green").depth, 0.0);
  }
}

TEST_F(Pressing, ATouchOnTheCapOrAGrazeBesideItIsNoPress) {
  h.finger_step(kGreen.x(), kGreen.y(), kGreen.z());  // resting on the cap
  EXPECT_LT(h.button("green").depth, 1e-6);
  // Beside the button, down to the table: not over the cap.
  h.finger_step(kGreen.x() + 0.025 + kFingerRadius + 0.001, kGreen.y(), 0.0);
  EXPECT_EQ(h.button("green").depth, 0.0);
  EXPECT_TRUE(h.events.of("button_toggled").empty());
}

TEST_F(Pressing, TheHumansHandPressesToo) {
  EXPECT_THAT(h.world->human_parts(), ElementsAre("hand", "forearm", "upper_arm"));
  // The hand (0.03 thick) over the green button, its palm 8 mm below the cap's top.
  Eigen::Isometry3d hand = Eigen::Isometry3d::Identity();
  hand.translation() = Eigen::Vector3d(kGreen.x(), kGreen.y(), kGreen.z() - 0.008 + 0.015);
  h.world->set_human_part("hand", hand);
  EXPECT_FALSE(h.button("green").on);  // not before the next step
  h.step();
  EXPECT_TRUE(h.button("green").on);
  const auto toggled = h.events.of("button_toggled");
  ASSERT_EQ(toggled.size(), 1u);
  EXPECT_EQ(toggled[0].payload["by"], "hand");
  EXPECT_EQ(toggled[0].payload["agent"], "human");
  EXPECT_TRUE(h.world->state().human[0].pose.isApprox(hand));
}

TEST_F(Pressing, JointsTakeEffectAtTheNextStep) {
  h.finger(kGreen.x(), kGreen.y(), kGreen.z() - 0.008);
  EXPECT_EQ(h.world->state().robot_joints, Eigen::Vector3d::Zero());
  EXPECT_FALSE(h.button("green").on);
  h.step();
  EXPECT_EQ(h.world->state().robot_joints, Eigen::Vector3d(kGreen.x(), kGreen.y(), kGreen.z() - 0.008));
  EXPECT_TRUE(h.button("green").on);
}

TEST_F(Pressing, TheStateChannelAndTheEventsTellWhatHappened) {
  h.step();
  const auto ready = h.events.of("world_ready");
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_EQ(h.events.events.front().type, "world_ready");
  std::vector<std::string> names;
  for (const auto& o : ready[0].payload["objects"]) names.push_back(o["name"]);
  EXPECT_THAT(names, ElementsAre("table", "blue", "green", "red", "human_hand", "human_forearm", "human_upper_arm"));
  EXPECT_EQ(ready[0].payload["objects"][0]["size"], nlohmann::json({0.80, 1.20, 0.04}));
  EXPECT_EQ(ready[0].payload["robot"]["name"], "pointer");
  EXPECT_EQ(ready[0].payload["buttons"][0]["locked_by"], "red");
  EXPECT_EQ(ready[0].payload["buttons"][2]["locks"], "blue");

  press(kRed);
  ASSERT_TRUE(h.state.has_value());
  const world::WorldState& s = *h.state.latest();
  EXPECT_EQ(s.steps, 4u);
  EXPECT_DOUBLE_EQ(s.time, 0.03);
  ASSERT_EQ(s.buttons.size(), 3u);
  EXPECT_EQ(s.buttons[0].id, "blue");  // ascending id
  EXPECT_TRUE(s.button("red")->on);
  EXPECT_TRUE(s.button("blue")->locked);
  EXPECT_EQ(s.button("red")->top, kRed);
  EXPECT_EQ(s.robot_joints.size(), 3);
  EXPECT_EQ(s.human.size(), 3u);
  EXPECT_EQ(h.events.of("world_ready").size(), 1u);  // only at the first step
}

TEST_F(Pressing, ObstaclesKeepTheirNamesAndFollowTheCapsAndTheHuman) {
  const auto before = h.world->obstacles();
  std::vector<std::string> names;
  for (const auto& o : before) names.push_back(o.name);
  EXPECT_THAT(names, ElementsAre("table", "blue", "green", "red", "human_hand", "human_forearm", "human_upper_arm"));
  EXPECT_DOUBLE_EQ(before[0].margin, 0.01);
  EXPECT_DOUBLE_EQ(before[2].margin, 0.01);
  EXPECT_DOUBLE_EQ(before[4].margin, 0.05);
  EXPECT_TRUE(before[0].pose.translation().isApprox(Eigen::Vector3d(0.5, 0, -0.02)));
  const auto& green = std::get<robot::Cylinder>(before[2].shape);
  EXPECT_DOUBLE_EQ(green.radius, 0.025);
  EXPECT_DOUBLE_EQ(green.length, 0.03);  // from the table top to the cap's top
  EXPECT_TRUE(before[2].pose.translation().isApprox(Eigen::Vector3d(0.36, -0.30, 0.015)));

  hover(kGreen);
  push(kGreen, 0.004);
  Eigen::Isometry3d hand = Eigen::Isometry3d::Identity();
  hand.translation() = Eigen::Vector3d(0.7, 0.3, 0.2);
  h.world->set_human_part("hand", hand);
  EXPECT_TRUE(h.world->obstacles()[4].pose.translation().isApprox(Eigen::Vector3d(0.78, 0.15, 0.12)));
  h.step();
  const auto after = h.world->obstacles();
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < after.size(); ++i) EXPECT_EQ(after[i].name, before[i].name);
  const auto& pushed = std::get<robot::Cylinder>(after[2].shape);
  EXPECT_NEAR(pushed.length, 0.026, 1e-5);
  EXPECT_NEAR(after[2].pose.translation().z(), 0.013, 1e-5);
  EXPECT_TRUE(after[4].pose.isApprox(hand));
}

TEST_F(Pressing, UnknownPartsAndBadPosesAreRefused) {
  try {
    h.world->set_human_part("hnad", Eigen::Isometry3d::Identity());
    FAIL() << "no error";
  } catch (const world::WorldError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no human part 'hnad'"));
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'hand'?"));
    EXPECT_THAT(e.what(), HasSubstr("its parts are hand, forearm, upper_arm"));
  }
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = std::nan("");
  EXPECT_THROW(h.world->set_human_part("hand", bad), world::WorldError);
  Eigen::Isometry3d scaled = Eigen::Isometry3d::Identity();
  scaled.linear() *= 2.0;
  EXPECT_THROW(h.world->set_human_part("hand", scaled), world::WorldError);
}

TEST_F(Pressing, NanAndMissingJointsAreRefusedNamingTheJoint) {
  Eigen::VectorXd q(3);
  q << 0.3, std::nan(""), 0.1;
  try {
    h.world->set_robot_joints(q);
    FAIL() << "no error";
  } catch (const world::WorldError& e) {
    EXPECT_THAT(e.what(), HasSubstr("joint 'y' of robot 'pointer'"));
  }
  try {
    h.world->set_robot_joints(Eigen::VectorXd::Zero(2));
    FAIL() << "no error";
  } catch (const world::WorldError& e) {
    EXPECT_THAT(e.what(), HasSubstr("robot 'pointer' has 3 joints, but the virtual world was given 2 positions"));
  }
  h.step();  // the refused joints were not taken
  EXPECT_EQ(h.world->state().robot_joints, Eigen::Vector3d::Zero());
}

TEST_F(Pressing, TheSameInputsGiveTheSameEvents) {
  auto run = [](std::vector<std::string>& lines) {
    WorldHarness w(write("buttons.yaml", buttons_world()), pointer_urdf());
    for (const Eigen::Vector3d& top : {kRed, kBlue, kRed, kBlue, kGreen}) {
      for (double dz : {0.03, 0.01, -0.002, -0.007, -0.012, 0.0, 0.03}) w.finger_step(top.x(), top.y(), top.z() + dz);
    }
    for (const auto& e : w.events.events) lines.push_back(e.to_json_line());
  };
  std::vector<std::string> first, second;
  run(first);
  run(second);
  EXPECT_EQ(first, second);
  EXPECT_EQ(first.size(), 1u + 2 + 1 + 2 + 1 + 1);  // ready; red, lock; blocked; red, unlock; blue; green
}

TEST(VirtualWorldView, SharesTheButtonsAndTheAgentsAsAWorldView) {
  namespace sa = segmentable_actions;
  WorldHarness h(write("buttons.yaml", buttons_world()), pointer_urdf(),
                 {{"world_view", true}, {"robot_base", std::string("x_link")}});
  auto view = h.services.find<sa::WorldView>();
  ASSERT_NE(view, nullptr);
  std::vector<std::string> ids;
  view->visit([&](const sa::WorldObject& o) { ids.push_back(o.id + ":" + o.object_class); });
  EXPECT_THAT(ids, ElementsAre("blue:button", "green:button", "red:lock"));
  const sa::WorldObject* blue = view->find("blue");
  ASSERT_NE(blue, nullptr);
  EXPECT_EQ(blue->relation("lock_of"), std::optional<ObjectRef>(ObjectRef{"red"}));
  EXPECT_FALSE(blue->flag("locked"));
  EXPECT_TRUE(blue->position.isApprox(kBlue));
  EXPECT_FALSE(view->find("green")->relation("lock_of").has_value());

  h.finger_step(kRed.x(), kRed.y(), kRed.z() + 0.02);
  h.finger_step(kRed.x(), kRed.y(), kRed.z() - 0.007);
  EXPECT_TRUE(view->find("red")->flag("lit"));
  EXPECT_TRUE(view->find("blue")->flag("locked"));
  EXPECT_NEAR(view->find("red")->position.z(), kRed.z() - 0.007, 1e-5);
  const auto robot = view->agent(sa::Agent::Robot);
  ASSERT_TRUE(robot.has_value());
  EXPECT_TRUE(robot->hand.isApprox(Eigen::Vector3d(kRed.x(), kRed.y(), kRed.z() - 0.007)));
  EXPECT_TRUE(robot->base.isApprox(Eigen::Vector3d(kRed.x(), 0, 0)));
  EXPECT_DOUBLE_EQ(robot->reach, 0.6);
  const auto human = view->agent(sa::Agent::Human);
  ASSERT_TRUE(human.has_value());
  EXPECT_TRUE(human->hand.isApprox(Eigen::Vector3d(0.78, 0.15, 0.12)));
  EXPECT_TRUE(human->base.isApprox(Eigen::Vector3d(1.16, 0.20, 0.48)));  // the shoulder end of the upper arm
}

TEST(VirtualWorldView, TheLockSaysWhichButtonItLocks) {
  namespace sa = segmentable_actions;
  WorldHarness h(write("buttons.yaml", buttons_world()), pointer_urdf(),
                 {{"world_view", true}, {"robot_base", std::string("x_link")}});
  auto view = h.services.find<sa::WorldView>();
  ASSERT_NE(view, nullptr);
  EXPECT_EQ(view->find("red")->relation("locks"), std::optional<ObjectRef>(ObjectRef{"blue"}));
  EXPECT_FALSE(view->find("blue")->relation("locks").has_value());
  EXPECT_FALSE(view->find("green")->relation("locks").has_value());
}

TEST(VirtualWorldView, KeepsAHistoryAndAnswersForAPastTime) {
  namespace sa = segmentable_actions;
  WorldHarness h(write("buttons.yaml", buttons_world()), pointer_urdf(),
                 {{"world_view", true}, {"robot_base", std::string("x_link")}});
  auto view = h.services.find<sa::WorldView>();
  ASSERT_NE(view, nullptr);
  EXPECT_TRUE(view->keeps_history());
  h.finger_step(kRed.x(), kRed.y(), kRed.z() + 0.02);   // tick 0, t = 0
  h.step(9);                                            // ticks 1..9, up to t = 0.09
  const double before = 0.095;                          // between ticks 9 and 10
  h.finger_step(kRed.x(), kRed.y(), kRed.z() - 0.007);  // tick 10, t = 0.10: red toggles
  h.step(5);
  ASSERT_TRUE(view->find("red")->flag("lit"));

  const auto then = view->at(before);
  ASSERT_NE(then, nullptr);
  EXPECT_FALSE(then->find("red")->flag("lit"));  // the latest record at or before t: tick 9
  EXPECT_FALSE(then->find("blue")->flag("locked"));
  ASSERT_TRUE(then->agent(sa::Agent::Robot).has_value());
  EXPECT_NEAR(then->agent(sa::Agent::Robot)->hand.z(), kRed.z() + 0.02, 1e-6);
  EXPECT_TRUE(then->agent(sa::Agent::Human).has_value());
  std::vector<std::string> ids;
  then->visit([&](const sa::WorldObject& o) { ids.push_back(o.id); });
  EXPECT_THAT(ids, ElementsAre("blue", "green", "red"));

  const auto pressed = view->at(0.10);
  EXPECT_TRUE(pressed->find("red")->flag("lit"));
  EXPECT_TRUE(pressed->find("blue")->flag("locked"));
  EXPECT_NEAR(pressed->agent(sa::Agent::Robot)->hand.z(), kRed.z() - 0.007, 1e-6);
  EXPECT_TRUE(view->at(1000.0)->find("red")->flag("lit"));    // after the last: the last
  EXPECT_FALSE(view->at(-1000.0)->find("red")->flag("lit"));  // before the first: the oldest kept
  // The snapshot stays as it was while the world goes on.
  h.finger_step(kRed.x(), kRed.y(), kRed.z() + 0.03);
  h.finger_step(kRed.x(), kRed.y(), kRed.z() - 0.007);  // red toggles back off
  EXPECT_FALSE(view->find("red")->flag("lit"));
  EXPECT_TRUE(pressed->find("red")->flag("lit"));
}

TEST(VirtualWorldView, RefusesAHandLinkTheRobotDoesNotHave) {
  try {
    WorldHarness h(write("buttons.yaml", buttons_world()), pointer_urdf(),
                   {{"world_view", true}, {"robot_hand", std::string("right_fingertp")}});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("robot_hand names link 'right_fingertp'"));
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'right_fingertip'?"));
  }
}

}  // namespace
}  // namespace selfsim::world_test
