// configs/human_demo.yaml end to end: the virtual human imitates Leo while Leo wiggles
// each zone of its body through the guard, then does the button scenario. The person's
// imitation follows the zone the robot moves, after its reaction delay; its presses toggle
// the world's buttons (red off, green on) and its slip leaves blue alone; the scenario
// ends the run; the same seed gives the same event log.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../../support/events.hpp"
#include "selfsim/mocap/face_frame.hpp"
#include "selfsim/mocap/mocap_frame.hpp"
#include "selfsim/runtime/runtime.hpp"
#include "selfsim/world/human_truth.hpp"

using namespace selfsim;
using test_support::of_type;

namespace {

const std::string kDemo = std::string(SELFSIM_SOURCE_DIR) + "/configs/human_demo.yaml";

std::vector<Event> run_demo(std::uint64_t seed) {
  EventLog log;
  log.keep_in_memory();
  RuntimeOptions options;
  options.seed = seed;
  Runtime runtime(load_config(kDemo), log, options);
  runtime.run();
  return log.events();
}

const std::vector<Event>& demo_events() {
  static const std::vector<Event> events = run_demo(3);
  return events;
}

}  // namespace

TEST(HumanDemo, ThePersonsPressesToggleTheButtonsAndTheSlipDoesNot) {
  const auto toggles = of_type(demo_events(), "button_toggled");
  ASSERT_EQ(toggles.size(), 2u);
  EXPECT_EQ(toggles[0].payload["button"], "red");
  EXPECT_EQ(toggles[0].payload["on"], false);
  EXPECT_EQ(toggles[1].payload["button"], "green");
  EXPECT_EQ(toggles[1].payload["on"], true);
  for (const auto& t : toggles) EXPECT_EQ(t.payload["agent"], "human");

  const auto ended = of_type(demo_events(), "human_motion_ended");
  const auto started = of_type(demo_events(), "human_motion_started");
  ASSERT_EQ(started.size(), 9u) << "one per step of calibration_then_buttons.yaml";
  ASSERT_EQ(ended.size(), started.size());
  for (std::size_t i = 0; i < ended.size(); ++i) {
    EXPECT_EQ(ended[i].payload["step"], static_cast<int>(i));
    EXPECT_EQ(started[i].payload["motion"], ended[i].payload["motion"]);
    EXPECT_LE(started[i].t, ended[i].t);
  }
  EXPECT_EQ(ended[3].payload["object"], "blue");
  EXPECT_EQ(ended[3].payload["slipped"], true);
  // Each toggle happens while the press on that button is under way.
  EXPECT_GT(toggles[0].t, started[1].t);
  EXPECT_LT(toggles[0].t, ended[1].t);
  EXPECT_GT(toggles[1].t, started[4].t);
  EXPECT_LT(toggles[1].t, ended[4].t);
}

TEST(HumanDemo, ImitationFollowsTheZoneTheRobotMovesAfterTheReactionDelay) {
  const auto movements = of_type(demo_events(), "movement_started");
  const auto changes = of_type(demo_events(), "human_imitation_changed");
  ASSERT_GE(movements.size(), 8u);
  ASSERT_FALSE(changes.empty());
  const std::map<std::string, std::string> zone_of = {{"wiggle_right_arm", "right_arm"},
                                                      {"wiggle_left_arm", "left_arm"},
                                                      {"wiggle_torso", "torso"},
                                                      {"wiggle_head", "head"}};
  int followed = 0;
  for (const auto& m : movements) {
    if (m.t > 38.0) break;  // the imitate step lasts 40 s
    const std::string zone = zone_of.at(m.payload["movement"].get<std::string>());
    // The first change after the robot starts that names the zone: not before the delay
    // (0.4 s), and within the window it takes a wiggle to show itself.
    for (const auto& c : changes) {
      if (c.t < m.t) continue;
      const auto zones = c.payload["zones"].get<std::vector<std::string>>();
      if (std::find(zones.begin(), zones.end(), zone) == zones.end()) continue;
      EXPECT_GE(c.t - m.t, 0.4) << zone;
      EXPECT_LE(c.t - m.t, 1.5) << zone;
      ++followed;
      break;
    }
  }
  EXPECT_GE(followed, 8) << "every wiggle during the imitate step is followed";
  // A zone the robot stopped moving is dropped: the person never follows all four.
  for (const auto& c : changes) EXPECT_LE(c.payload["zones"].size(), 2u);
}

TEST(HumanDemo, TheScenarioEndsTheRunAndTheSameSeedGivesTheSameLog) {
  const auto finished = of_type(demo_events(), "run_finished");
  ASSERT_EQ(finished.size(), 1u);
  EXPECT_EQ(finished[0].payload["reason"], "stopped");
  EXPECT_EQ(of_type(demo_events(), "human_scenario_finished").size(), 1u);
  EXPECT_EQ(of_type(demo_events(), "component_failed").size(), 0u);

  const auto again = run_demo(3);
  ASSERT_EQ(again.size(), demo_events().size());
  for (std::size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].type, demo_events()[i].type);
    EXPECT_EQ(again[i].payload.dump(), demo_events()[i].payload.dump()) << again[i].type;
  }
  const auto other = of_type(run_demo(4), "human_motion_ended");
  const auto ours = of_type(demo_events(), "human_motion_ended");
  ASSERT_EQ(other.size(), ours.size());
  EXPECT_NE(other[2].t, ours[2].t) << "another seed, other timing";
}

TEST(HumanDemo, TheSuitTheFaceAndTheTruthArePublished) {
  EventLog log;
  Runtime runtime(load_config(kDemo), log, RuntimeOptions{});
  runtime.prepare();
  auto suit = runtime.bus().consume<mocap::MocapFrame>("test", "mocap", true);
  auto face = runtime.bus().consume<mocap::FaceFrame>("test", "face", true);
  auto truth = runtime.bus().consume<world::HumanTruth>("test", "human.truth", true);
  runtime.run();

  ASSERT_NE(suit.latest(), nullptr);
  EXPECT_EQ(suit.latest()->channels->size(), 30u);
  EXPECT_EQ(suit.latest()->values.size(), 30u);
  for (double v : suit.latest()->values) EXPECT_TRUE(std::isfinite(v));

  ASSERT_NE(face.latest(), nullptr);
  const mocap::FaceFrame& f = *face.latest();
  ASSERT_EQ(f.points.size(), f.names->size());
  EXPECT_GE(f.points.size(), 19u);
  // The person stands across the table: its face is in the robot's view, upright.
  EXPECT_GT(f.head_translation.x(), 0.0);
  EXPECT_LT(f.head_translation.x(), 640.0);
  EXPECT_GT(f.head_translation.y(), 0.0);
  EXPECT_LT(f.head_translation.y(), 480.0);
  EXPECT_LT(std::abs(f.head_roll), 0.3);

  ASSERT_NE(truth.latest(), nullptr);
  EXPECT_TRUE(truth.latest()->finished);
  EXPECT_EQ(truth.latest()->source, "human");
}
