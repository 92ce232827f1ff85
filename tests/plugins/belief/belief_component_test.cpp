// belief.system in a running system: beliefs from percept collections, the snapshot on
// the bus, the shared BeliefSystem with histories, and bad parameters refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "selfsim/belief_system/belief_system.hpp"
#include "selfsim/runtime/runtime.hpp"

using namespace selfsim;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

fs::path write(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("selfsim_belief_component_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

Config config(const std::string& belief_params) {
  const fs::path scenario = write("scenario.yaml", R"(objects:
  - {id: button_1, class: button, position: [0.30, 0.1, 0], lit: false}
  - {id: lock_1, class: lock, position: [0.31, 0.1, 0]}
changes:
  - {t: 0.3, object: button_1, lit: true}
  - {t: 0.5, object: lock_1, visible: false}
)");
  return parse_config(std::string(R"(plugins: {load: [scripted_percepts, perception, belief]}
scheduler: {rate_hz: 10, clock: sim, duration_s: 1.0}
components:
  - {name: camera, type: sensor.scripted_percepts, params: {scenario: )") +
                          scenario.string() + R"(}}
  - name: perception
    type: percept.tree
    params:
      tree: [{kind: visual, children: [{kind: position}, {kind: object_class, name: button}, {kind: object_class, name: lock}, {kind: lit}]}]
  - {name: beliefs, type: belief.system, params: {)" +
                          belief_params + R"(}}
)",
                      "belief_test.yaml");
}

std::vector<std::string> belief_events(const EventLog& log) {
  std::vector<std::string> out;
  for (const auto& e : log.events()) {
    if (e.type.rfind("belief_", 0) == 0) out.push_back(e.type + ":" + e.payload.value("id", ""));
  }
  return out;
}

}  // namespace

TEST(BeliefComponent, KeepsBeliefsWithHistoriesAndCullsTheVanished) {
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(config("cull_after_s: 0.25"), log);
  runtime.run();
  EXPECT_THAT(belief_events(log), ::testing::ElementsAre("belief_created:button_1", "belief_created:lock_1",
                                                         "belief_changed:button_1", "belief_culled:lock_1"));
  const auto* snapshot = runtime.bus().consume<belief_system::BeliefSnapshot>("test", "beliefs").latest();
  ASSERT_NE(snapshot, nullptr);
  ASSERT_EQ(snapshot->beliefs.size(), 1u);
  EXPECT_EQ(snapshot->beliefs[0].id, "button_1");
  EXPECT_EQ(snapshot->beliefs[0].lit, std::optional<bool>(true));
  EXPECT_EQ(snapshot->culled, 1u);

  auto system = runtime.services().find<belief_system::BeliefSystem>("beliefs");
  ASSERT_NE(system, nullptr);
  const belief_system::Belief* button = system->find("button_1");
  ASSERT_NE(button, nullptr);
  EXPECT_EQ(button->lit_at(0.25), std::optional<bool>(false));  // what it was before it lit
  EXPECT_EQ(button->lit_at(0.35), std::optional<bool>(true));
}

TEST(BeliefComponent, RefusesAnUnknownMetricWithTheNearestName) {
  EventLog log;
  Runtime runtime(config("metrics: [distanse, type]"), log);
  try {
    runtime.prepare();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'distance'?"));
  }
}
