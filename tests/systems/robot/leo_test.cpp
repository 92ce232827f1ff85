// Leo's model (configs/robots/leo): 63 degrees of freedom, systematic names, plausible
// limits, mixed mesh formats, mirrored arms, and a fingertip that reaches the table.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>
#include <set>

#include "selfsim/robot/robot_model.hpp"

namespace selfsim::robot {
namespace {

const std::filesystem::path kLeo = std::filesystem::path(SELFSIM_SOURCE_DIR) / "configs/robots/leo/leo.urdf";

const RobotModel& leo() {
  static const RobotModel model = RobotModel::load(kLeo);
  return model;
}

// The degrees of freedom between `link` and the root.
std::vector<std::string> dof_chain(const RobotModel& model, std::string_view link) {
  std::vector<std::string> out;
  std::size_t at = model.link_index(link);
  while (model.links()[at].parent_joint) {
    const Joint& j = model.joints()[*model.links()[at].parent_joint];
    if (j.dof) out.insert(out.begin(), j.name);
    at = j.parent_link;
  }
  return out;
}

TEST(Leo, HasSixtyThreeDegreesOfFreedom) {
  const RobotModel& model = leo();
  EXPECT_EQ(model.name(), "leo");
  EXPECT_EQ(model.dof(), 63u);
  EXPECT_EQ(model.links().size(), 68u);
  EXPECT_EQ(model.joints().size(), 67u);
  EXPECT_EQ(model.links()[model.root_link()].name, "base_link");
}

TEST(Leo, ArmsAreSixDofChainsEndingInFingertips) {
  const RobotModel& model = leo();
  for (const std::string side : {"right", "left"}) {
    SCOPED_TRACE(side);
    EXPECT_EQ(dof_chain(model, side + "_hand"),
              (std::vector<std::string>{"torso_yaw", "torso_pitch", side + "_shoulder_pitch", side + "_shoulder_roll",
                                        side + "_shoulder_yaw", side + "_elbow", side + "_wrist_roll",
                                        side + "_wrist_pitch"}));
    const auto tip = dof_chain(model, side + "_fingertip");
    EXPECT_EQ(tip.size(), 9u);
    EXPECT_EQ(tip.back(), side + "_index");
    const Joint& distal = model.joint(side + "_index_distal");
    ASSERT_TRUE(distal.mimic.has_value());
    EXPECT_EQ(model.joints()[distal.mimic->joint].name, side + "_index");
  }
}

TEST(Leo, NamesTheHeadAndFaceSystematically) {
  const RobotModel& model = leo();
  for (const char* name : {"torso_yaw", "torso_pitch", "neck_yaw", "neck_pitch", "neck_roll", "head_pitch", "jaw",
                           "nose_wrinkle", "chin", "upper_lip", "lower_lip"}) {
    EXPECT_TRUE(model.find_dof(name).has_value()) << name;
  }
  for (const std::string side : {"right_", "left_"}) {
    for (const char* part : {"ear_pitch",
                             "ear_roll",
                             "eye_yaw",
                             "eye_pitch",
                             "upper_eyelid",
                             "upper_eyelid_roll",
                             "lower_eyelid",
                             "brow_inner",
                             "brow_middle",
                             "brow_outer",
                             "cheek",
                             "mouth_corner_raise",
                             "mouth_corner_stretch",
                             "upper_lip",
                             "lower_lip",
                             "thumb_yaw",
                             "thumb_flex",
                             "index",
                             "middle",
                             "ring"}) {
      EXPECT_TRUE(model.find_dof(side + part).has_value()) << side + part;
    }
  }
  EXPECT_EQ(dof_chain(model, "head"), (std::vector<std::string>{"torso_yaw", "torso_pitch", "neck_yaw", "neck_pitch",
                                                                "neck_roll", "head_pitch"}));
}

TEST(Leo, LimitsArePlausible) {
  const RobotModel& model = leo();
  for (std::size_t i = 0; i < model.dof(); ++i) {
    const Joint& j = model.joints()[model.dof_joints()[i]];
    SCOPED_TRACE(j.name);
    EXPECT_NE(j.type, JointType::Continuous);
    EXPECT_LT(j.limits.lower, j.limits.upper);
    EXPECT_LE(j.limits.lower, 0.0);  // the zero pose is inside every range
    EXPECT_GE(j.limits.upper, 0.0);
    EXPECT_GT(j.limits.velocity, 0.0);
    EXPECT_GT(j.limits.effort, 0.0);
    if (j.type == JointType::Prismatic) {
      EXPECT_LE(j.limits.upper - j.limits.lower, 0.03);  // face parts move millimetres
      EXPECT_LE(j.limits.velocity, 0.2);
    } else {
      EXPECT_LE(j.limits.upper - j.limits.lower, 2 * std::numbers::pi);
      EXPECT_LE(j.limits.velocity, 10.0);
    }
  }
  EXPECT_DOUBLE_EQ(model.joint("right_elbow").limits.lower, 0.0);
  EXPECT_GT(model.joint("right_elbow").limits.upper, 2.0);
  EXPECT_TRUE(model.within_position_limits(model.neutral_configuration()));
}

TEST(Leo, BodyCollidesAsMeshesInThreeFormats) {
  const RobotModel& model = leo();
  std::set<std::string> formats;
  for (const MeshShape* m : model.meshes()) formats.insert(m->path.extension().string());
  EXPECT_EQ(formats, (std::set<std::string>{".dae", ".obj", ".stl"}));

  for (const char* name :
       {"hips", "torso", "right_upper_arm", "left_forearm", "right_hand", "neck", "head", "left_ear", "jaw"}) {
    const Link& link = model.link(name);
    ASSERT_FALSE(link.collisions.empty()) << name;
    ASSERT_NE(link.collisions[0].mesh(), nullptr) << name;
    EXPECT_GT(link.collisions[0].mesh()->mesh->vertices.size(), 20u) << name;
  }
  EXPECT_EQ(model.link("base_link").collisions.at(0).kind(), "box");
  EXPECT_EQ(model.link("right_index_finger").collisions.at(0).kind(), "cylinder");
  EXPECT_TRUE(model.link("left_eye").collisions.empty());  // face parts are visual only
  EXPECT_FALSE(model.link("left_eye").visuals.empty());
  // Every link with a collision mesh has a visual too.
  for (const Link& link : model.links()) {
    if (!link.collisions.empty()) {
      EXPECT_FALSE(link.visuals.empty()) << link.name;
    }
  }
}

TEST(Leo, YUpHeadComesOutUpright) {
  // head.dae is written Y_UP: an egg 0.15 m tall standing on the head joint.
  const Geometry& head = leo().link("head").collisions.at(0);
  ASSERT_EQ(head.mesh()->path.filename(), "head.dae");
  const Eigen::AlignedBox3d box = head.mesh()->mesh->bounds();
  EXPECT_NEAR(box.min().z(), -0.005, 1e-4);
  EXPECT_NEAR(box.max().z(), 0.145, 1e-4);
  EXPECT_NEAR(box.max().x(), 0.095, 1e-3);  // the face is forward
  EXPECT_NEAR(box.max().y(), 0.08, 1e-3);
}

TEST(Leo, StandsBehindTheTable) {
  const RobotModel& model = leo();
  const auto poses = model.forward_kinematics(model.neutral_configuration());
  const auto at = [&](const char* link) { return poses[model.link_index(link)].translation(); };
  EXPECT_NEAR(at("right_shoulder_pitch_link").z(), 0.37, 1e-9);
  EXPECT_NEAR(at("right_shoulder_pitch_link").y(), -0.165, 1e-9);
  EXPECT_NEAR(at("left_shoulder_pitch_link").y(), 0.165, 1e-9);
  // Arms hang: fingertips 0.465 m below the shoulders.
  EXPECT_NEAR(at("right_fingertip").z(), 0.37 - 0.465, 0.01);
  EXPECT_NEAR(at("left_fingertip").y(), -at("right_fingertip").y(), 1e-12);
  // About 0.8 m tall from the table top to the ears' tips.
  const Eigen::AlignedBox3d head = model.link("head").collisions[0].mesh()->mesh->bounds();
  EXPECT_NEAR(at("head").z() + head.max().z(), 0.665, 0.01);
  const TriangleMesh ear = model.link("left_ear").collisions[0].mesh_in_link_frame();
  EXPECT_NEAR(at("left_ear").z() + ear.bounds().max().z(), 0.78, 0.03);
}

TEST(Leo, ReachesTheTableInFrontOfIt) {
  // The reach pose of configs/robots/leo/README.md.
  const RobotModel& model = leo();
  const Eigen::VectorXd q = model.configuration(
      {{"torso_pitch", 0.2}, {"right_shoulder_pitch", 0.4354}, {"right_elbow", 0.6}, {"right_wrist_pitch", 0.0}});
  ASSERT_TRUE(model.within_position_limits(q));
  const Eigen::Vector3d tip = model.link_pose(q, "right_fingertip").translation();
  EXPECT_NEAR(tip.z(), 0.01, 0.002);  // just above the table top (z = 0)
  EXPECT_GT(tip.x(), 0.10 + 0.15);    // well past the table's near edge (x = 0.10)
  EXPECT_NEAR(tip.y(), -0.165, 0.02);
}

TEST(Leo, ArmsMirrorEachOther) {
  const RobotModel& model = leo();
  std::map<std::string, double, std::less<>> positions;
  const std::vector<std::pair<std::string, double>> arm = {
      {"shoulder_pitch", 0.5}, {"shoulder_roll", 0.4}, {"shoulder_yaw", 0.3}, {"elbow", 0.8},
      {"wrist_roll", 0.5},     {"wrist_pitch", 0.3},   {"index", 0.5},        {"thumb_yaw", 0.4}};
  for (const auto& [joint, value] : arm) {
    positions["right_" + joint] = value;
    positions["left_" + joint] = value;
  }
  const auto poses = model.forward_kinematics(model.configuration(positions));
  for (const char* part : {"_fingertip", "_hand", "_thumb", "_forearm"}) {
    const Eigen::Vector3d right = poses[model.link_index(std::string("right") + part)].translation();
    const Eigen::Vector3d left = poses[model.link_index(std::string("left") + part)].translation();
    EXPECT_NEAR(left.x(), right.x(), 1e-12) << part;
    EXPECT_NEAR(left.y(), -right.y(), 1e-12) << part;
    EXPECT_NEAR(left.z(), right.z(), 1e-12) << part;
  }
  // Positive shoulder roll lifts the arm away from the body, on both sides.
  const auto lifted =
      model.forward_kinematics(model.configuration({{"right_shoulder_roll", 1.0}, {"left_shoulder_roll", 1.0}}));
  EXPECT_LT(lifted[model.link_index("right_hand")].translation().y(), -0.3);
  EXPECT_GT(lifted[model.link_index("left_hand")].translation().y(), 0.3);
  // Positive shoulder pitch raises the arm forward.
  const auto forward = model.forward_kinematics(model.configuration({{"right_shoulder_pitch", 1.57}}));
  EXPECT_GT(forward[model.link_index("right_hand")].translation().x(), 0.3);
}

}  // namespace
}  // namespace selfsim::robot
