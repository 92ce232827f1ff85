// Zones files: Leo's own (every zone a valid layout of Leo's joints, each arm's six joints
// read by six channels, the effector a link of Leo), and every mistake of a hand-written
// one reported at its line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "selfsim/mapping/zone_file.hpp"
#include "selfsim/robot/robot_model.hpp"
#include "selfsim/util/error.hpp"

namespace {

namespace mapping = selfsim::mapping;
using ::testing::HasSubstr;

std::string problems_of(const std::string& yaml) {
  try {
    (void)mapping::parse_zones(yaml, "zones.yaml");
  } catch (const selfsim::Error& e) {
    return e.what();
  }
  return "";
}

TEST(ZoneFile, LeosZonesAreLeosJoints) {
  const auto dir = std::filesystem::path(SELFSIM_SOURCE_DIR) / "configs/robots/leo";
  const auto zones = mapping::load_zones(dir / "body_zones.yaml");
  const auto leo = selfsim::robot::RobotModel::load(dir / "leo.urdf");
  ASSERT_GE(zones.size(), 3u);
  for (const auto& z : zones) {
    SCOPED_TRACE(z.layout.zone);
    EXPECT_EQ(z.layout.robot, leo.name());
    EXPECT_NO_THROW(z.layout.validate());
    for (const auto& joint : z.layout.joints) EXPECT_TRUE(leo.find_dof(joint).has_value()) << joint;
    EXPECT_TRUE(leo.find_link(z.effector).has_value()) << z.effector;
  }
  const auto& arm = mapping::find_zone(zones, "right_arm", "body_zones.yaml");
  EXPECT_EQ(arm.layout.joints.size(), 6u) << "shoulder (3), elbow, wrist (2)";
  EXPECT_EQ(arm.layout.channels.size(), 6u);
  EXPECT_EQ(mapping::find_zone(zones, "torso", "body_zones.yaml").layout.joints.size(), 2u);
  try {
    (void)mapping::find_zone(zones, "right_armm", "body_zones.yaml");
    FAIL();
  } catch (const selfsim::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("did you mean 'right_arm'"));
  }
}

TEST(ZoneFile, ExtraChannelsFollowTheDefaults) {
  const auto zones = mapping::parse_zones(
      "robot: r\nzones:\n  head:\n    defaults:\n      - {joint: pan, channel: neck.Yrotation, gain: 0.0174}\n"
      "    extra_channels: [neck.Xrotation]\n",
      "zones.yaml");
  ASSERT_EQ(zones.size(), 1u);
  EXPECT_EQ(zones[0].layout.channels, (std::vector<std::string>{"neck.Yrotation", "neck.Xrotation"}));
  EXPECT_EQ(zones[0].layout.defaults[0].offset, 0.0);
  EXPECT_EQ(zones[0].effector, "");
}

TEST(ZoneFile, MistakesAreReportedAtTheirLine) {
  EXPECT_THAT(problems_of("robot: r\nzones:\n  arm:\n    defaults:\n      - {joint: a, channel: c, gain: 0}\n"),
              HasSubstr("zones.yaml:5:"));
  EXPECT_THAT(problems_of("robot: r\nzones:\n  arm:\n    defaults:\n      - {joint: a, channel: c, gain: 0}\n"),
              HasSubstr("ignores its channel"));
  EXPECT_THAT(problems_of("robot: r\nzones:\n  arm:\n    defaults:\n      - {joint: a, channel: c, gain: 1}\n"
                          "      - {joint: a, channel: d, gain: 1}\n"),
              HasSubstr("zones.yaml:6:"));
  EXPECT_THAT(problems_of("robot: r\nzones:\n  arm:\n    defaults:\n      - {joint: a, channel: c, gain: 1}\n"
                          "  other:\n    defaults:\n      - {joint: a, channel: d, gain: 1}\n"),
              HasSubstr("already in another zone"));
  EXPECT_THAT(problems_of("robot: r\nzones:\n  arm:\n    defualts: []\n"), HasSubstr("did you mean 'defaults'"));
  EXPECT_THAT(problems_of("robot: r\nzones:\n  arm:\n    defaults: []\n"), HasSubstr("needs 'defaults'"));
  EXPECT_THAT(problems_of("robot: r\nzones: {}\n"), HasSubstr("'zones' must be"));
  EXPECT_THAT(problems_of("robot: [r\n"), HasSubstr("zones.yaml:"));
  EXPECT_THROW((void)mapping::load_zones("no/such/zones.yaml"), selfsim::Error);
}

}  // namespace
