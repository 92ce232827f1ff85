// guard.collision in whole runs: Leo in the virtual world, joint targets from a script.
// Refused targets (NaN, the wrong size, too fast, into the table) never reach the robot:
// the guard holds the last safe pose, says why in a guard_rejected event and reports
// it on guard.reports; a config without the guard is refused before the first tick. After
// a refusal the guard re-syncs with the measured pose; no target can exempt the table.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include "../../support/events.hpp"

#include "selfsim/robot/robot_model.hpp"
#include "selfsim/runtime/runtime.hpp"

using namespace selfsim;
using test_support::of_type;
using ::testing::HasSubstr;

namespace {

const std::string kConfigs = std::string(SELFSIM_SOURCE_DIR) + "/configs";

// What a run varies beyond the script.
struct RunOptions {
  bool with_guard = true;
  double duration_s = 0.3;
  std::string contacts = "[]";  // motor.scripted_targets' contacts
  std::string robot = "actuator.virtual_robot";
  std::string robot_params = "{}";
};

std::string config_text(const std::string& script, const RunOptions& o = {}) {
  return R"(
seed: 1
plugins:
  search_paths: [")" +
         std::string(SELFSIM_TEST_PLUGIN_DIR) + R"("]
  load: [virtual_world, collision_guard, virtual_robot, motor_path_probes]
robot: {model: robots/leo/leo.urdf}
scheduler: {rate_hz: 100, clock: sim, duration_s: )" +
         std::to_string(o.duration_s) + R"(}
components:
  - {name: world, type: world.virtual, params: {file: worlds/buttons.yaml}}
  - {name: probe, type: sensor.motor_path_probe}
  - {name: targets, type: motor.scripted_targets, params: {script: )" +
         script + ", contacts: " + o.contacts + R"(}}
)" + (o.with_guard ? "  - {name: guard, type: guard.collision, params: {world: world}}\n" : "") +
         "  - {name: robot, type: " + o.robot + ", params: " + o.robot_params + "}\n";
}

std::vector<Event> run(const std::string& text) {
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(parse_config(text, kConfigs + "/guard_test.yaml"), log);
  runtime.run();
  return log.events();
}

}  // namespace

TEST(GuardComponent, ANaNATargetOfTheWrongSizeAndAJumpAreRefusedAndNeverReachTheRobot) {
  const auto events =
      run(config_text(R"([{tick: 3, do: not_a_number}, {tick: 6, do: too_short}, {tick: 9, do: too_fast}])"));
  const auto rejected = of_type(events, "guard_rejected");
  ASSERT_EQ(rejected.size(), 3u);
  EXPECT_EQ(rejected[0].payload["reason"], "nan");
  EXPECT_EQ(rejected[0].payload["joint"], "torso_yaw");
  EXPECT_EQ(rejected[1].payload["reason"], "bad_target");
  EXPECT_THAT(rejected[1].payload["message"].get<std::string>(), HasSubstr("62"));
  EXPECT_EQ(rejected[2].payload["reason"], "velocity");
  for (const auto& p : of_type(events, "probe")) {
    EXPECT_TRUE(p.payload["finite"].get<bool>()) << p.t;
    EXPECT_EQ(p.payload["size"], 63) << p.t;
    EXPECT_TRUE(p.payload["same_as_world"].get<bool>()) << p.t;
    EXPECT_DOUBLE_EQ(p.payload["q0"].get<double>(), 0.0) << "torso_yaw never moved, at " << p.t;
  }
}

TEST(GuardComponent, StartsFromTheMeasuredPoseAndLetsSafeMotionThrough) {
  // torso_yaw a little to the left, 0.004 rad per tick (0.4 rad/s, limit 1 rad/s).
  std::string script = "[";
  for (int k = 2; k < 20; ++k) script += "{tick: " + std::to_string(k) + ", do: move, joint: 0, by: 0.004},";
  script += "]";
  const auto events = run(config_text(script));
  ASSERT_EQ(of_type(events, "guard_started").size(), 1u);
  EXPECT_EQ(of_type(events, "guard_started")[0].payload["from"], "joint_state");
  EXPECT_THAT(of_type(events, "guard_rejected"), ::testing::IsEmpty());
  const auto probes = of_type(events, "probe");
  ASSERT_FALSE(probes.empty());
  EXPECT_NEAR(probes.back().payload["q0"].get<double>(), 18 * 0.004, 1e-9);
}

TEST(GuardComponent, AConfigWithoutTheGuardIsRefusedBeforeTheFirstTick) {
  EventLog log;
  Runtime runtime(parse_config(config_text("[]", {.with_guard = false}), kConfigs + "/guard_test.yaml"), log);
  try {
    runtime.prepare();
    FAIL() << "a config whose actuator has no guarded commands was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("motor.commands"));
  }
}

// The robot stops elsewhere than where the guard held it (a joint slips on the hold after
// a refusal); the producer starts again from the measured pose. The guard's previous pose
// is then the measured one: the next command is accepted, and so are the ones after it.
// (Before, the guard kept checking against its stale last target and refused every one.)
TEST(GuardComponent, AfterARefusalTheStreamResyncsWithTheMeasuredPose) {
  // torso_yaw (1 rad/s): a jump at tick 5 is refused, the robot slips 0.02 rad on the
  // hold, and from tick 6 the script moves on from where the robot is, 0.004 rad a tick.
  std::string script = "[{tick: 5, do: too_fast}, {tick: 6, do: from_measured, joint: 0, by: 0.004}";
  for (int k = 7; k < 20; ++k) script += ", {tick: " + std::to_string(k) + ", do: move, joint: 0, by: 0.004}";
  script += "]";
  const auto events =
      run(config_text(script, {.robot = "actuator.slipping_robot", .robot_params = "{joint: 0, slip: 0.02}"}));
  ASSERT_EQ(of_type(events, "robot_slipped").size(), 1u);
  const auto rejected = of_type(events, "guard_rejected");
  ASSERT_EQ(rejected.size(), 1u) << rejected.back().payload.dump();
  EXPECT_EQ(rejected[0].payload["reason"], "velocity");
  const auto resynced = of_type(events, "guard_resynced");
  ASSERT_EQ(resynced.size(), 1u);
  EXPECT_EQ(resynced[0].payload["joint"], "torso_yaw");
  EXPECT_NEAR(resynced[0].payload["moved"].get<double>(), 0.02, 1e-12);
  EXPECT_TRUE(resynced[0].payload["accepted"].get<bool>());
  const auto probes = of_type(events, "probe");
  ASSERT_FALSE(probes.empty());
  EXPECT_NEAR(probes.back().payload["q0"].get<double>(), 0.02 + 14 * 0.004, 1e-9) << "the robot moved on";
}

namespace {
std::string every_link_against(const std::string& object) {
  static const auto model = robot::RobotModel::load(kConfigs + "/robots/leo/leo.urdf");
  std::string out = "[";
  for (const auto& link : model.links()) out += "[" + link.name + ", " + object + "], ";
  return out + "[right_fingertip, blue], [right_hand, right_forearm], [no_such_link, blue]]";
}
}  // namespace

// A producer that exempts the robot's links from the table (and a link from another) is
// not honoured: the right elbow lowers the fingers into the table and the guard refuses it.
// The exemption of a link and a button is honoured and logged once for the motion.
TEST(GuardComponent, NoTargetCanExemptTheTableOrTheRobotItself) {
  // right_elbow (2.5 rad/s) down 0.0125 rad a tick: the ring finger reaches the table
  // after about 40 ticks.
  static const auto model = robot::RobotModel::load(kConfigs + "/robots/leo/leo.urdf");
  const std::string elbow = std::to_string(model.dof_index("right_elbow"));
  std::string script = "[";
  for (int k = 2; k < 70; ++k) {
    script += "{tick: " + std::to_string(k) + ", do: move, joint: " + elbow + ", by: -0.0125},";
  }
  script += "]";
  const auto events = run(config_text(script, {.duration_s = 0.8, .contacts = every_link_against("table")}));
  const auto rejected = of_type(events, "guard_rejected");
  ASSERT_FALSE(rejected.empty()) << "the fingers went into the table";
  EXPECT_EQ(rejected[0].payload["reason"], "world_collision");
  EXPECT_EQ(rejected[0].payload["object"], "table");
  // Each exemption logged once for the motion, whatever the number of ticks that ask.
  const auto allowed = of_type(events, "guard_contact_allowed");
  ASSERT_EQ(allowed.size(), 1u);
  EXPECT_EQ(allowed[0].payload["link"], "right_fingertip");
  EXPECT_EQ(allowed[0].payload["object"], "blue");
  EXPECT_EQ(allowed[0].payload["requester"], "script");
  const auto refused = of_type(events, "guard_contact_refused");
  EXPECT_EQ(refused.size(), model.links().size() + 2);
  std::map<std::string, std::string> reasons;
  for (const auto& e : refused)
    reasons[e.payload["link"].get<std::string>() + "/" + e.payload["object"].get<std::string>()] = e.payload["reason"];
  EXPECT_EQ(reasons["right_ring_finger/table"], "the table is never exempt");
  EXPECT_EQ(reasons["right_hand/right_forearm"], "the robot's own links are never exempt");
  EXPECT_THAT(reasons["no_such_link/blue"], HasSubstr("is not a link of the robot"));
  for (const auto& p : of_type(events, "probe")) EXPECT_TRUE(p.payload["same_as_world"].get<bool>()) << p.t;
}
