// A sliding door in the overhead camera's view: the vision chain sees its panel's top face
// as a yellow blob of class door at the face's centre within a few millimetres, closed or
// slid open, lit false; the buttons and the hand are found as before (skin is not taken for
// yellow); the ground-truth data agree; a robot body above the panel hides it.
#include <gtest/gtest.h>

#include "../../support/button_scene.hpp"
#include "selfsim/vision/calibration.hpp"
#include "selfsim/vision/overhead_renderer.hpp"
#include "selfsim/vision/vision_chain.hpp"

using namespace selfsim;
namespace ps = selfsim::perception_system;
namespace scene = selfsim::test_support::scene;

namespace {

// The door trial's door beside the buttons: a 5 cm x 4 cm x 4 cm panel, slid `offset` along +y.
world::DoorState door(double offset = 0.0) {
  world::DoorState d;
  d.id = "door";
  d.color = "yellow";
  d.closed_position = Eigen::Vector3d(0.25, -0.26, 0.0);
  d.size = Eigen::Vector3d(0.05, 0.04, 0.05);
  d.direction = Eigen::Vector3d::UnitY();
  d.travel = 0.12;
  d.open_at = 0.06;
  d.offset = offset;
  d.position = d.closed_position + offset * d.direction;
  d.open = offset >= d.open_at;
  return d;
}

world::WorldState with_door(double offset = 0.0) {
  world::WorldState s = scene::state();
  s.doors = {door(offset)};
  return s;
}

std::vector<ps::PerceptDatum> of_class(const std::vector<ps::PerceptDatum>& data, const std::string& cls) {
  std::vector<ps::PerceptDatum> out;
  for (const auto& d : data) {
    if (d.object_class == cls) out.push_back(d);
  }
  return out;
}

std::vector<ps::PerceptDatum> seen(const world::WorldState& state, const std::vector<guard::WorldObject>& robot = {}) {
  const auto calibration = vision::load_calibration(scene::calibration_path());
  vision::OverheadRenderer renderer(calibration, {3.0, std::nullopt}, 7);
  cv::Mat image;
  renderer.render(state, scene::obstacles(), robot, image);
  vision::VisionChain chain(calibration, {});
  return chain.process(image, 1.5, "camera").percepts;
}

}  // namespace

TEST(DoorVision, TheDoorsPanelIsAYellowBlobAtItsTopFaceCentre) {
  for (double offset : {0.0, 0.08}) {
    SCOPED_TRACE(offset);
    const world::WorldState state = with_door(offset);
    const auto percepts = seen(state);
    const auto doors = of_class(percepts, "door");
    ASSERT_EQ(doors.size(), 1u);
    const ps::PerceptDatum& d = doors[0];
    ASSERT_TRUE(d.position.has_value());
    EXPECT_LT((*d.position - state.doors[0].top()).norm(), 0.003) << d.position->transpose();
    ASSERT_TRUE(d.colour.has_value());
    EXPECT_GE(d.colour->h, 45.0);
    EXPECT_LE(d.colour->h, 70.0);
    EXPECT_EQ(d.lit, std::optional<bool>(false));
    EXPECT_GT(d.values.at("area_px"), 300.0);  // about 24 x 19 pixels: no size limit drops it
    // The buttons and the hand as without the door.
    EXPECT_EQ(of_class(percepts, "button").size(), 3u);
    EXPECT_EQ(of_class(percepts, "hand").size(), 1u);
  }
}

TEST(DoorVision, SkinIsNotTakenForTheDoorsYellow) {
  // The hand alone, and the hand lying right beside the panel: never a door blob of skin.
  const auto calibration = vision::load_calibration(scene::calibration_path());
  vision::VisionChain chain(calibration, {});
  for (bool with : {false, true}) {
    SCOPED_TRACE(with);
    world::WorldState state = scene::state();
    if (with) state.doors = {door()};
    vision::OverheadRenderer renderer(calibration, {3.0, std::nullopt}, 5);
    cv::Mat image;
    renderer.render(state, scene::obstacles(Eigen::Vector3d(0.25, -0.35, 0.12)), image);
    const auto percepts = chain.process(image, 0.0, "camera").percepts;
    EXPECT_EQ(of_class(percepts, "door").size(), with ? 1u : 0u);
    ASSERT_EQ(of_class(percepts, "hand").size(), 1u);
    EXPECT_LT((of_class(percepts, "hand")[0].position->head<2>() - Eigen::Vector2d(0.25, -0.35)).norm(), 0.005);
  }
}

TEST(DoorVision, GroundTruthReportsTheDoorAsTheChainSeesIt) {
  const world::WorldState state = with_door(0.03);
  const auto calibration = vision::load_calibration(scene::calibration_path());
  const auto truth = vision::ground_truth_percepts(state, scene::obstacles(), calibration, {}, 1.5, "camera");
  const auto doors = of_class(truth, "door");
  ASSERT_EQ(doors.size(), 1u);
  EXPECT_TRUE(doors[0].position->isApprox(state.doors[0].top()));
  EXPECT_EQ(doors[0].lit, std::optional<bool>(false));
  const auto chain = of_class(seen(state), "door");
  ASSERT_EQ(chain.size(), 1u);
  EXPECT_LT((*chain[0].position - *doors[0].position).norm(), 0.003);
  EXPECT_NEAR(std::abs(std::remainder(chain[0].colour->h - doors[0].colour->h, 360.0)), 0.0, 8.0);
}

TEST(DoorVision, ARobotBodyAboveThePanelHidesIt) {
  const world::WorldState state = with_door();
  const std::vector<guard::WorldObject> robot = {
      scene::robot_body("right_hand", robot::Box{{0.08, 0.08, 0.04}}, {0.25, -0.26, 0.10})};
  EXPECT_TRUE(of_class(seen(state, robot), "door").empty());
  const auto calibration = vision::load_calibration(scene::calibration_path());
  const auto truth = vision::ground_truth_percepts(state, scene::obstacles(), robot, calibration, {}, 1.5, "camera");
  EXPECT_TRUE(of_class(truth, "door").empty());
  EXPECT_EQ(of_class(truth, "button").size(), 3u);
}
