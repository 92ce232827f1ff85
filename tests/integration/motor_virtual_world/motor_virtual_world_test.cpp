// The whole motor path on configs/motor_demo.yaml: Leo, the virtual world, the Motor
// System, the guard and actuator.virtual_robot. Every movement of the repertoire plays
// through the guard without a refusal; the Action System unlocks the blue button (pushes
// the red one) and then pushes blue, and the event log shows both buttons toggle. A
// variant with the human's hand held over the blue button: the guard refuses the push,
// the movement fails with the guard's reason and the activation reports it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "../../support/events.hpp"
#include "../../support/files.hpp"
#include "selfsim/runtime/runtime.hpp"

using namespace selfsim;
using test_support::of_type;
using test_support::read_text;

namespace {

const std::string kSource = SELFSIM_SOURCE_DIR;

std::vector<Event> run_config(const std::string& file, std::uint64_t seed = 1) {
  EventLog log;
  log.keep_in_memory();
  RuntimeOptions options;
  options.seed = seed;
  Runtime runtime(load_config(file), log, options);
  runtime.run();
  return log.events();
}

// The demo with another world file and no repertoire to play, in a scratch folder; its
// paths made absolute.
std::string variant(const std::string& name, const std::string& world_text) {
  const auto dir = test_support::scratch_dir("motor_" + name);
  std::ofstream(dir / "world.yaml") << world_text;
  std::string config = read_text(kSource + "/configs/motor_demo.yaml");
  config = std::regex_replace(config, std::regex("worlds/buttons.yaml"), (dir / "world.yaml").string());
  config = std::regex_replace(config, std::regex("robots/leo/"), kSource + "/configs/robots/leo/");
  config = std::regex_replace(config, std::regex("play: \\[[^\\]]*\\]"), "play: []");
  config = std::regex_replace(config, std::regex("duration_s: 75"), "duration_s: 15");
  const auto file = dir / "config.yaml";
  std::ofstream(file) << config;
  return file.string();
}

}  // namespace

TEST(MotorVirtualWorld, PlaysTheRepertoireAndPressesTheBlueButtonThroughTheGuard) {
  const auto events = run_config(kSource + "/configs/motor_demo.yaml");

  EXPECT_THAT(of_type(events, "guard_rejected"), ::testing::IsEmpty());
  EXPECT_THAT(of_type(events, "movement_failed"), ::testing::IsEmpty());
  ASSERT_EQ(of_type(events, "guard_started").size(), 1u);
  EXPECT_EQ(of_type(events, "guard_started")[0].payload["from"], "joint_state");

  std::vector<std::string> finished;
  for (const auto& e : of_type(events, "movement_finished")) finished.push_back(e.payload["movement"]);
  EXPECT_THAT(finished,
              ::testing::ElementsAre("wave", "point", "reach", "nod", "shrug", "wiggle_right_arm", "wiggle_left_arm",
                                     "wiggle_torso", "wiggle_head", "wiggle_right_eye_brow", "wiggle_left_eye_brow",
                                     "wiggle_mouth", "wiggle_ears", "push", "push"));
  EXPECT_EQ(of_type(events, "repertoire_played").size(), 1u);

  // Red (the lock, on at the start) is pushed off first, then blue turns on.
  std::vector<std::string> toggles;
  for (const auto& e : of_type(events, "button_toggled")) {
    toggles.push_back(e.payload["button"].get<std::string>() + (e.payload["on"].get<bool>() ? ":on" : ":off"));
  }
  EXPECT_THAT(toggles, ::testing::ElementsAre("red:off", "blue:on"));
  for (const auto& e : of_type(events, "button_toggled")) {
    EXPECT_THAT(e.payload["by"].get<std::string>(), ::testing::StartsWith("right_index_finger"));
  }

  const auto activations = of_type(events, "activation_finished");
  ASSERT_FALSE(activations.empty());
  EXPECT_EQ(activations.back().payload["state"], "succeeded") << activations.back().payload.dump();
}

TEST(MotorVirtualWorld, SameSeedSameEventLog) {
  const std::string file = kSource + "/configs/motor_demo.yaml";
  const auto a = run_config(file);
  const auto b = run_config(file);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].type, b[i].type) << i;
    EXPECT_EQ(a[i].t, b[i].t) << i;
    EXPECT_EQ(a[i].payload, b[i].payload) << i << " " << a[i].type;
  }
}

TEST(MotorVirtualWorld, AGuardRefusalFailsThePushAndTellsTheActionWhy) {
  // Red off (blue unlocked), and the human's hand held 3 cm above the blue button (its
  // margin 2 cm, so that Leo's resting hand is clear of it), the forearm reaching back
  // across the table: the push toward blue comes within the hand's margin.
  std::string world = read_text(kSource + "/configs/worlds/buttons.yaml");
  world = std::regex_replace(world, std::regex(", on: true"), "");
  world = std::regex_replace(world, std::regex("position: \\[0.78, 0.15, 0.12\\]"),
                             "position: [0.40, -0.17, 0.075], margin: 0.02");
  world = std::regex_replace(world, std::regex("from: \\[0.87, 0.15, 0.125\\], to: \\[1.12, 0.15, 0.21\\]"),
                             "from: [0.49, -0.17, 0.075], to: [1.12, 0.15, 0.21]");
  const std::string config = variant("blocked", world);
  const auto events = run_config(config);
  std::filesystem::remove_all(std::filesystem::path(config).parent_path());

  const auto rejected = of_type(events, "guard_rejected");
  ASSERT_FALSE(rejected.empty());
  EXPECT_EQ(rejected[0].payload["reason"], "world_collision") << rejected[0].payload.dump();
  EXPECT_THAT(rejected[0].payload["object"].get<std::string>(), ::testing::StartsWith("human_"));
  EXPECT_EQ(rejected[0].payload["movement"], "push");

  const auto failed = of_type(events, "movement_failed");
  ASSERT_EQ(failed.size(), 1u);
  EXPECT_THAT(failed[0].payload["reason"].get<std::string>(), ::testing::StartsWith("guard rejected: world_collision"));
  EXPECT_THAT(of_type(events, "button_toggled"), ::testing::IsEmpty());

  // The robot holds the last safe pose: no further refusals pile up after the failure.
  EXPECT_EQ(rejected.size(), 1u);
  const auto activations = of_type(events, "activation_finished");
  ASSERT_EQ(activations.size(), 1u);
  EXPECT_EQ(activations[0].payload["state"], "failed") << activations[0].payload.dump();
  EXPECT_THAT(activations[0].payload["message"].get<std::string>(), ::testing::HasSubstr("guard rejected"));
}

TEST(MotorVirtualWorld, AnActionLibraryLoadedWhileTheRunGoesOnOpensTheDoorThroughTheGuard) {
  // actions.door is not there at the start: the timeline loads its plugin at 1 s, the
  // awaiting component joins, activates door_open(@door), and Leo slides the door of
  // worlds/buttons_and_door.yaml open with its open movement, fingertip against the panel.
  const auto dir = test_support::scratch_dir("motor_door");
  const std::string leo = kSource + "/configs/robots/leo/";
  const auto file = dir / "config.yaml";
  std::ofstream(file) << "plugins: {load: [virtual_world, motor, collision_guard, virtual_robot]}\n"
                      << "robot: {model: " << leo << "leo.urdf}\n"
                      << "scheduler: {rate_hz: 100, clock: sim, duration_s: 14}\n"
                      << "components:\n"
                      << "  - {name: world, type: world.virtual, params: {file: " << kSource
                      << "/configs/worlds/buttons_and_door.yaml, world_view: true}}\n"
                      << "  - {name: door, type: actions.door, await_plugin: true,\n"
                      << "     params: {goal: door_open, goal_parameters: {target: \"@door\"}}}\n"
                      << "  - {name: motor, type: motor.pose_graph, params: {graph: " << leo << "posegraph.yaml}}\n"
                      << "  - {name: guard, type: guard.collision, params: {world: world}}\n"
                      << "  - {name: robot, type: actuator.virtual_robot, params: {world: world}}\n"
                      << "timeline:\n"
                      << "  - {at_s: 1.0, load: [actions_door]}\n";
  const auto events = run_config(file.string());
  const auto joined = of_type(events, "component_joined");
  ASSERT_EQ(joined.size(), 1u);
  EXPECT_DOUBLE_EQ(joined[0].t, 1.0);
  const auto opened = of_type(events, "door_opened");
  ASSERT_EQ(opened.size(), 1u) << "Leo did not slide the door open";
  EXPECT_EQ(opened[0].payload["agent"], "robot");
  EXPECT_THAT(opened[0].payload["by"].get<std::string>(), ::testing::StartsWith("right_index_finger"));
  EXPECT_TRUE(of_type(events, "guard_rejected").empty());
  const auto finished = of_type(events, "activation_finished");
  ASSERT_FALSE(finished.empty());
  EXPECT_EQ(finished.back().payload["state"], "succeeded") << finished.back().payload.dump();
}
