// guard.collision in whole runs: Leo in the virtual world, joint targets from a script.
// Refused targets (NaN, the wrong size, too fast, into the table) never reach the robot:
// the guard holds the last safe pose, says why in a guard_rejected event and reports
// it on guard.reports; a config without the guard is refused before the first tick.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../../support/events.hpp"
#include "selfsim/runtime/runtime.hpp"

using namespace selfsim;
using test_support::of_type;
using ::testing::HasSubstr;

namespace {

const std::string kConfigs = std::string(SELFSIM_SOURCE_DIR) + "/configs";

std::string config_text(const std::string& script, bool with_guard = true) {
  return R"(
seed: 1
plugins:
  search_paths: [")" +
         std::string(SELFSIM_TEST_PLUGIN_DIR) + R"("]
  load: [virtual_world, collision_guard, virtual_robot, motor_path_probes]
robot: {model: robots/leo/leo.urdf}
scheduler: {rate_hz: 100, clock: sim, duration_s: 0.3}
components:
  - {name: world, type: world.virtual, params: {file: worlds/buttons.yaml}}
  - {name: probe, type: sensor.motor_path_probe}
  - {name: targets, type: motor.scripted_targets, params: {script: )" +
         script + R"(}}
)" + (with_guard ? "  - {name: guard, type: guard.collision, params: {world: world}}\n" : "") +
         "  - {name: robot, type: actuator.virtual_robot}\n";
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
  Runtime runtime(parse_config(config_text("[]", false), kConfigs + "/guard_test.yaml"), log);
  try {
    runtime.prepare();
    FAIL() << "a config whose actuator has no guarded commands was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("motor.commands"));
  }
}
