// Every bad input gives one sentence naming the file (and line where known) and what is
// wrong with it: a missing file, malformed XML, a revolute joint without limits, a
// missing or unreadable mesh, an unknown package, unsupported joints, bad mimics.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "selfsim/robot/robot_model.hpp"

namespace selfsim::robot {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

const std::filesystem::path kData = std::filesystem::path(SELFSIM_SOURCE_DIR) / "tests/systems/robot/data";

// The error loading `file` gives; fails the test if it loads.
RobotModelError error_of(const std::filesystem::path& file, const LoadOptions& options = {}) {
  try {
    (void)RobotModel::load(file, options);
  } catch (const RobotModelError& e) {
    return e;
  }
  ADD_FAILURE() << file << " loaded without error";
  return RobotModelError(SourceLocation{}, "");
}

TEST(UrdfErrors, MissingFile) {
  const auto file = kData / "no_such_robot.urdf";
  const RobotModelError e = error_of(file);
  EXPECT_EQ(e.where().file, file.string());
  EXPECT_THAT(e.what(), AllOf(HasSubstr("no_such_robot.urdf"), HasSubstr("does not exist")));
}

TEST(UrdfErrors, MalformedXmlNamesFileLineAndUrdfdomsMessage) {
  const RobotModelError e = error_of(kData / "malformed.urdf");
  EXPECT_THAT(e.what(), AllOf(HasSubstr("malformed.urdf"), HasSubstr("malformed XML"), HasSubstr("urdfdom:")));
  EXPECT_GT(e.where().line, 0);
}

TEST(UrdfErrors, RevoluteWithoutLimitsNamesJointAndFile) {
  const RobotModelError e = error_of(kData / "no_limits.urdf");
  EXPECT_THAT(e.what(), AllOf(HasSubstr("no_limits.urdf:5"), HasSubstr("joint 'elbow'"), HasSubstr("revolute"),
                              HasSubstr("<limit")));
}

TEST(UrdfErrors, MissingMeshNamesLinkAndPath) {
  const RobotModelError e = error_of(kData / "missing_mesh.urdf");
  EXPECT_THAT(e.what(), AllOf(HasSubstr("missing_mesh.urdf:4"), HasSubstr("link 'forearm'"),
                              HasSubstr("meshes/no_such_forearm.stl"), HasSubstr("not found"),
                              HasSubstr((kData / "meshes/no_such_forearm.stl").string())));
}

TEST(UrdfErrors, UnreadableMeshGivesAssimpsMessageWithLinkAndPath) {
  const RobotModelError e = error_of(kData / "bad_mesh.urdf");
  EXPECT_THAT(e.what(), AllOf(HasSubstr("bad_mesh.urdf:4"), HasSubstr("link 'hand'"), HasSubstr("collision mesh"),
                              HasSubstr((kData / "meshes/broken.stl").string()), HasSubstr("assimp"),
                              HasSubstr("STL")));  // assimp: "Failed to determine STL storage representation"
}

TEST(UrdfErrors, AMissingVisualMeshIsLeftOutAndTheModelStillLoads) {
  // The guard needs collision geometry only; robot packages often lack a visual mesh.
  const RobotModel model = RobotModel::load(kData / "missing_visual_mesh.urdf");
  const Link& pedestal = model.link("pedestal");
  ASSERT_EQ(pedestal.collisions.size(), 1u);
  ASSERT_EQ(pedestal.visuals.size(), 1u);  // the box; the missing mesh is left out
  EXPECT_TRUE(std::holds_alternative<Box>(pedestal.visuals[0].shape));
}

TEST(UrdfErrors, UnknownPackageNamesThePackageAndTheKnownOnes) {
  LoadOptions options;
  options.package_paths["testpkg"] = kData / "testpkg";
  const RobotModelError e = error_of(kData / "unknown_package.urdf", options);
  EXPECT_THAT(e.what(), AllOf(HasSubstr("link 'base'"), HasSubstr("package 'nowhere'"), HasSubstr("testpkg")));
}

TEST(UrdfErrors, FloatingJointsAreRefused) {
  const RobotModelError e = error_of(kData / "floating.urdf");
  EXPECT_THAT(e.what(), AllOf(HasSubstr("floating.urdf:5"), HasSubstr("joint 'free'"), HasSubstr("floating")));
}

TEST(UrdfErrors, MimicOfUnknownJoint) {
  const RobotModelError e = error_of(kData / "bad_mimic.urdf");
  EXPECT_THAT(e.what(), AllOf(HasSubstr("joint 'j'"), HasSubstr("no_such_joint")));
}

TEST(UrdfErrors, UrdfdomsOwnChecksAreSurfaced) {
  const RobotModelError e = error_of(kData / "two_roots.urdf");
  EXPECT_THAT(e.what(), AllOf(HasSubstr("two_roots.urdf"), HasSubstr("urdfdom:")));
}

TEST(UrdfErrors, TextThatIsNotARobot) {
  EXPECT_THROW((void)RobotModel::parse("<html/>", "page.html", kData), RobotModelError);
  try {
    (void)RobotModel::parse(
        "<robot name='r'><link name='a'/><joint name='j' type='revolute'>"
        "<parent link='a'/><child link='b'/><limit lower='1' upper='0' effort='1' velocity='1'/>"
        "</joint><link name='b'/></robot>",
        "inline.urdf", kData);
    FAIL();
  } catch (const RobotModelError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("inline.urdf:1"), HasSubstr("joint 'j'"), HasSubstr("lower limit")));
  }
}

}  // namespace
}  // namespace selfsim::robot
