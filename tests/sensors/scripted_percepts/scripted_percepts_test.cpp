// sensor.scripted_percepts: a scenario plays as written, its glitches' bad readings
// included, and a scenario file with mistakes is refused with every one of them at once,
// each with its file:line:column.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../../support/component_rig.hpp"
#include "selfsim/perception_system/percept_datum.hpp"

using ::testing::HasSubstr;
using namespace selfsim;
namespace ps = selfsim::perception_system;

namespace {

const std::string kPlugin = std::string(SELFSIM_PLUGIN_DIR) + "/selfsim_scripted_percepts.so";

// Writes a scenario file in the test's own temp folder and returns its path.
std::string write_scenario(const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("selfsim_scripted_percepts_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = dir / "scenario.yaml";
  std::ofstream(path) << text;
  return path.string();
}

// The error making a sensor with `scenario` gives ("" when none).
std::string error_of(const std::string& scenario) {
  try {
    test_support::ComponentRig rig(kPlugin, "sensor.scripted_percepts", {{"scenario", scenario}}, "camera");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(ScriptedPercepts, PlaysTheScenarioWithItsGlitches) {
  const std::string file = write_scenario(
      "objects:\n  - {id: button_1, class: button, position: [0.3, 0.1, 0], lit: false}\n"
      "changes:\n  - {t: 0.2, object: button_1, lit: true}\n"
      "glitches:\n  - {t: 0.1, object: button_1, position: [.nan, 0, 0]}\n");
  test_support::ComponentRig rig(kPlugin, "sensor.scripted_percepts", {{"scenario", file}}, "camera");
  auto percepts = rig.consume<ps::PerceptDatum>("percepts");
  rig.start();
  // The one datum of a tick (the sensor posts one per visible object and tick).
  const auto datum = [&](std::uint64_t tick) {
    rig.tick(tick, 0.1);
    EXPECT_EQ(percepts.events().size(), 1u) << "tick " << tick;
    return percepts.events().empty() ? ps::PerceptDatum{} : percepts.events().front();
  };
  const ps::PerceptDatum first = datum(0);
  EXPECT_EQ(first.id_hint, "button_1");
  EXPECT_EQ(first.object_class, "button");
  EXPECT_EQ(first.lit, false);
  const ps::PerceptDatum glitch = datum(1);  // t = 0.1: the glitch, one reading
  ASSERT_TRUE(glitch.position);
  EXPECT_TRUE(std::isnan((*glitch.position)[0]));
  const ps::PerceptDatum lit = datum(2);  // t = 0.2: lit from now on, the position as before
  EXPECT_EQ(lit.lit, true);
  ASSERT_TRUE(lit.position);
  EXPECT_DOUBLE_EQ((*lit.position)[0], 0.3);
}

TEST(ScriptedPercepts, AScenarioReportsEveryMistakeAtOnce) {
  // An unknown key in an object and a change naming no object: both, one a line.
  const std::string file = write_scenario(
      "objects:\n  - {id: button_1, class: button, positon: [0.3, 0.1, 0]}\n"
      "changes:\n  - {t: 1.0, object: buton_1, lit: true}\n");
  EXPECT_THAT(error_of(file),
              HasSubstr(file + ":2:35: unknown key 'positon' in object 'button_1' (did you mean 'position'?)\n" + file +
                        ":4:22: change 1 names no object of the scenario ('buton_1') (did you mean 'button_1'?)"));
}

TEST(ScriptedPercepts, ValuesOfTheWrongKindAreNamed) {
  const std::string file = write_scenario(
      "objects:\n  - {id: lamp, lit: maybe, modality: smell}\n"
      "gaps:\n  - {from: soon}\n");
  const std::string what = error_of(file);
  EXPECT_THAT(what, HasSubstr(file + ":2:21: 'lit' of object 'lamp' must be true or false, not 'maybe'"));
  EXPECT_THAT(what, HasSubstr(file + ":2:38: unknown modality 'smell' of object 'lamp'"));
  EXPECT_THAT(what, HasSubstr(file + ":4:12: 'from' of gap 1 must be a number, not 'soon'"));
  EXPECT_THAT(what, HasSubstr(file + ":4:5: gap 1 needs 'until'"));
  EXPECT_THAT(error_of(write_scenario("- just a list\n")), HasSubstr(":1:1: a scenario is a mapping with 'objects'"));
}

}  // namespace
