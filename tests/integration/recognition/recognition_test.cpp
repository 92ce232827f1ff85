// configs/recognition.yaml end to end: the virtual human plays the button scenario, its
// suit is mapped onto Leo by the calibrated body maps, segmenter.pause cuts the mapped
// hands and head at pauses, and both matchers judge every chunk against Leo's own
// movements from its pose graph. The DTW matcher takes each press on a button for Leo's
// push and the wave for Leo's wave; every chunk gets exactly one word from each matcher;
// the same seed gives the same words.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "../../support/events.hpp"
#include "selfsim/config/config.hpp"
#include "selfsim/events/event_log.hpp"
#include "selfsim/runtime/runtime.hpp"

using namespace selfsim;
using test_support::of_type;

namespace {

std::vector<Event> run_recognition(std::uint64_t seed) {
  EventLog log;
  log.keep_in_memory();
  auto config = load_config(std::string(SELFSIM_SOURCE_DIR) + "/configs/recognition.yaml");
  config.seed = seed;
  Runtime runtime(std::move(config), log);
  runtime.run();
  return log.events();
}

const std::vector<Event>& recognition() {
  static const auto events = run_recognition(3);
  return events;
}

// The scenario's steps: [start, end] of the person's motion and what it was.
struct Step {
  double start = 0.0, end = 0.0;
  std::string kind;
};

std::vector<Step> steps(const std::vector<Event>& events) {
  std::vector<Step> out;
  for (const auto& e : events) {
    if (e.type == "human_motion_started") out.push_back({e.payload["start"].get<double>(), 1e9, ""});
    if (e.type == "human_motion_ended" && !out.empty()) out.back().end = e.t;
  }
  return out;
}

// What `matcher` decided for the chunks that start within the step.
std::set<std::string> decided(const std::vector<Event>& events, const std::string& matcher, const Step& step) {
  std::set<std::string> words;
  for (const auto& e : of_type(events, "motion_judged")) {
    if (e.payload["matcher"] != matcher) continue;
    const double start = e.payload["start"].get<double>();
    if (start < step.start - 0.2 || start > step.end) continue;
    words.insert(e.payload["decided"].is_null() ? "none" : e.payload["decided"].get<std::string>());
  }
  return words;
}

}  // namespace

TEST(Recognition, EveryChunkIsJudgedOnceByEachMatcher) {
  const auto& events = recognition();
  const auto paused = of_type(events, "motion_paused");
  ASSERT_GE(paused.size(), 7u) << "three presses, a press in the air, a wave and a point";
  for (const std::string matcher : {"dtw", "movement_axis"}) {
    std::size_t judged = 0;
    for (const auto& e : of_type(events, "motion_judged")) judged += e.payload["matcher"] == matcher ? 1 : 0;
    EXPECT_EQ(judged, paused.size()) << matcher;
  }
  // A decision is a motion_recognized or, at the end of a chunk, a motion_unknown.
  EXPECT_EQ(of_type(events, "motion_recognized").size() + of_type(events, "motion_unknown").size(), 2 * paused.size());
}

TEST(Recognition, TheDtwMatcherTakesEachPressOnAButtonForLeosPushAndTheWaveForItsWave) {
  const auto& events = recognition();
  const auto s = steps(events);
  // buttons.yaml: press red, pause, press blue (a slip), press green, press the air, wave,
  // point at blue, smile.
  ASSERT_GE(s.size(), 7u);
  for (const std::size_t press : {0u, 2u, 3u}) {
    EXPECT_EQ(decided(events, "dtw", s[press]), std::set<std::string>{"push"}) << "step " << press;
  }
  EXPECT_EQ(decided(events, "dtw", s[5]), std::set<std::string>{"wave"});
  // A push comes with the blend nearest to where it pressed.
  for (const auto& e : of_type(events, "motion_recognized")) {
    if (e.payload["matcher"] == "dtw" && e.payload["movement"] == "push") {
      EXPECT_TRUE(e.payload["parameters"].contains("x"));
      EXPECT_TRUE(e.payload["parameters"].contains("y"));
    }
  }
}

TEST(Recognition, TheSameSeedGivesTheSameWords) {
  const auto again = run_recognition(3);
  const auto a = of_type(recognition(), "motion_judged");
  const auto b = of_type(again, "motion_judged");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].payload, b[i].payload) << i;
}
