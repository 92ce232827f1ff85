// The robot in the overhead camera's view: a robot body above a button hides it from the
// vision chain (whatever its shape), one beside the buttons or under the table hides
// nothing, the ground-truth data agree with the rendered image on what is hidden, and
// the robot's own colour is never taken for a button or a hand.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <set>

#include "../../support/button_scene.hpp"
#include "selfsim/vision/calibration.hpp"
#include "selfsim/vision/overhead_renderer.hpp"
#include "selfsim/vision/vision_chain.hpp"

using namespace selfsim;
namespace ps = selfsim::perception_system;
namespace scene = selfsim::test_support::scene;

namespace {

using Bodies = std::vector<guard::WorldObject>;

// The id of the button within 1 cm (in x and y) of a button datum ("" if none is), or
// "hand" for the hand.
std::string name_of(const ps::PerceptDatum& d) {
  if (d.object_class == "hand") return "hand";
  for (const auto& b : scene::state().buttons) {
    if ((d.position->head<2>() - b.top.head<2>()).norm() < 0.01) return b.id;
  }
  return "";
}

std::multiset<std::string> seen_names(const std::vector<ps::PerceptDatum>& data) {
  std::multiset<std::string> out;
  for (const auto& d : data) out.insert(name_of(d));
  return out;
}

std::vector<ps::PerceptDatum> rendered(const Bodies& robot, double noise = 3.0) {
  const auto calibration = vision::load_calibration(scene::calibration_path());
  vision::OverheadRenderer renderer(calibration, {noise, std::nullopt}, 7);
  cv::Mat image;
  renderer.render(scene::state(), scene::obstacles(), robot, image);
  vision::VisionChain chain(calibration, {});
  return chain.process(image, 1.5, "camera").percepts;
}

std::vector<ps::PerceptDatum> truth(const Bodies& robot) {
  const auto calibration = vision::load_calibration(scene::calibration_path());
  return vision::ground_truth_percepts(scene::state(), scene::obstacles(), robot, calibration, {}, 1.5, "camera");
}

const std::multiset<std::string> kAll = {"blue", "green", "red", "hand"};
const std::multiset<std::string> kAllButBlue = {"green", "red", "hand"};

}  // namespace

TEST(RobotRender, ARobotBoxAboveTheBlueButtonHidesItAndNothingElse) {
  const auto seen = rendered({scene::box_above_blue()});
  EXPECT_EQ(seen_names(seen), kAllButBlue);  // and nothing robot-coloured taken for a button
  // The others are where they were.
  const auto state = scene::state();
  for (const auto& d : seen) {
    if (d.object_class != "button") continue;
    const auto* b = state.button(name_of(d));
    ASSERT_NE(b, nullptr);
    EXPECT_LT((*d.position - b->top).norm(), 0.003) << b->id;
  }
}

TEST(RobotRender, ARobotBoxBesideTheButtonsHidesNothing) {
  const auto with_box = rendered({scene::box_beside_buttons()});
  EXPECT_EQ(seen_names(with_box), kAll);
  // The same data as without the robot.
  const auto without = rendered({});
  ASSERT_EQ(with_box.size(), without.size());
  for (std::size_t i = 0; i < with_box.size(); ++i) {
    EXPECT_LT((*with_box[i].position - *without[i].position).norm(), 1e-9);
    EXPECT_EQ(with_box[i].lit, without[i].lit);
  }
}

TEST(RobotRender, EveryShapeAboveAButtonHidesIt) {
  const Eigen::Vector3d above_blue(0.34, -0.17, 0.10);
  std::vector<Eigen::Vector3d> octahedron;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {-1.0, 1.0}) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      p[axis] = sign * 0.06;
      octahedron.push_back(p);
    }
  }
  const Bodies shapes = {scene::robot_body("palm", robot::Cylinder{0.045, 0.05}, above_blue),
                         scene::robot_body("knuckle", robot::Sphere{0.045}, above_blue),
                         scene::robot_body("hand_mesh", guard::ConvexMesh{octahedron}, above_blue)};
  for (const auto& body : shapes) {
    EXPECT_EQ(seen_names(rendered({body})), kAllButBlue) << body.name;
    EXPECT_EQ(seen_names(truth({body})), kAllButBlue) << body.name;
  }
  // A tilted box is as good as a level one.
  auto tilted = scene::box_above_blue();
  tilted.pose.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  EXPECT_EQ(seen_names(rendered({tilted})), kAllButBlue);
  EXPECT_EQ(seen_names(truth({tilted})), kAllButBlue);
}

TEST(RobotRender, ARobotBodyUnderTheTableHidesNothing) {
  // Straight under the blue button, below the table top: the table and the button are above it.
  const auto under = scene::robot_body("knee", robot::Box{{0.10, 0.10, 0.06}}, {0.34, -0.17, -0.10});
  EXPECT_EQ(seen_names(rendered({under})), kAll);
  EXPECT_EQ(seen_names(truth({under})), kAll);
}

TEST(RobotRender, GroundTruthAgreesWithTheImageOnWhatTheRobotHides) {
  EXPECT_EQ(seen_names(truth({scene::box_above_blue()})), kAllButBlue);
  EXPECT_EQ(seen_names(truth({scene::box_beside_buttons()})), kAll);
  EXPECT_EQ(seen_names(truth({})), kAll);
  // Both bodies at once, and without noise: the two modes give the same buttons.
  const Bodies both = {scene::box_beside_buttons(), scene::box_above_blue()};
  EXPECT_EQ(seen_names(truth(both)), seen_names(rendered(both, 0.0)));
  EXPECT_EQ(seen_names(truth(both)), kAllButBlue);
}

TEST(RobotRender, ABodyOutsideTheImageIsLeftOut) {
  const auto calibration = vision::load_calibration(scene::calibration_path());
  vision::BodyProjector projector;
  const Bodies bodies = {scene::robot_body("far", robot::Box{{0.1, 0.1, 0.1}}, {0.5, 3.0, 0.1}),
                         scene::box_above_blue()};
  const auto views = projector.project(calibration, bodies);
  ASSERT_EQ(views.size(), 1u);
  EXPECT_EQ(views[0].body, 1u);
  EXPECT_NEAR(views[0].height, 0.10, 1e-12);
  // Its outline holds the blue button's cap, seen from the camera.
  const auto blue = calibration.project(scene::state().button("blue")->top);
  ASSERT_TRUE(blue);
  EXPECT_GT(
      cv::pointPolygonTest(views[0].hull,
                           cv::Point2f(static_cast<float>(blue->x * 16.0), static_cast<float>(blue->y * 16.0)), false),
      0.0);
  // Called again with nothing: no views left over from the last call.
  EXPECT_TRUE(projector.project(calibration, {}).empty());
}

TEST(RobotRender, TheRobotIsDrawnInItsColourLighterHigherUp) {
  const auto calibration = vision::load_calibration(scene::calibration_path());
  vision::OverheadRenderer renderer(calibration, {0.0, std::nullopt}, 1);
  cv::Mat image;
  const auto box = scene::box_beside_buttons();
  renderer.render(scene::state(), scene::obstacles(), {box}, image);
  const auto centre = calibration.project(box.pose.translation());
  ASSERT_TRUE(centre);
  const cv::Vec3b pixel = image.at<cv::Vec3b>(static_cast<int>(centre->y), static_cast<int>(centre->x));
  const cv::Scalar expected = vision::robot_colour(0.10);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(pixel[c], expected[c], 1.0) << c;
  EXPECT_GT(vision::robot_colour(0.3)[0], vision::robot_colour(0.1)[0]);
}
