// configs/camera_demo.yaml end to end: the robot presses red (off) and blue (on) in the
// virtual world, seen through the rendered overhead camera, percept.vision, the percept
// tree and the Belief System: a belief for each button (class, colour, position, lit
// state with its history) and for the hand. Then the same run recorded to a video and
// played back through sensor.opencv_camera gives the same beliefs within the noise. And
// `selfsim camera snapshot` on it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include <sys/wait.h>
#include <opencv2/imgcodecs.hpp>

#include "../../support/files.hpp"
#include "selfsim/belief_system/belief_system.hpp"
#include "selfsim/runtime/runtime.hpp"

using namespace selfsim;
using test_support::read_text;
using ::testing::UnorderedElementsAre;
namespace fs = std::filesystem;

namespace {

const std::string kConfigs = std::string(SELFSIM_SOURCE_DIR) + "/configs";

fs::path temp(const std::string& name) { return test_support::scratch_dir("camera_beliefs") / name; }

struct RunResult {
  std::vector<Event> events;
  std::map<std::string, std::vector<std::optional<bool>>> lit_at;  // belief -> lit at 50 s, 57 s, 70 s
};

RunResult run(Config config) {
  EventLog log;
  log.keep_in_memory();
  RuntimeOptions options;
  options.extra_plugin_paths = {SELFSIM_TEST_PLUGIN_DIR};
  Runtime runtime(std::move(config), log, options);
  runtime.run();
  RunResult out{log.events(), {}};
  if (auto beliefs = runtime.services().find<belief_system::BeliefSystem>("beliefs")) {
    for (const auto* b : beliefs->beliefs()) {
      out.lit_at[b->id()] = {b->lit_at(50.0), b->lit_at(57.0), b->lit_at(70.0)};
    }
  }
  return out;
}

// camera_demo.yaml, with the camera's frames also written to `video`.
Config recorded_demo(const std::string& video) {
  std::string text = read_text(kConfigs + "/camera_demo.yaml");
  const std::string load = "load: [";
  text.replace(text.find(load), load.size(), load + "camera_recorder, ");
  text += "  - {name: recorder, type: percept.video_recorder, params: {file: " + video + "}}\n";
  return parse_config(text, kConfigs + "/camera_demo.yaml");
}

// The same percept chain on the recorded video instead of the virtual world.
Config replay(const std::string& video) {
  return parse_config(R"(plugins: {load: [opencv_camera, vision, perception, belief]}
scheduler: {rate_hz: 100, clock: sim, duration_s: 75}
components:
  - {name: camera, type: sensor.opencv_camera, params: {file: )" +
                          video + R"(, calibration: cameras/overhead.yaml, rate_divisor: 10}}
  - {name: vision, type: percept.vision, params: {calibration: cameras/overhead.yaml}}
  - name: perception
    type: percept.tree
    params: {file: camera_demo/tree.yaml, inputs: [percepts], output: collections, stale_after_s: 1.0, sensors: [camera]}
  - name: beliefs
    type: belief.system
    params: {input: collections, output: beliefs, max_distance: 0.06, cull_after_s: 1.0, move_threshold: 0.05, history: 1024}
)",
                      kConfigs + "/camera_replay.yaml");
}

std::vector<std::string> belief_lines(const std::vector<Event>& events) {
  std::vector<std::string> out;
  for (const auto& e : events) {
    if (e.type.rfind("belief_", 0) != 0) continue;
    std::string line = e.type + ":" + e.payload.value("id", "") + ":" + e.payload.value("class", "") + ":" +
                       e.payload.value("colour", "");
    if (e.payload.contains("lit")) line += e.payload["lit"].get<bool>() ? ":lit" : ":unlit";
    out.push_back(line);
  }
  return out;
}

const Event* first(const std::vector<Event>& events, const std::string& type, const std::string& id) {
  for (const auto& e : events) {
    if (e.type == type && e.payload.value("id", "") == id) return &e;
  }
  return nullptr;
}

Eigen::Vector3d position(const Event& e) {
  return {e.payload["position"][0].get<double>(), e.payload["position"][1].get<double>(),
          e.payload["position"][2].get<double>()};
}

}  // namespace

TEST(CameraBeliefs, TheDemoGivesABeliefForEachButtonAndTheHandWithTheLitHistory) {
  const std::string video = temp("camera_demo.avi").string();
  const RunResult demo = run(recorded_demo(video));
  EXPECT_THAT(
      belief_lines(demo.events),
      ::testing::ElementsAre("belief_created:button_1:button:red:lit", "belief_created:button_2:button:green:unlit",
                             "belief_created:button_3:button:blue:unlit", "belief_created:hand_1:hand:",
                             "belief_changed:button_1:button:red:unlit",   // the robot pushes red off
                             "belief_changed:button_3:button:blue:lit"));  // then blue on
  // The beliefs change when the world's buttons toggle (within one camera frame).
  std::map<std::string, double> toggled;
  for (const auto& e : demo.events) {
    if (e.type == "button_toggled") toggled[e.payload["button"].get<std::string>()] = e.t;
  }
  ASSERT_EQ(toggled.size(), 2u);
  EXPECT_NEAR(first(demo.events, "belief_changed", "button_1")->t, toggled["red"], 0.1 + 1e-9);
  EXPECT_NEAR(first(demo.events, "belief_changed", "button_3")->t, toggled["blue"], 0.1 + 1e-9);
  // Where the world has them (buttons.yaml: caps 3 cm above the table top).
  EXPECT_LT((position(*first(demo.events, "belief_created", "button_1")) - Eigen::Vector3d(0.27, -0.06, 0.03)).norm(),
            0.004);
  EXPECT_LT((position(*first(demo.events, "belief_created", "button_2")) - Eigen::Vector3d(0.36, -0.30, 0.03)).norm(),
            0.004);
  EXPECT_LT((position(*first(demo.events, "belief_created", "button_3")) - Eigen::Vector3d(0.34, -0.17, 0.03)).norm(),
            0.004);
  EXPECT_LT((position(*first(demo.events, "belief_created", "hand_1")).head<2>() - Eigen::Vector2d(0.78, 0.15)).norm(),
            0.006);
  EXPECT_EQ(first(demo.events, "belief_created", "hand_1")->payload["agent"], "human");
  // The lit history each button belief keeps.
  using L = std::vector<std::optional<bool>>;
  EXPECT_EQ(demo.lit_at.at("button_1"), (L{true, false, false}));
  EXPECT_EQ(demo.lit_at.at("button_2"), (L{false, false, false}));
  EXPECT_EQ(demo.lit_at.at("button_3"), (L{false, false, true}));
  EXPECT_EQ(demo.lit_at.at("hand_1"), (L{std::nullopt, std::nullopt, std::nullopt}));

  // Played back from the recording: the same beliefs, at the same times, within the noise.
  const RunResult replayed = run(replay(video));
  EXPECT_EQ(belief_lines(replayed.events), belief_lines(demo.events));
  EXPECT_EQ(replayed.lit_at, demo.lit_at);
  for (const char* id : {"button_1", "button_2", "button_3", "hand_1"}) {
    const Event* a = first(demo.events, "belief_created", id);
    const Event* b = first(replayed.events, "belief_created", id);
    ASSERT_NE(b, nullptr) << id;
    EXPECT_LT((position(*a) - position(*b)).norm(), 0.004) << id;
  }
  for (const char* id : {"button_1", "button_3"}) {
    EXPECT_DOUBLE_EQ(first(replayed.events, "belief_changed", id)->t, first(demo.events, "belief_changed", id)->t)
        << id;
  }
  fs::remove_all(temp("").parent_path());
}

namespace {

// Runs the selfsim command line; returns its exit status and output.
int cli(const std::string& args, std::string* output) {
  const std::string log = temp("cli_output.txt").string();
  const int status = std::system((std::string(SELFSIM_CLI) + " " + args + " > " + log + " 2>&1").c_str());
  *output = read_text(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(CameraSnapshot, WritesTheFrameWithTheDetectionsDrawn) {
  const std::string png = temp("snapshot.png").string();
  std::string output;
  ASSERT_EQ(cli("camera snapshot " + kConfigs + "/camera_demo.yaml " + png + " --tick 3", &output), 0) << output;
  EXPECT_THAT(output, ::testing::HasSubstr("4 detections"));
  const cv::Mat image = cv::imread(png);
  EXPECT_EQ(image.cols, 640);
  EXPECT_EQ(image.rows, 480);
}

TEST(CameraSnapshot, AConfigWithoutACameraIsNamed) {
  std::string output;
  EXPECT_EQ(cli("camera snapshot " + kConfigs + "/perception_demo.yaml " + temp("none.png").string(), &output), 1);
  EXPECT_THAT(output, ::testing::HasSubstr("no camera published a frame on channel 'camera.image'"));
}
