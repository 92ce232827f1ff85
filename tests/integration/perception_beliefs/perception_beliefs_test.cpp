// The whole chain on configs/perception_demo.yaml: scripted camera and motion capture ->
// percept tree -> Belief System. Asserts the belief events in the event log: beliefs
// created per object (a lock 2 cm from a button stays its own belief), the lit change,
// bad readings dropped and counted, a stale camera whose beliefs age out and come back,
// and the same event log for the same seed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "selfsim/belief_system/belief_system.hpp"
#include "selfsim/runtime/runtime.hpp"

using namespace selfsim;
using ::testing::ElementsAre;

namespace {

std::vector<Event> run_demo(std::uint64_t seed = 3) {
  EventLog log;
  log.keep_in_memory();
  RuntimeOptions options;
  options.seed = seed;
  Runtime runtime(load_config(std::string(SELFSIM_SOURCE_DIR) + "/configs/perception_demo.yaml"), log, options);
  runtime.run();
  return log.events();
}

std::vector<std::string> summary(const std::vector<Event>& events, const std::string& prefix) {
  std::vector<std::string> out;
  for (const auto& e : events) {
    if (e.type.rfind(prefix, 0) != 0) continue;
    std::string line = e.type + ":" + e.payload.value("id", e.payload.value("sensor", ""));
    if (e.type == "belief_changed") line += ":" + e.payload["changed"].dump();
    out.push_back(line);
  }
  return out;
}

const Event* first(const std::vector<Event>& events, const std::string& type, const std::string& id) {
  for (const auto& e : events) {
    if (e.type == type && e.payload.value("id", e.payload.value("sensor", "")) == id) return &e;
  }
  return nullptr;
}

}  // namespace

TEST(PerceptionBeliefs, TheDemoGivesTheExpectedBeliefEvents) {
  const auto events = run_demo();
  EXPECT_THAT(summary(events, "belief_"),
              ElementsAre("belief_created:button_1", "belief_created:lock_1", "belief_created:block_1",
                          "belief_created:human_hand",                           //
                          "belief_changed:human_hand:[\"position\"]",            // 0.8 s
                          "belief_changed:human_hand:[\"position\"]",            // 0.9 s
                          "belief_changed:button_1:[\"lit\"]",                   // 1.0 s
                          "belief_changed:human_hand:[\"position\"]",            // 1.0 s
                          "belief_changed:human_hand:[\"position\"]",            // 1.1 s
                          "belief_changed:human_hand:[\"position\"]",            // 1.6 s: withdrawn
                          "belief_changed:human_hand:[\"position\"]",            // 1.7 s
                          "belief_culled:block_1",                               // taken away at 1.5 s
                          "belief_culled:button_1", "belief_culled:lock_1",      // camera stale
                          "belief_created:button_1", "belief_created:lock_1"));  // camera back

  const Event* lit = first(events, "belief_changed", "button_1");
  ASSERT_NE(lit, nullptr);
  EXPECT_NEAR(lit->t, 1.0, 1e-9);
  EXPECT_EQ(lit->payload["lit"], true);
  EXPECT_EQ(lit->payload["colour"], "red");
  EXPECT_EQ(first(events, "belief_created", "lock_1")->payload["class"], "lock");
  EXPECT_EQ(first(events, "belief_created", "human_hand")->payload["agent"], "human");
  EXPECT_NEAR(first(events, "belief_culled", "block_1")->t, 2.0, 1e-9);
}

TEST(PerceptionBeliefs, BadReadingsAreDroppedAndCountedNeverPassedOn) {
  const auto events = run_demo();
  std::vector<std::string> reasons;
  for (const auto& e : events) {
    if (e.type == "percept_dropped") reasons.push_back(e.payload["reasons"]["camera"].begin().key());
  }
  EXPECT_THAT(reasons, ElementsAre("position not finite", "position out of range"));
  // Never passed on: no belief was made or moved by them.
  for (const auto& e : events) {
    if (e.type.rfind("belief_", 0) == 0 && e.payload.contains("position")) {
      for (const auto& x : e.payload["position"]) {
        ASSERT_TRUE(x.is_number());
        EXPECT_LT(std::abs(x.get<double>()), 1.0);
      }
    }
  }
}

TEST(PerceptionBeliefs, AStaleSensorIsReportedAndItsBeliefsAgeOut) {
  const auto events = run_demo();
  EXPECT_THAT(summary(events, "sensor_"), ElementsAre("sensor_stale:camera", "sensor_recovered:camera"));
  const Event* stale = first(events, "sensor_stale", "camera");
  EXPECT_NEAR(stale->t, 3.0, 1e-9);  // gap from 2.5 s, timeout 0.5 s
  EXPECT_GE(first(events, "belief_culled", "button_1")->t, stale->t - 1e-9);
  // The hand, seen by motion capture, is not culled.
  EXPECT_EQ(first(events, "belief_culled", "human_hand"), nullptr);
}

TEST(PerceptionBeliefs, SameSeedSameEventLog) {
  auto lines = [](const std::vector<Event>& events) {
    std::string out;
    for (const auto& e : events) out += e.to_json_line() + "\n";
    return out;
  };
  EXPECT_EQ(lines(run_demo(3)), lines(run_demo(3)));
  EXPECT_NE(lines(run_demo(3)), lines(run_demo(4)));  // the camera's noise is seeded
}
