// actions.motor_babbling's bad configurations, each a sentence naming what is wrong: a zone
// the zones file lacks, a zone the pose graph has no basis set or held-out poses for, a
// zones file for another robot, a window longer than the hold, an unknown mapper.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "../../support/component_rig.hpp"
#include "../../support/files.hpp"

namespace {

using selfsim::RobotModelRef;
using selfsim::test_support::ComponentRig;
using ::testing::HasSubstr;

const std::string kPlugin = std::string(SELFSIM_PLUGIN_DIR) + "/selfsim_mapping.so";
const std::string kLeoDir = std::string(SELFSIM_SOURCE_DIR) + "/configs/robots/leo";

std::string problem_of(nlohmann::json params) {
  params.emplace("graph", kLeoDir + "/posegraph.yaml");
  params.emplace("zones_file", kLeoDir + "/body_zones.yaml");
  try {
    ComponentRig rig(kPlugin, "actions.motor_babbling", params, "babbling", RobotModelRef{kLeoDir + "/leo.urdf", {}});
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(BabblingComponent, LeosZonesAreReady) {
  EXPECT_EQ(problem_of({}), "") << "right arm, left arm and torso by default";
}

TEST(BabblingComponent, BadConfigurationsAreNamed) {
  EXPECT_THAT(problem_of({{"zones", std::vector<std::string>{"right_armm"}}}), HasSubstr("did you mean 'right_arm'"));
  EXPECT_THAT(problem_of({{"zones", std::vector<std::string>{"head"}}}),
              HasSubstr("no held_out poses for zone 'head'"));
  EXPECT_EQ(problem_of({{"zones", std::vector<std::string>{"head"}}, {"held_out", false}}), "");
  EXPECT_THAT(problem_of({{"window_s", 5.0}}), HasSubstr("longer than hold_s"));
  const auto dir = selfsim::test_support::scratch_dir("babbling_component");
  std::ofstream(dir / "zones.yaml") << "robot: baxter\nzones:\n  right_arm:\n    defaults:\n"
                                       "      - {joint: right_elbow, channel: right_elbow.Xrotation, gain: 0.01}\n";
  EXPECT_THAT(
      problem_of({{"zones_file", (dir / "zones.yaml").string()}, {"zones", std::vector<std::string>{"right_arm"}}}),
      HasSubstr("describes robot 'baxter', but the run's robot is 'leo'"));
  std::filesystem::remove_all(dir);
}

}  // namespace
