// The vision chain on rendered frames of the button scene: button positions on the table
// within a few millimetres, lit and unlit told apart, the hand found, the ground-truth
// data equal to what the chain sees; the calibration file's errors; frames that do not
// fit and readings without a finite position dropped and counted by percept.vision.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../../support/button_scene.hpp"
#include "selfsim/runtime/runtime.hpp"
#include "selfsim/util/error.hpp"
#include "selfsim/vision/calibration.hpp"
#include "selfsim/vision/overhead_renderer.hpp"
#include "selfsim/vision/vision_chain.hpp"

#include <opencv2/imgproc.hpp>

using namespace selfsim;
using ::testing::HasSubstr;
namespace ps = selfsim::perception_system;
namespace scene = selfsim::test_support::scene;

namespace {

const ps::PerceptDatum* nearest(const std::vector<ps::PerceptDatum>& data, const std::string& cls,
                                const Eigen::Vector3d& where) {
  const ps::PerceptDatum* best = nullptr;
  for (const auto& d : data) {
    if (d.object_class != cls || !d.position) continue;
    if (!best || (*d.position - where).head<2>().norm() < (*best->position - where).head<2>().norm()) best = &d;
  }
  return best;
}

vision::VisionResult see(const world::WorldState& state, double noise = 3.0, std::uint64_t seed = 7,
                         std::optional<cv::Rect> occlusion = std::nullopt) {
  const auto calibration = vision::load_calibration(scene::calibration_path());
  vision::OverheadRenderer renderer(calibration, {noise, occlusion}, seed);
  cv::Mat image;
  renderer.render(state, scene::obstacles(), image);
  vision::VisionChain chain(calibration, {});
  return chain.process(image, 1.5, "camera");
}

std::string load_error(const std::string& text) {
  const auto path = scene::temp("calibration.yaml", text);
  try {
    (void)vision::load_calibration(path.string());
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

const char* kGoodCalibration = R"(%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 600., 0., 320., 0., 600., 240., 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
)";

}  // namespace

TEST(VisionChain, FindsEachButtonOnTheTableWithinAFewMillimetres) {
  const auto state = scene::state();
  const auto result = see(state);
  ASSERT_EQ(result.percepts.size(), 4u);  // three buttons and the hand
  for (const auto& b : state.buttons) {
    const auto* d = nearest(result.percepts, "button", b.top);
    ASSERT_NE(d, nullptr) << b.id;
    EXPECT_LT((*d->position - b.top).norm(), 0.003) << b.id;
    EXPECT_EQ(d->sensor, "camera");
    EXPECT_DOUBLE_EQ(d->t, 1.5);
    EXPECT_EQ(d->modality, ps::Modality::Visual);
    ASSERT_TRUE(d->lit.has_value());
    EXPECT_EQ(*d->lit, b.on) << b.id;
  }
  // Hues: red near 0/360, green near 120, blue near 220 degrees.
  const auto hue = [&](const char* id) { return nearest(result.percepts, "button", state.button(id)->top)->colour->h; };
  EXPECT_TRUE(hue("red") < 15.0 || hue("red") > 345.0) << hue("red");
  EXPECT_NEAR(hue("green"), 120.0, 10.0);
  EXPECT_NEAR(hue("blue"), 222.0, 10.0);
}

TEST(VisionChain, TellsLitFromUnlitAsTheButtonsChange) {
  const auto result = see(scene::state(/*red_on=*/false, /*blue_on=*/true));
  const auto state = scene::state(false, true);
  EXPECT_FALSE(*nearest(result.percepts, "button", state.button("red")->top)->lit);
  EXPECT_TRUE(*nearest(result.percepts, "button", state.button("blue")->top)->lit);
  EXPECT_FALSE(*nearest(result.percepts, "button", state.button("green")->top)->lit);
}

TEST(VisionChain, FindsTheHandAndFollowsIt) {
  for (const Eigen::Vector3d& hand : {Eigen::Vector3d(0.78, 0.15, 0.12), Eigen::Vector3d(0.55, 0.30, 0.12)}) {
    const auto calibration = vision::load_calibration(scene::calibration_path());
    vision::OverheadRenderer renderer(calibration, {3.0, std::nullopt}, 3);
    cv::Mat image;
    renderer.render(scene::state(), scene::obstacles(hand), image);
    vision::VisionChain chain(calibration, {});
    const auto result = chain.process(image, 0.0, "camera");
    const auto* d = nearest(result.percepts, "hand", hand);
    ASSERT_NE(d, nullptr);
    EXPECT_LT((*d->position - hand).head<2>().norm(), 0.005);  // the back of the hand, in x and y
    EXPECT_NEAR(d->position->z(), 0.135, 1e-9);
    EXPECT_FALSE(d->lit.has_value());
  }
}

TEST(VisionChain, GroundTruthGivesTheSameDataAsTheChain) {
  const auto state = scene::state();
  const auto calibration = vision::load_calibration(scene::calibration_path());
  const auto seen = see(state).percepts;
  const auto truth = vision::ground_truth_percepts(state, scene::obstacles(), calibration, {}, 1.5, "camera");
  ASSERT_EQ(truth.size(), seen.size());
  for (const auto& t : truth) {
    const auto* s = nearest(seen, t.object_class, *t.position);
    ASSERT_NE(s, nullptr) << t.object_class;
    EXPECT_LT((*s->position - *t.position).norm(), 0.004) << t.object_class;
    EXPECT_EQ(s->lit, t.lit);
    EXPECT_EQ(s->sensor, t.sensor);
    EXPECT_DOUBLE_EQ(s->t, t.t);
    EXPECT_NEAR(std::abs(std::remainder(s->colour->h - t.colour->h, 360.0)), 0.0, 8.0);
    EXPECT_NEAR(s->colour->v, t.colour->v, 0.1);
  }
}

TEST(VisionChain, AnOccludedButtonIsNotSeen) {
  const auto calibration = vision::load_calibration(scene::calibration_path());
  const auto red = calibration.project(scene::state().button("red")->top);
  ASSERT_TRUE(red);
  const cv::Rect over_red(static_cast<int>(red->x) - 25, static_cast<int>(red->y) - 25, 50, 50);
  const auto result = see(scene::state(), 3.0, 7, over_red);
  EXPECT_EQ(result.percepts.size(), 3u);
  EXPECT_EQ(nearest(result.percepts, "button", scene::state().button("red")->top)->colour->h > 100.0, true);
}

TEST(VisionChain, TheSameSeedRendersTheSameNoise) {
  const auto calibration = vision::load_calibration(scene::calibration_path());
  cv::Mat a, b, c;
  vision::OverheadRenderer(calibration, {5.0, std::nullopt}, 11).render(scene::state(), scene::obstacles(), a);
  vision::OverheadRenderer(calibration, {5.0, std::nullopt}, 11).render(scene::state(), scene::obstacles(), b);
  vision::OverheadRenderer(calibration, {5.0, std::nullopt}, 12).render(scene::state(), scene::obstacles(), c);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);
}

TEST(VisionChain, ABlobWhoseRayMissesThePlaneIsDroppedAndCounted) {
  // A camera looking level: the upper half of its image sees no table plane below it.
  auto calibration = vision::load_calibration(scene::calibration_path());
  calibration.base_from_camera.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // z forward along x, y down
  cv::Mat image(480, 640, CV_8UC3, cv::Scalar(45, 45, 45));
  cv::circle(image, {320, 60}, 14, vision::button_colour("red", true), cv::FILLED);    // above the horizon
  cv::circle(image, {320, 400}, 14, vision::button_colour("blue", true), cv::FILLED);  // below it
  vision::VisionChain chain(calibration, {});
  const auto result = chain.process(image, 0.0, "camera");
  EXPECT_EQ(result.dropped_not_finite, 1u);
  ASSERT_EQ(result.percepts.size(), 1u);
  EXPECT_TRUE(result.percepts[0].position->allFinite());
}

TEST(Calibration, ProjectsAndBackProjectsThroughTheSamePose) {
  const auto calibration = vision::load_calibration(scene::calibration_path());
  EXPECT_EQ(calibration.width, 640);
  EXPECT_EQ(calibration.height, 480);
  const Eigen::Vector3d p(0.31, -0.22, 0.03);
  const auto pixel = calibration.project(p);
  ASSERT_TRUE(pixel);
  const auto back = calibration.on_plane(*pixel, 0.03);
  ASSERT_TRUE(back);
  EXPECT_LT((*back - p).norm(), 1e-9);
  // Saved and read again: the same numbers.
  const auto copy = scene::temp("saved_calibration.yaml");
  vision::save_calibration(calibration, copy.string());
  const auto again = vision::load_calibration(copy.string());
  EXPECT_TRUE(again.base_from_camera.isApprox(calibration.base_from_camera));
  EXPECT_EQ(cv::norm(cv::Mat(again.camera_matrix), cv::Mat(calibration.camera_matrix)), 0.0);
}

TEST(Calibration, AMissingFileIsNamed) {
  try {
    (void)vision::load_calibration("/nonexistent/overhead.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/overhead.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("does not exist"));
  }
}

TEST(Calibration, AMalformedFileIsNamedWithWhatIsWrong) {
  EXPECT_THAT(load_error("%YAML:1.0\n---\nimage_width: [1, 2\n"), HasSubstr("calibration.yaml"));
  EXPECT_THAT(load_error(std::string(kGoodCalibration)), HasSubstr("no camera pose"));
  EXPECT_THAT(load_error("%YAML:1.0\n---\nimage_height: 480\n"), HasSubstr("no 'image_width'"));
  EXPECT_THAT(load_error(std::string(kGoodCalibration) + "rvec: [1, 2]\n"), HasSubstr("'rvec'"));
  std::string nan = kGoodCalibration;
  nan.replace(nan.find("600., 0., 320."), 4, ".nan");
  nan +=
      "rvec: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [3.14159, 0, 0]\n"
      "tvec: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [0.5, 0, 1.3]\n";
  EXPECT_THAT(load_error(nan), HasSubstr("'camera_matrix' has a value that is not a finite number"));
  std::string skew = kGoodCalibration;
  skew +=
      "base_from_camera: !!opencv-matrix\n   rows: 4\n   cols: 4\n   dt: d\n"
      "   data: [2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n";
  EXPECT_THAT(load_error(skew), HasSubstr("not a rigid transform"));
  EXPECT_THAT(load_error("%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: 3\n"),
              HasSubstr("'camera_matrix' is not an OpenCV matrix"));
}

namespace {

// world.virtual + sensor.virtual_camera (at CAMERA_CALIBRATION's size) + percept.vision
// (with the given calibration).
Config camera_run(const std::string& vision_calibration, double duration_s = 0.05) {
  return parse_config(std::string(R"(plugins: {load: [virtual_world, virtual_camera, vision]}
scheduler: {rate_hz: 100, clock: sim, duration_s: )") +
                          std::to_string(duration_s) + R"(}
robot: {model: )" + SELFSIM_SOURCE_DIR +
                          R"(/configs/robots/leo/leo.urdf}
components:
  - {name: world, type: world.virtual, params: {file: )" +
                          SELFSIM_SOURCE_DIR + R"(/configs/worlds/buttons.yaml}}
  - {name: camera, type: sensor.virtual_camera, params: {calibration: )" +
                          scene::calibration_path() + R"(}}
  - {name: vision, type: percept.vision, params: {calibration: )" +
                          vision_calibration + R"(}}
)",
                      "vision_test.yaml");
}

}  // namespace

TEST(VisionComponent, PostsPerceptDataForEachFrame) {
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(camera_run(scene::calibration_path()), log);
  runtime.prepare();
  auto percepts = runtime.bus().consume<ps::PerceptDatum>("test", "percepts", true);
  auto detections = runtime.bus().consume<ps::ImageDetections>("test", "vision.detections", true);
  runtime.run();
  EXPECT_EQ(percepts.events().size(), 4u);  // the last tick's: three buttons and the hand
  ASSERT_TRUE(detections.has_value());
  EXPECT_EQ(detections.latest()->detections.size(), 4u);
  EXPECT_EQ(detections.version(), 5u);  // one per tick
}

TEST(VisionComponent, FramesThatDoNotFitTheCalibrationAreDroppedAndCounted) {
  std::string small = std::string(kGoodCalibration);
  small.replace(small.find("640"), 3, "320");
  small +=
      "rvec: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [3.14159, 0, 0]\n"
      "tvec: !!opencv-matrix\n   rows: 3\n   cols: 1\n   dt: d\n   data: [0.5, 0, 1.3]\n";
  const auto path = scene::temp("small_calibration.yaml", small);
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(camera_run(path.string()), log);
  runtime.prepare();
  auto percepts = runtime.bus().consume<ps::PerceptDatum>("test", "percepts", true);
  runtime.run();
  EXPECT_TRUE(percepts.events().empty());
  std::vector<std::uint64_t> counts;
  for (const auto& e : log.events()) {
    if (e.type != "camera_frame_rejected") continue;
    counts.push_back(e.payload["rejected"].get<std::uint64_t>());
    EXPECT_THAT(e.payload["reason"].get<std::string>(),
                HasSubstr("frame from 'camera' is 640x480, the calibration is 320x480"));
  }
  EXPECT_EQ(counts, (std::vector<std::uint64_t>{1, 2, 3, 4, 5}));
}

TEST(VisionComponent, ABadColourListIsRefusedWithTheComponentsName) {
  EventLog log;
  Config config = parse_config(std::string(R"(plugins: {load: [vision]}
scheduler: {rate_hz: 100, clock: sim, duration_s: 0.01}
components:
  - {name: eyes, type: percept.vision, params: {calibration: )") +
                                   scene::calibration_path() +
                                   R"(, colours: [{name: red, h: [10]}]}}
)",
                               "bad_colours.yaml");
  Runtime runtime(std::move(config), log);
  try {
    runtime.prepare();
    FAIL() << "no error";
  } catch (const std::exception& e) {
    std::string text = e.what();
    if (const auto* v = dynamic_cast<const ValidationError*>(&e)) {
      for (const auto& p : v->problems()) text += p;
    }
    EXPECT_THAT(text, HasSubstr("percept.vision 'eyes'"));
    EXPECT_THAT(text, HasSubstr("'h' must be a list of two numbers"));
  }
}
