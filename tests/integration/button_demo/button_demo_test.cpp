// configs/button_demo.yaml end to end, the project's main job: the virtual human's trials
// at the button table, mapped onto Leo, cut at pauses, recognised as Leo's push, inferred
// as Leo's own button actions from the person's perspective, judged in a simulation context
// and helped. The outcome of each trial is golden for the fixed seed, and stays the same
// with the suit's noise doubled and a tenth of its readings lost.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../../support/events.hpp"
#include "../../support/files.hpp"
#include "selfsim/config/config.hpp"
#include "selfsim/events/event_log.hpp"
#include "selfsim/runtime/runtime.hpp"

using namespace selfsim;
using test_support::of_type;
using ::testing::ElementsAre;

namespace {

std::vector<Event> run_demo(bool harsh, const std::string& file = "button_demo.yaml",
                            const std::string& recording = "") {
  EventLog log;
  log.keep_in_memory();
  auto config = load_config(std::string(SELFSIM_SOURCE_DIR) + "/configs/" + file);
  for (auto& c : config.components) {
    if (c.type == "infer.help") override_param(c, "transcript", false);
    if (c.type == "sensor.bvh_file") override_param(c, "file", recording);
    if (harsh && c.type == "sensor.virtual_human") {
      override_param(c, "suit", {{"noise_deg", 0.6}, {"noise_m", 0.002}});  // twice the default
      override_param(c, "drop_fraction", 0.1);
    }
  }
  Runtime runtime(std::move(config), log);
  runtime.run();
  return log.events();
}

const std::vector<Event>& demo() {
  static const auto events = run_demo(false);
  return events;
}

// One line per trial: "segment target -> strategy", in order.
std::vector<std::string> outcomes(const std::vector<Event>& events) {
  std::vector<std::string> out;
  std::map<std::uint64_t, std::string> inferred;
  for (const auto& e : events) {
    if (e.type == "action_inferred") {
      inferred[e.payload["trial"].get<std::uint64_t>()] =
          e.payload["segment"].get<std::string>() + " " + e.payload["parameters"]["target"].get<std::string>();
    }
    if (e.type == "help_decided" && !e.payload["trial"].is_null()) {
      out.push_back(inferred[e.payload["trial"].get<std::uint64_t>()] + " -> " +
                    e.payload["strategy"].get<std::string>());
    }
  }
  return out;
}

// The motions ignored because no action fitted them, by motion.
std::map<std::string, int> ignored(const std::vector<Event>& events) {
  std::map<std::string, int> out;
  for (const auto& e : of_type(events, "action_candidates")) {
    if (e.payload["trial"].is_null()) ++out[e.payload["motion"].get<std::string>()];
  }
  return out;
}

}  // namespace

TEST(ButtonDemo, TheRobotKnowsTheWorldThroughItsBeliefsNotTheSimulatorsState) {
  const auto config = load_config(std::string(SELFSIM_SOURCE_DIR) + "/configs/button_demo.yaml");
  std::vector<std::string> world_views;
  for (const auto& c : config.components) {
    for (const auto& p : c.params) {
      if (p.key == "world_view" && p.value == true) world_views.push_back(c.type);
    }
  }
  EXPECT_THAT(world_views, ElementsAre("belief.system"));
  // The objects Leo inferred and helped with are its beliefs' (their names are the task's).
  for (const auto& e : of_type(demo(), "action_candidates")) {
    EXPECT_TRUE(e.payload["history"].get<bool>()) << "judged without the belief history";
  }
}

TEST(ButtonDemo, EachTrialIsInferredAndHelpedAsTheThesisDoes) {
  const auto& events = demo();
  EXPECT_THAT(outcomes(events), ElementsAre("push_button green -> acknowledge",
                                            "push_button blue -> achieve_preconditions", "push_button blue -> redo"));
  const auto skipped = ignored(events);
  EXPECT_GE(skipped.count("push"), 1u) << "the press in the air";
  EXPECT_EQ(skipped.count("wave"), 1u) << "the wave";
  // Every help that was started ended well.
  for (const auto& e : of_type(events, "help_finished")) {
    EXPECT_TRUE(e.payload["ok"].get<bool>()) << e.payload.dump();
  }
  EXPECT_EQ(of_type(events, "help_finished").size(), 3u);
}

TEST(ButtonDemo, ThePersonPressesGreenAndTheRobotRedThenBlue) {
  std::vector<std::string> toggles;
  for (const auto& e : of_type(demo(), "button_toggled")) {
    toggles.push_back(e.payload["agent"].get<std::string>() + " " + e.payload["button"].get<std::string>() +
                      (e.payload["on"].get<bool>() ? " on" : " off"));
  }
  EXPECT_THAT(toggles, ElementsAre("human green on", "robot red off", "robot blue on"));
}

TEST(ButtonDemo, HelpWaitsForThePersonToSettleAndComesOncePerTrial) {
  std::map<std::uint64_t, int> decisions;
  for (const auto& e : of_type(demo(), "help_decided")) {
    if (e.payload["trial"].is_null()) continue;
    ++decisions[e.payload["trial"].get<std::uint64_t>()];
    EXPECT_GE(e.payload["since_motion_end_s"].get<double>(), 1.0 - 1e-9) << "helped before the settle time";
  }
  for (const auto& [trial, count] : decisions) EXPECT_EQ(count, 1) << "trial " << trial;
}

TEST(ButtonDemo, TheRobotsOwnHelpMotionsAreNeverTakenForThePersons) {
  // Every motion the robot inferred a trial from lies within one of the person's own
  // motions (not in a pause while only the robot moved).
  const auto& events = demo();
  std::vector<std::pair<double, double>> person;
  for (const auto& e : events) {
    if (e.type == "human_motion_started" && e.payload["motion"] != "pause") {
      person.emplace_back(e.payload["start"].get<double>(), 1e9);
    }
    if (e.type == "human_motion_ended" && e.payload["motion"] != "pause" && !person.empty()) person.back().second = e.t;
  }
  std::map<std::uint64_t, std::pair<double, double>> chunks;
  for (const auto& e : of_type(events, "motion_paused")) {
    chunks[e.payload["chunk"].get<std::uint64_t>()] = {e.payload["start"].get<double>(),
                                                       e.payload["end"].get<double>()};
  }
  for (const auto& e : of_type(events, "action_candidates")) {
    const auto [start, end] = chunks.at(e.payload["chunk"].get<std::uint64_t>());
    bool inside = false;
    for (const auto& [from, to] : person) inside = inside || (start >= from - 0.2 && end <= to + 0.2);
    EXPECT_TRUE(inside) << "chunk " << e.payload["chunk"] << " [" << start << ", " << end
                        << "] is not the person's motion";
  }
}

TEST(ButtonDemo, TheSameOutcomesWithTwiceTheSuitNoiseAndATenthOfItsReadingsLost) {
  const auto harsh = run_demo(true);
  EXPECT_FALSE(of_type(harsh, "mocap_lost").empty());
  EXPECT_EQ(outcomes(harsh), outcomes(demo()));
  EXPECT_EQ(ignored(harsh).count("wave"), 1u);
}

TEST(ButtonDemo, TheSameOutcomesWhenLeosSuitReadingsComeFromARecordingOfTheScenario) {
  const auto dir = test_support::scratch_dir("button_demo_bvh");
  const std::string take = (dir / "button_demo.bvh").string();
  const std::string export_command = std::string(SELFSIM_CLI) + " bvh export " + SELFSIM_SOURCE_DIR +
                                     "/configs/scenarios/button_demo.yaml " + take + " --seed 3 > /dev/null 2>&1";
  ASSERT_EQ(std::system(export_command.c_str()), 0) << export_command;
  // Leo's suit channel is the file's; the live person's readings go where nothing reads them.
  const auto config = load_config(std::string(SELFSIM_SOURCE_DIR) + "/configs/button_demo_bvh.yaml");
  for (const auto& c : config.components) {
    if (c.type != "sensor.virtual_human") continue;
    for (const auto& p : c.params) {
      if (p.key == "channel") {
        EXPECT_EQ(p.value, "mocap.person");
      }
    }
  }
  const auto replay = run_demo(false, "button_demo_bvh.yaml", take);
  EXPECT_EQ(outcomes(replay), outcomes(demo()));
  EXPECT_EQ(ignored(replay), ignored(demo()));
}
