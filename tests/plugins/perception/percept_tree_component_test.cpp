// percept.tree in a running system: collections per datum, bad input dropped and
// counted, sensor_stale after the timeout, tree errors at validation with file:line:col.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "selfsim/perception_system/percept_datum.hpp"
#include "selfsim/runtime/runtime.hpp"

using namespace selfsim;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

fs::path write(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("selfsim_percept_tree_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

const char* kScenario = R"(objects:
  - {id: button_1, class: button, position: [0.3, 0.1, 0], colour: [5, 0.9, 0.8], lit: false}
glitches:
  - {t: 0.2, object: button_1, position: [.nan, 0, 0]}
  - {t: 0.3, object: button_1, colour: [5, 2, 0.8]}
gaps:
  - {from: 0.5, until: 2.0}
)";

Config config(const std::string& tree_text) {
  const fs::path scenario = write("scenario.yaml", kScenario);
  const fs::path tree = write("tree.yaml", tree_text);
  return parse_config(std::string(R"(plugins: {load: [scripted_percepts, perception]}
scheduler: {rate_hz: 10, clock: sim, duration_s: 1.5}
components:
  - {name: camera, type: sensor.scripted_percepts, params: {scenario: )") +
                          scenario.string() + R"(}}
  - {name: perception, type: percept.tree, params: {file: )" +
                          tree.string() + R"(, stale_after_s: 0.45}}
)",
                      "percept_tree_test.yaml");
}

std::vector<Event> of_type(const EventLog& log, const std::string& type) {
  std::vector<Event> out;
  for (const auto& e : log.events()) {
    if (e.type == type) out.push_back(e);
  }
  return out;
}

}  // namespace

TEST(PerceptTreeComponent, DropsBadReadingsCountsThemAndReportsAStaleSensor) {
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(config("percepts:\n  - {kind: visual, children: [{kind: colour, name: red, h: [340, 20]}]}\n"), log);
  runtime.run();
  const auto dropped = of_type(log, "percept_dropped");
  ASSERT_EQ(dropped.size(), 2u);
  EXPECT_EQ(dropped[0].payload["reasons"]["camera"]["position not finite"], 1);
  EXPECT_EQ(dropped[1].payload["reasons"]["camera"]["colour out of range"], 1);
  EXPECT_EQ(dropped[1].payload["total"], 2);
  const auto stale = of_type(log, "sensor_stale");
  ASSERT_EQ(stale.size(), 1u);
  EXPECT_EQ(stale[0].payload["sensor"], "camera");
  EXPECT_NEAR(stale[0].t, 0.9, 1e-9);                      // last datum at 0.4; silent for more than 0.45 s
  EXPECT_EQ(of_type(log, "sensor_recovered").size(), 0u);  // the gap lasts beyond the run

  auto* channel = runtime.bus().consume<perception_system::PerceptionStats>("test", "collections.stats").latest();
  ASSERT_NE(channel, nullptr);
  EXPECT_EQ(channel->dropped, 2u);
  EXPECT_EQ(channel->accepted, 3u);  // ticks 0, 0.1, 0.4
  EXPECT_EQ(channel->stale_sensors, std::vector<std::string>{"camera"});
}

TEST(PerceptTreeComponent, ATreeErrorIsReportedAtValidationWithItsLocation) {
  EventLog log;
  Runtime runtime(config("percepts:\n  - {kind: visual}\n  - {kind: colr}\n"), log);
  try {
    runtime.prepare();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("tree.yaml:3:5"));
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'colour'?"));
  }
}
