// Leo in the button world (configs/worlds/buttons.yaml, as configs/camera_demo.yaml has
// it) through sensor.virtual_camera: the world gives the robot's links' collision shapes
// at their poses, the camera draws them, and at the rest pose the vision and the
// ground truth still see all three buttons and the hand.
#include <gtest/gtest.h>

#include <set>
#include <span>

#include "../../support/button_scene.hpp"
#include "selfsim/perception_system/camera_frame.hpp"
#include "selfsim/perception_system/percept_datum.hpp"
#include "selfsim/robot/robot_model.hpp"
#include "selfsim/runtime/runtime.hpp"
#include "selfsim/vision/vision_chain.hpp"

using namespace selfsim;
namespace ps = selfsim::perception_system;
using test_support::scene::calibration_path;

namespace {

const std::string kSource = SELFSIM_SOURCE_DIR;
const std::string kLeo = kSource + "/configs/robots/leo/leo.urdf";

Config leo_config(const std::string& camera_params, bool with_vision, const std::string& world_params = "") {
  std::string text = R"(plugins: {load: [virtual_world, virtual_camera, vision]}
scheduler: {rate_hz: 100, clock: sim, duration_s: 0.03}
robot: {model: )" + kLeo +
                     R"(}
components:
  - {name: world, type: world.virtual, params: {file: )" +
                     kSource + "/configs/worlds/buttons.yaml" + world_params + R"(}}
  - {name: camera, type: sensor.virtual_camera, params: {calibration: )" +
                     calibration_path() + camera_params + "}}\n";
  if (with_vision) {
    text += "  - {name: vision, type: percept.vision, params: {calibration: " + calibration_path() + "}}\n";
  }
  return parse_config(text, "robot_in_view_test.yaml");
}

// The names of what the percept data of a run show: the button within 1 cm in x and y, or "hand".
std::set<std::string> seen_names(std::span<const ps::PerceptDatum> data) {
  const auto state = test_support::scene::state();
  std::set<std::string> out;
  for (const auto& d : data) {
    std::string name = d.object_class == "hand" ? "hand" : "";
    for (const auto& b : state.buttons) {
      if (d.object_class == "button" && (d.position->head<2>() - b.top.head<2>()).norm() < 0.01) name = b.id;
    }
    out.insert(name);
  }
  return out;
}

// Pixels in the robot's grey-blue (noise-free frames): blue above red by a little, none of
// the table's, the buttons', the housings', the sleeve's or the skin's colours.
int robot_pixels(const ps::CameraFrame& frame) {
  const cv::Mat image = vision::as_mat(frame);
  int n = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);  // B, G, R
      if (p[0] >= 100 && p[2] >= 70 && p[0] >= p[2] + 15 && p[0] > p[1]) ++n;
    }
  }
  return n;
}

const std::set<std::string> kAll = {"blue", "green", "red", "hand"};

}  // namespace

TEST(RobotInView, TheWorldGivesEachCollisionShapeOfLeoAtItsLinksPose) {
  EventLog log;
  Runtime runtime(leo_config("", false), log);
  runtime.prepare();
  const auto world = runtime.services().find<world::VirtualWorld>("world");
  ASSERT_NE(world, nullptr);
  // Moved before the first step: the bodies are where the step put the links.
  Eigen::VectorXd q = world->state().robot_joints;
  q[0] += 0.05;
  world->set_robot_joints(q);
  runtime.run();

  const auto model = robot::RobotModel::load(kLeo);
  const auto link_poses = model.forward_kinematics(world->state().robot_joints);
  ASSERT_TRUE(world->state().robot_joints.isApprox(q));
  const auto bodies = world->robot_bodies();
  std::size_t k = 0;
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    for (const auto& geometry : model.links()[l].collisions) {
      ASSERT_LT(k, bodies.size());
      const guard::WorldObject& body = bodies[k++];
      EXPECT_EQ(body.name, model.links()[l].name);
      EXPECT_TRUE(body.pose.isApprox(link_poses[l] * geometry.origin, 1e-12)) << body.name;
      if (const auto* mesh = geometry.mesh()) {
        // The mesh's hull: its vertices span the same box as the mesh's, in the geometry frame
        // (to the hull computer's precision).
        const auto* hull = std::get_if<guard::ConvexMesh>(&body.shape);
        ASSERT_NE(hull, nullptr) << body.name;
        ASSERT_GE(hull->points.size(), 4u) << body.name;
        EXPECT_LE(hull->points.size(), mesh->mesh->vertices.size()) << body.name;
        Eigen::AlignedBox3d box;
        for (const auto& p : hull->points) box.extend(p);
        EXPECT_LT((box.min() - mesh->mesh->bounds().min()).norm(), 1e-4) << body.name;
        EXPECT_LT((box.max() - mesh->mesh->bounds().max()).norm(), 1e-4) << body.name;
      } else if (const auto* box = std::get_if<robot::Box>(&geometry.shape)) {
        ASSERT_TRUE(std::holds_alternative<robot::Box>(body.shape)) << body.name;
        EXPECT_EQ(std::get<robot::Box>(body.shape).size, box->size);
      } else if (const auto* cylinder = std::get_if<robot::Cylinder>(&geometry.shape)) {
        ASSERT_TRUE(std::holds_alternative<robot::Cylinder>(body.shape)) << body.name;
        EXPECT_EQ(std::get<robot::Cylinder>(body.shape).radius, cylinder->radius);
        EXPECT_EQ(std::get<robot::Cylinder>(body.shape).length, cylinder->length);
      } else {
        ASSERT_TRUE(std::holds_alternative<robot::Sphere>(body.shape)) << body.name;
        EXPECT_EQ(std::get<robot::Sphere>(body.shape).radius, std::get<robot::Sphere>(geometry.shape).radius);
      }
    }
  }
  EXPECT_EQ(bodies.size(), k);
  EXPECT_GT(k, 20u);  // Leo has 26 collision elements
}

TEST(RobotInView, AWorldWithoutTheRobotHasNoBodies) {
  EventLog log;
  Runtime runtime(leo_config("", false, ", robot: false"), log);
  runtime.run();
  const auto world = runtime.services().find<world::VirtualWorld>("world");
  ASSERT_NE(world, nullptr);
  EXPECT_TRUE(world->robot_bodies().empty());
}

TEST(RobotInView, AtTheRestPoseTheCameraShowsLeoAndAllThreeButtons) {
  EventLog log;
  Runtime runtime(leo_config("", true), log);
  runtime.prepare();
  auto frames = runtime.bus().consume<ps::CameraFrame>("test", "camera.image", true);
  auto percepts = runtime.bus().consume<ps::PerceptDatum>("test", "percepts", true);
  runtime.run();
  ASSERT_NE(frames.latest(), nullptr);
  EXPECT_GT(robot_pixels(*frames.latest()), 3000);  // its forearms over the table, its torso at the edge
  EXPECT_EQ(seen_names(percepts.events()), kAll);
}

TEST(RobotInView, WithRobotFalseTheCameraLeavesTheRobotOut) {
  EventLog log;
  Runtime runtime(leo_config(", robot: false", true), log);
  runtime.prepare();
  auto frames = runtime.bus().consume<ps::CameraFrame>("test", "camera.image", true);
  runtime.run();
  ASSERT_NE(frames.latest(), nullptr);
  EXPECT_EQ(robot_pixels(*frames.latest()), 0);
}

TEST(RobotInView, AtTheRestPoseTheGroundTruthGivesAllThreeButtons) {
  EventLog log;
  Runtime runtime(leo_config(", ground_truth: true", false), log);
  runtime.prepare();
  auto percepts = runtime.bus().consume<ps::PerceptDatum>("test", "percepts", true);
  runtime.run();
  EXPECT_EQ(seen_names(percepts.events()), kAll);
}
