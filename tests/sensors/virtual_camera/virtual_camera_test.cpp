// sensor.virtual_camera in a run with world.virtual (configs/worlds/buttons.yaml): the
// frames it renders at its rate, what percept.vision finds in them, its ground-truth mode
// giving the same data without rendering, and its errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../../support/button_scene.hpp"
#include "../../support/run_error.hpp"
#include "selfsim/perception_system/camera_frame.hpp"
#include "selfsim/perception_system/percept_datum.hpp"
#include "selfsim/runtime/runtime.hpp"

using namespace selfsim;
using ::testing::HasSubstr;
namespace ps = selfsim::perception_system;
using test_support::run_error;
using test_support::scene::calibration_path;

namespace {

const std::string kSource = SELFSIM_SOURCE_DIR;

Config run_config(const std::string& camera_params, bool with_vision = true, bool with_world = true,
                  double duration_s = 0.09) {
  std::string text = R"(plugins: {load: [virtual_world, virtual_camera, vision]}
scheduler: {rate_hz: 100, clock: sim, duration_s: )" +
                     std::to_string(duration_s) + R"(}
robot: {model: )" + kSource +
                     R"(/configs/robots/leo/leo.urdf}
components:
)";
  if (with_world)
    text += "  - {name: world, type: world.virtual, params: {file: " + kSource + "/configs/worlds/buttons.yaml}}\n";
  text += "  - {name: camera, type: sensor.virtual_camera, params: {calibration: " + calibration_path() +
          (camera_params.empty() ? "" : ", " + camera_params) + "}}\n";
  if (with_vision) {
    text += "  - {name: vision, type: percept.vision, params: {calibration: " + calibration_path() + "}}\n";
  }
  return parse_config(text, "virtual_camera_test.yaml");
}

// The buttons of buttons.yaml and the centre of the back of its hand.
const std::map<std::string, Eigen::Vector3d> kTruth = {{"blue", {0.34, -0.17, 0.03}},
                                                       {"green", {0.36, -0.30, 0.03}},
                                                       {"red", {0.27, -0.06, 0.03}},
                                                       {"hand", {0.78, 0.15, 0.135}}};

std::string nearest_truth(const Eigen::Vector3d& p, double* distance) {
  std::string best;
  *distance = 1e9;
  for (const auto& [name, where] : kTruth) {
    if ((p - where).norm() < *distance) {
      *distance = (p - where).norm();
      best = name;
    }
  }
  return best;
}

}  // namespace

TEST(VirtualCamera, RendersAFrameEveryNthTick) {
  EventLog log;
  Runtime runtime(run_config("rate_divisor: 3, noise: 2.0", false), log);
  runtime.prepare();
  auto frames = runtime.bus().consume<ps::CameraFrame>("test", "camera.image", true);
  runtime.run();  // 9 ticks: 0, 3, 6
  EXPECT_EQ(frames.version(), 3u);
  const ps::CameraFrame& f = *frames.latest();
  EXPECT_EQ(f.camera, "camera");
  EXPECT_EQ(f.width, 640);
  EXPECT_EQ(f.height, 480);
  EXPECT_EQ(f.channels, 3);
  EXPECT_EQ(f.pixels.size(), f.expected_bytes());
  EXPECT_NEAR(f.t, 0.06, 1e-9);
}

TEST(VirtualCamera, TheVisionSeesTheWorldsButtonsAndHand) {
  EventLog log;
  Runtime runtime(run_config("noise: 3.0"), log);
  runtime.prepare();
  auto percepts = runtime.bus().consume<ps::PerceptDatum>("test", "percepts", true);
  runtime.run();
  std::set<std::string> seen;
  for (const auto& d : percepts.events()) {
    double distance = 0.0;
    const std::string name = nearest_truth(*d.position, &distance);
    EXPECT_LT(distance, 0.005) << name;
    seen.insert(name);
    if (name == "red") {
      EXPECT_TRUE(*d.lit);  // red starts on
    }
    if (name == "blue" || name == "green") {
      EXPECT_FALSE(*d.lit);
    }
    EXPECT_EQ(d.object_class, name == "hand" ? "hand" : "button");
  }
  EXPECT_EQ(seen, (std::set<std::string>{"blue", "green", "red", "hand"}));
}

TEST(VirtualCamera, GroundTruthModeGivesTheSameDataWithoutRendering) {
  auto data = [](const std::string& params, bool vision) {
    EventLog log;
    Runtime runtime(run_config(params, vision), log);
    runtime.prepare();
    auto percepts = runtime.bus().consume<ps::PerceptDatum>("test", "percepts", true);
    runtime.run();
    std::map<std::string, ps::PerceptDatum> by_name;
    for (const auto& d : percepts.events()) {
      double distance = 0.0;
      by_name[nearest_truth(*d.position, &distance)] = d;
    }
    return by_name;
  };
  const auto rendered = data("noise: 3.0", true);
  const auto truth = data("ground_truth: true", false);
  ASSERT_EQ(truth.size(), 4u);
  ASSERT_EQ(rendered.size(), truth.size());
  for (const auto& [name, t] : truth) {
    const auto& r = rendered.at(name);
    EXPECT_LT((*r.position - *t.position).norm(), 0.004) << name;
    EXPECT_EQ(r.lit, t.lit) << name;
    EXPECT_EQ(r.object_class, t.object_class);
    EXPECT_EQ(r.sensor, t.sensor);
    EXPECT_DOUBLE_EQ(r.t, t.t);
  }
}

TEST(VirtualCamera, AnOccludedButtonIsNotSeen) {
  EventLog log;
  // The red button's cap is near pixel (348, 349) in configs/cameras/overhead.yaml.
  Runtime runtime(run_config("occlusion: [318, 319, 60, 60]"), log);
  runtime.prepare();
  auto percepts = runtime.bus().consume<ps::PerceptDatum>("test", "percepts", true);
  runtime.run();
  EXPECT_EQ(percepts.events().size(), 3u);
  for (const auto& d : percepts.events()) {
    double distance = 0.0;
    EXPECT_NE(nearest_truth(*d.position, &distance), "red");
  }
}

TEST(VirtualCamera, WithoutItsWorldItSaysWhichWorldIsMissing) {
  EXPECT_THAT(run_error(run_config("", true, false)),
              HasSubstr("component 'camera' (sensor.virtual_camera) requires the service world::VirtualWorld "
                        "'world', which no component of this config provides"));
}

TEST(VirtualCamera, BadParametersAreNamed) {
  EXPECT_THAT(run_error(run_config("occlusion: [1, 2, 3]")),
              HasSubstr("'occlusion' must be null or [x, y, width, height]"));
  EventLog log;
  const std::string missing = kSource + "/configs/cameras/no_such_camera.yaml";
  auto config = parse_config(R"(plugins: {load: [virtual_camera]}
scheduler: {rate_hz: 100, clock: sim, duration_s: 0.01}
components:
  - {name: camera, type: sensor.virtual_camera, params: {calibration: )" +
                                 missing + R"(}}
)",
                             "bad.yaml");
  const std::string error = run_error(std::move(config));
  EXPECT_THAT(error, HasSubstr(missing));
  EXPECT_THAT(error, HasSubstr("calibration file does not exist"));
}
