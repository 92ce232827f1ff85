// mapper.* as a component on Leo: a mapping file fitted to a simulated suit maps each
// motion-capture frame onto Leo's joints, and Leo's own model in that pose gives the
// person's hands and head; an incomplete frame is skipped and counted, never mapped.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "../../support/component_rig.hpp"
#include "selfsim/mapping/mapping_file.hpp"
#include "selfsim/mapping/other_body.hpp"
#include "selfsim/mapping/zone_mapper.hpp"
#include "selfsim/mocap/mocap_frame.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace {

namespace fs = std::filesystem;
namespace mapping = selfsim::mapping;
using selfsim::RobotModelRef;
using selfsim::mocap::MocapFrame;
using selfsim::test_support::ComponentRig;
using ::testing::HasSubstr;

const std::string kPlugin = std::string(SELFSIM_PLUGIN_DIR) + "/selfsim_mapping.so";
const std::string kLeo = std::string(SELFSIM_SOURCE_DIR) + "/configs/robots/leo/leo.urdf";
constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

const std::vector<std::string> kJoints = {"right_shoulder_pitch", "right_shoulder_roll", "right_shoulder_yaw",
                                          "right_elbow"};
const std::vector<std::string> kChannels = {"right_shoulder.Xrotation", "right_shoulder.Zrotation",
                                            "right_shoulder.Yrotation", "right_elbow.Xrotation"};

// A suit that reads each joint in degrees with its own offset, gain and sign, and a bend.
double suit_reading(std::size_t j, double angle) {
  const double deg = angle * kDegPerRad;
  const double gain[] = {1.1, -0.9, 1.05, 0.95}, offset[] = {4.0, -7.0, 2.0, 10.0};
  return offset[j] + gain[j] * deg + 0.1 * deg * std::abs(deg) / 90.0;
}

mapping::ZoneLayout right_arm(const std::string& robot = "leo") {
  mapping::ZoneLayout layout{.robot = robot, .zone = "right_arm", .channels = kChannels, .joints = kJoints};
  const double signs[] = {1.0, -1.0, 1.0, 1.0};
  for (std::size_t j = 0; j < kJoints.size(); ++j)
    layout.defaults.push_back({kJoints[j], kChannels[j], signs[j] / kDegPerRad, 0.0});
  return layout;
}

Eigen::VectorXd arm_pose(std::mt19937_64& random) {
  std::uniform_real_distribution<double> pitch(0.0, 1.6), roll(0.0, 1.0), yaw(-0.5, 0.5), elbow(0.2, 1.6);
  Eigen::VectorXd q(4);
  q << pitch(random), roll(random), yaw(random), elbow(random);
  return q;
}

std::string write_mapping(const std::string& kind, const std::string& robot = "leo") {
  std::mt19937_64 random(7);
  std::vector<mapping::TrainingSample> samples;
  for (int i = 0; i < 30; ++i) {
    const Eigen::VectorXd q = arm_pose(random);
    Eigen::VectorXd reading(4);
    for (std::size_t j = 0; j < 4; ++j)
      reading[static_cast<Eigen::Index>(j)] = suit_reading(j, q[static_cast<Eigen::Index>(j)]);
    samples.push_back({reading, q});
  }
  auto mapper = mapping::make_mapper(kind);
  mapper->fit(right_arm(robot), samples);
  const fs::path file = fs::temp_directory_path() / ("selfsim_mapper_component_" + kind + "_" + robot + ".yaml");
  mapping::save_mapping(*mapper, file);
  return file.string();
}

MocapFrame frame_of(const Eigen::VectorXd& q, double t) {
  static const auto channels = std::make_shared<const std::vector<std::string>>(
      std::vector<std::string>{"hips.Xposition", kChannels[3], kChannels[1], kChannels[0], kChannels[2]});
  MocapFrame frame{.t = t, .source = "test", .channels = channels};
  frame.values = {0.02, suit_reading(3, q[3]), suit_reading(1, q[1]), suit_reading(0, q[0]), suit_reading(2, q[2])};
  return frame;
}

ComponentRig rig_for(const std::string& type, const std::string& file,
                     nlohmann::json extra = nlohmann::json::object()) {
  extra["mappings"] = nlohmann::json::array({file});
  return ComponentRig(kPlugin, type, extra, "mapper", RobotModelRef{kLeo, {}});
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(MapperComponent, MapsEachFrameOntoLeosJointsAndGivesTheHandsFromLeosOwnModel) {
  const std::string file = write_mapping("rbf_residual");
  ComponentRig rig = rig_for("mapper.rbf_residual", file);
  auto mocap = rig.produce<MocapFrame>("mocap");
  auto joints = rig.consume<mapping::OtherJointState>("human.joint_state");
  auto effectors = rig.consume<mapping::OtherEffectors>("human.effectors");
  rig.start();

  const auto model = selfsim::robot::RobotModel::load(kLeo);
  std::mt19937_64 random(99);
  double worst = 0.0;
  for (std::uint64_t tick = 1; tick <= 20; ++tick) {
    const Eigen::VectorXd q = arm_pose(random);
    rig.tick(tick, 0.01, [&] { mocap.post(frame_of(q, 0.01 * static_cast<double>(tick))); });
    ASSERT_EQ(joints.events().size(), 1u);
    ASSERT_TRUE(joints.has_value());
    const auto& state = *joints.latest();
    ASSERT_EQ(state.positions.size(), static_cast<Eigen::Index>(model.dof()));
    for (std::size_t j = 0; j < kJoints.size(); ++j) {
      const auto dof = model.dof_index(kJoints[j]);
      EXPECT_EQ(state.mapped[dof], 1);
      worst =
          std::max(worst, std::abs(state.positions[static_cast<Eigen::Index>(dof)] - q[static_cast<Eigen::Index>(j)]));
    }
    EXPECT_EQ(state.mapped[model.dof_index("left_elbow")], 0);
    // The hands are Leo's model at the mapped joints, in Leo's base frame.
    ASSERT_TRUE(effectors.has_value());
    EXPECT_TRUE(
        effectors.latest()->right_hand.isApprox(model.link_pose(state.positions, "right_hand").translation(), 1e-12));
    EXPECT_TRUE(effectors.latest()->head.isApprox(model.link_pose(state.positions, "head").translation(), 1e-12));
    EXPECT_DOUBLE_EQ(effectors.latest()->time, 0.01 * static_cast<double>(tick));
  }
  EXPECT_LT(worst, 0.03);  // rad, on poses the fit never saw
  EXPECT_TRUE(rig.events().empty());
}

TEST(MapperComponent, AFrameWithANaNOrWithoutAChannelIsSkippedAndCountedNotMapped) {
  ComponentRig rig = rig_for("mapper.rbf_residual", write_mapping("rbf_residual"));
  auto mocap = rig.produce<MocapFrame>("mocap");
  auto joints = rig.consume<mapping::OtherJointState>("human.joint_state");
  rig.start();
  std::mt19937_64 random(3);
  const MocapFrame first = frame_of(arm_pose(random), 0.01);
  rig.tick(1, 0.01, [&] { mocap.post(first); });
  ASSERT_TRUE(joints.has_value());
  const Eigen::VectorXd before = joints.latest()->positions;

  MocapFrame broken = frame_of(arm_pose(random), 0.02);
  broken.values[2] = std::numeric_limits<double>::quiet_NaN();
  rig.tick(2, 0.01, [&] { mocap.post(broken); });
  EXPECT_TRUE(joints.events().empty());
  EXPECT_EQ(joints.latest()->positions, before);
  ASSERT_EQ(rig.events().size(), 1u);
  EXPECT_EQ(rig.events()[0].type, "mapping_dropped");
  EXPECT_EQ(rig.events()[0].payload["zone"], "right_arm");
  EXPECT_EQ(rig.events()[0].payload["dropped"], 1);
  EXPECT_THAT(rig.events()[0].payload["problem"].get<std::string>(), HasSubstr("right_shoulder.Zrotation"));
  EXPECT_TRUE(joints.latest()->positions.allFinite());
}

TEST(MapperComponent, AFileOfAnotherKindOrRobotAndAMissingLinkAreClearErrors) {
  EXPECT_THAT(error_of([&] { rig_for("mapper.rbf_residual", write_mapping("linear")); }),
              HasSubstr("holds a mapper.linear map of zone 'right_arm'; use a component of type mapper.linear for it"));
  EXPECT_THAT(error_of([&] { rig_for("mapper.rbf", write_mapping("rbf", "baxter")); }),
              HasSubstr("zone 'right_arm' was trained for robot 'baxter', not 'leo'"));
  EXPECT_THAT(
      error_of([&] {
        rig_for("mapper.linear", write_mapping("linear"), {{"right_hand_link", "right_hnd"}});
      }),
      HasSubstr("robot 'leo' has no link 'right_hnd' for the person's right hand (did you mean 'right_hand'?)"));
  EXPECT_THAT(error_of([&] {
                ComponentRig(kPlugin, "mapper.linear", nlohmann::json::object(), "m", RobotModelRef{kLeo, {}});
              }),
              HasSubstr("mapper.linear 'm' needs at least one mapping file in 'mappings'"));
}

}  // namespace
