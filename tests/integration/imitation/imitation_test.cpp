// configs/imitation.yaml end to end: the virtual human plays the button scenario, its suit
// is mapped onto Leo by the calibrated body maps, and Leo mirrors it through the guard.
// Leo's right arm keeps close to the person's mapped right arm while it can; the poses the
// guard refuses (a hand into the table) are held and counted, never sent to the robot.
#include <gtest/gtest.h>

#include <cmath>

#include "../../support/events.hpp"
#include "selfsim/config/config.hpp"
#include "selfsim/events/event_log.hpp"
#include "selfsim/mapping/other_body.hpp"
#include "selfsim/robot/joint_state.hpp"
#include "selfsim/robot/robot_model.hpp"
#include "selfsim/runtime/runtime.hpp"

using namespace selfsim;
using test_support::of_type;

namespace {

struct ImitationRun {
  std::vector<Event> events;
  std::size_t ticks = 0, close = 0;  // ticks compared, and those with the arm within 0.2 rad
  double worst_close_gap = 0.0;
};

ImitationRun run_imitation() {
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(load_config(std::string(SELFSIM_SOURCE_DIR) + "/configs/imitation.yaml"), log);
  runtime.prepare();
  auto robot = runtime.bus().consume<robot::JointState>("test", "robot.joint_state", true);
  auto person = runtime.bus().consume<mapping::OtherJointState>("test", "human.joint_state", true);
  const auto model = robot::RobotModel::load(std::string(SELFSIM_SOURCE_DIR) + "/configs/robots/leo/leo.urdf");
  std::vector<Eigen::Index> arm;
  for (const char* j : {"right_shoulder_pitch", "right_shoulder_roll", "right_shoulder_yaw", "right_elbow",
                        "right_wrist_roll", "right_wrist_pitch"}) {
    arm.push_back(static_cast<Eigen::Index>(model.dof_index(j)));
  }
  ImitationRun out;
  for (int k = 0; k < 2500 && !runtime.scheduler().stop_requested(); ++k) {
    runtime.scheduler().tick_once();
    if (k < 300 || robot.latest() == nullptr || person.latest() == nullptr) continue;  // 3 s to catch up
    double gap = 0.0;
    for (const auto i : arm)
      gap = std::max(gap, std::abs(robot.latest()->positions[i] - person.latest()->positions[i]));
    ++out.ticks;
    if (gap < 0.2) ++out.close;
  }
  runtime.scheduler().stop_all();
  out.events = log.events();
  return out;
}

const ImitationRun& imitation() {
  static const ImitationRun run = run_imitation();
  return run;
}

}  // namespace

TEST(Imitation, LeosRightArmFollowsThePersonsMappedArm) {
  const ImitationRun& r = imitation();
  ASSERT_GT(r.ticks, 1000u);
  EXPECT_EQ(of_type(r.events, "imitation_started").size(), 1u);
  const double share = static_cast<double>(r.close) / static_cast<double>(r.ticks);
  EXPECT_GT(share, 0.5) << "of the ticks, the robot's right arm within 0.2 rad of the person's";
  std::printf("right arm within 0.2 rad of the person's on %.0f %% of %zu ticks\n", 100 * share, r.ticks);
}

TEST(Imitation, WhatTheGuardRefusesIsHeldAndCounted) {
  const ImitationRun& r = imitation();
  const auto refused = of_type(r.events, "guard_rejected");
  ASSERT_FALSE(refused.empty()) << "the person's resting arms would put Leo's hands into the table";
  const auto statuses = of_type(r.events, "imitation_status");
  ASSERT_FALSE(statuses.empty());
  const auto heard = statuses.back().payload["refused"].get<std::size_t>();
  EXPECT_GT(heard, 0u) << "the imitation hears the guard's refusals";
  EXPECT_LE(heard, refused.size());
  EXPECT_LT(refused.size(), r.ticks / 10) << "blocked joints hold instead of asking again every tick";
  EXPECT_TRUE(of_type(r.events, "component_failed").empty());
}
