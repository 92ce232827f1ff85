// world.virtual with Leo and configs/worlds/buttons.yaml: the robot's initial pose touches
// nothing (the collision guard agrees, against the world's obstacles), Leo's fingertip
// reaching over the table is blocked by the locked blue button and presses it once the
// human has pushed red off, and a whole run through the Runtime
// publishes the state and logs the events.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "harness.hpp"
#include "selfsim/guard/allowed_cache.hpp"
#include "selfsim/guard/collision_guard.hpp"
#include "selfsim/robot/model_cache.hpp"
#include "selfsim/runtime/runtime.hpp"

namespace selfsim::world_test {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

const fs::path kLeo = fs::path(SELFSIM_SOURCE_DIR) / "configs/robots/leo/leo.urdf";
const fs::path kButtons = fs::path(SELFSIM_SOURCE_DIR) / "configs/worlds/buttons.yaml";

TEST(Leo, TheInitialPoseOnTheButtonTableTouchesNothing) {
  WorldHarness h(kButtons, kLeo);  // a robot reaching into anything would be refused here
  const Eigen::VectorXd q0 = h.world->state().robot_joints;
  ASSERT_EQ(q0.size(), 63);
  h.step(3);
  for (const auto& b : h.world->state().buttons) {
    EXPECT_EQ(b.depth, 0.0) << b.id;
    EXPECT_EQ(b.on, b.id == "red") << b.id;  // as loaded
  }
  EXPECT_TRUE(h.events.of("button_toggled").empty());

  // The guard, at true contact, against the same obstacles: no link reaches anything.
  // The pedestal stands against the table's near edge (x = 0.10): touching, allowed.
  auto model = h.services.get<robot::RobotModelCache>()->load(RobotModelRef{kLeo.string(), {}}, "test");
  auto allowed = h.services.get<guard::AllowedCollisionsCache>()->allowed(model);
  guard::GuardOptions options;
  options.margin = 0.0;
  options.world_margin = 0.0;
  guard::CollisionGuard guard(*model, *allowed, options);
  for (auto object : h.world->obstacles()) {
    object.margin = 0.0;
    guard.add_object(object);
  }
  guard.allow_contact("base_link", "table");
  const guard::Verdict verdict = guard.check_pose(q0);
  EXPECT_TRUE(verdict.ok()) << verdict.str();
}

TEST(Leo, ReachingOverTheTableTheFingertipPushesTheBlueButton) {
  WorldHarness h(kButtons, kLeo);
  auto model = h.services.get<robot::RobotModelCache>()->load(RobotModelRef{kLeo.string(), {}}, "test");
  // Leo's README: this reach puts the right fingertip at (0.325, -0.165, 0.010), 2 cm
  // below the blue cap's top and within its radius.
  const Eigen::VectorXd q0 = h.world->state().robot_joints;
  // The world file starts Leo at its rest pose; the reach changes only the right arm's
  // README joints (the right wrist roll back to 0 as well), the torso, and curls the middle
  // and ring fingers so the index finger leads, as Leo's push does.
  Eigen::VectorXd reach = q0;
  for (const auto& [joint, value] : std::vector<std::pair<std::string, double>>{{"torso_pitch", 0.2},
                                                                                {"right_shoulder_pitch", 0.4354},
                                                                                {"right_elbow", 0.6},
                                                                                {"right_wrist_pitch", 0.0},
                                                                                {"right_wrist_roll", 0.0},
                                                                                {"right_middle", 1.5},
                                                                                {"right_ring", 1.5}}) {
    reach[static_cast<Eigen::Index>(model->dof_index(joint))] = value;
  }
  auto move = [&](const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
    for (int i = 1; i <= 50; ++i) {
      h.world->set_robot_joints(from + (to - from) * (i / 50.0));
      h.step();
    }
  };

  // Red starts on: blue is locked, the push is blocked.
  move(q0, reach);
  EXPECT_FALSE(h.button("blue").on);
  EXPECT_EQ(h.button("blue").depth, 0.0);
  const auto blocked = h.events.of("button_blocked");
  ASSERT_EQ(blocked.size(), 1u);
  EXPECT_EQ(blocked[0].payload["by"], "right_index_finger_distal");
  move(reach, q0);

  // The human pushes red off (palm 8 mm into its cap) and lifts the hand again.
  const Eigen::Isometry3d rest = h.world->state().human[0].pose;
  Eigen::Isometry3d hand = Eigen::Isometry3d::Identity();
  hand.translation() = Eigen::Vector3d(0.27, -0.06, 0.03 - 0.008 + 0.015);
  h.world->set_human_part("hand", hand);
  h.step();
  h.world->set_human_part("hand", rest);
  h.step();
  EXPECT_FALSE(h.button("red").on);
  EXPECT_FALSE(h.button("blue").locked);

  move(q0, reach);
  EXPECT_TRUE(h.button("blue").on);
  EXPECT_DOUBLE_EQ(h.button("blue").depth, 0.010);
  EXPECT_FALSE(h.button("green").on);
  std::vector<std::string> toggles;
  for (const auto& e : h.events.of("button_toggled")) {
    toggles.push_back(e.payload["button"].get<std::string>() + ":" + e.payload["by"].get<std::string>() + ":" +
                      e.payload["agent"].get<std::string>());
  }
  EXPECT_THAT(toggles, ElementsAre("red:hand:human", "blue:right_index_finger_distal:robot"));
}

TEST(Leo, ARunThroughTheRuntimePublishesTheStateAndLogsTheEvents) {
  const fs::path config_file = write("world_run.yaml", R"(plugins: {load: [virtual_world]}
scheduler: {rate_hz: 100, clock: sim, duration_s: 0.05}
robot: {model: )" + pointer_urdf().string() + R"(}
components:
  - {name: world, type: world.virtual, params: {file: buttons.yaml, state: table.state}}
)");
  write("buttons.yaml", buttons_world());
  EventLog log;
  log.keep_in_memory();
  RuntimeOptions options;
  options.extra_plugin_paths = {SELFSIM_PLUGIN_DIR};
  Runtime runtime(load_config(config_file.string()), log, options);
  runtime.run();
  std::size_t ready = 0;
  for (const auto& e : log.events()) {
    if (e.type == "world_ready") {
      ++ready;
      EXPECT_EQ(e.source, "world");
    }
  }
  EXPECT_EQ(ready, 1u);
  const auto* state = runtime.bus().consume<world::WorldState>("test", "table.state").latest();
  ASSERT_NE(state, nullptr);
  EXPECT_EQ(state->steps, 5u);
  EXPECT_NE(runtime.services().find<world::VirtualWorld>("world"), nullptr);
}

TEST(Leo, ARobotWorldWithoutARobotBlockIsRefusedNamingTheComponent) {
  const fs::path config_file = write("no_robot.yaml", R"(plugins: {load: [virtual_world]}
scheduler: {rate_hz: 100, clock: sim, duration_s: 0.05}
components:
  - {name: table_world, type: world.virtual, params: {file: buttons.yaml}}
)");
  write("buttons.yaml", buttons_world());
  EventLog log;
  RuntimeOptions options;
  options.extra_plugin_paths = {SELFSIM_PLUGIN_DIR};
  Runtime runtime(load_config(config_file.string()), log, options);
  try {
    runtime.prepare();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("component 'table_world' needs the robot model"));
  }
}

}  // namespace
}  // namespace selfsim::world_test
