// sensor.opencv_camera on video files: rendered frames of the button scene written with
// cv::VideoWriter and read back through the driver (the real decoding path), seen by
// percept.vision at the buttons' positions; the end of a file, looping; and each bad
// input: a file or device that cannot be opened, a bad calibration, frames of the wrong size.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "../../support/button_scene.hpp"
#include "../../support/run_error.hpp"
#include "selfsim/perception_system/camera_frame.hpp"
#include "selfsim/runtime/runtime.hpp"
#include "selfsim/vision/overhead_renderer.hpp"

using namespace selfsim;
using ::testing::HasSubstr;
namespace ps = selfsim::perception_system;
namespace scene = selfsim::test_support::scene;
using test_support::run_error;

namespace {

// Writes `frames` frames of the scene (red turns off from frame `red_off_from`) at the
// given size; returns the file.
std::string write_video(const std::string& name, int frames, int red_off_from, cv::Size size = {640, 480}) {
  const std::string path = scene::temp(name).string();
  auto calibration = vision::load_calibration(scene::calibration_path());
  vision::OverheadRenderer renderer(calibration, {2.0, std::nullopt}, 5);
  cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0, size);
  EXPECT_TRUE(writer.isOpened()) << path;
  cv::Mat image;
  for (int i = 0; i < frames; ++i) {
    renderer.render(scene::state(/*red_on=*/i < red_off_from), scene::obstacles(), image);
    if (image.size() != size) cv::resize(image, image, size);
    writer.write(image);
  }
  return path;
}

Config run_config(const std::string& camera_params, double duration_s, const std::string& calibration = "") {
  const std::string cal = calibration.empty() ? scene::calibration_path() : calibration;
  return parse_config(R"(plugins: {load: [opencv_camera, vision]}
scheduler: {rate_hz: 100, clock: sim, duration_s: )" +
                          std::to_string(duration_s) + R"(}
components:
  - {name: camera, type: sensor.opencv_camera, params: {calibration: )" +
                          cal + ", " + camera_params + R"(}}
  - {name: vision, type: percept.vision, params: {calibration: )" +
                          scene::calibration_path() + R"(}}
)",
                      "opencv_camera_test.yaml");
}

}  // namespace

TEST(OpenCvCamera, AVideoWrittenWithVideoWriterIsSeenAtTheButtonsPositions) {
  const std::string video = write_video("round_trip.avi", 5, 3);
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(run_config("file: " + video, 0.05), log);
  runtime.prepare();
  auto frames = runtime.bus().consume<ps::CameraFrame>("test", "camera.image", true);
  auto percepts = runtime.bus().consume<ps::PerceptDatum>("test", "percepts", true);
  runtime.run();  // 5 ticks, one frame each
  EXPECT_EQ(frames.version(), 5u);
  EXPECT_EQ(frames.latest()->width, 640);
  const auto state = scene::state(/*red_on=*/false);
  std::set<std::string> seen;
  for (const auto& d : percepts.events()) {
    if (d.object_class == "hand") {
      EXPECT_LT((d.position->head<2>() - Eigen::Vector2d(0.78, 0.15)).norm(), 0.006);
      seen.insert("hand");
      continue;
    }
    for (const auto& b : state.buttons) {
      if ((*d.position - b.top).norm() < 0.005) {
        seen.insert(b.id);
        EXPECT_EQ(*d.lit, b.on) << b.id;  // red is off in the last frames
      }
    }
  }
  EXPECT_EQ(seen, (std::set<std::string>{"blue", "green", "red", "hand"}));
}

TEST(OpenCvCamera, AtTheEndOfTheFileItStopsOrLoops) {
  const std::string video = write_video("short.avi", 3, 99);
  {
    EventLog log;
    log.keep_in_memory();
    Runtime runtime(run_config("file: " + video, 0.06), log);
    runtime.prepare();
    auto frames = runtime.bus().consume<ps::CameraFrame>("test", "camera.image", true);
    runtime.run();
    EXPECT_EQ(frames.version(), 3u);
    int ended = 0;
    for (const auto& e : log.events()) {
      if (e.type != "camera_ended") continue;
      ++ended;
      EXPECT_EQ(e.payload["frames"], 3);
      EXPECT_THAT(e.payload["reason"].get<std::string>(), HasSubstr(video));
    }
    EXPECT_EQ(ended, 1);
  }
  EventLog log;
  Runtime runtime(run_config("file: " + video + ", loop: true", 0.06), log);
  runtime.prepare();
  auto frames = runtime.bus().consume<ps::CameraFrame>("test", "camera.image", true);
  runtime.run();
  EXPECT_EQ(frames.version(), 6u);
}

TEST(OpenCvCamera, FramesOfTheWrongSizeAreRejectedWithACount) {
  const std::string video = write_video("small.avi", 4, 99, {320, 240});
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(run_config("file: " + video, 0.04), log);
  runtime.prepare();
  auto frames = runtime.bus().consume<ps::CameraFrame>("test", "camera.image", true);
  runtime.run();
  EXPECT_FALSE(frames.has_value());
  std::vector<std::uint64_t> counts;
  for (const auto& e : log.events()) {
    if (e.type != "camera_frame_rejected") continue;
    counts.push_back(e.payload["rejected"].get<std::uint64_t>());
    EXPECT_THAT(e.payload["reason"].get<std::string>(), HasSubstr("gave a 320x240 frame"));
  }
  EXPECT_EQ(counts, (std::vector<std::uint64_t>{1, 2, 3, 4}));
}

TEST(OpenCvCamera, AFileThatCannotBeOpenedIsNamed) {
  const std::string missing = scene::temp("no_such_video.avi").string();
  EXPECT_THAT(
      run_error(run_config("file: " + missing, 0.01)),
      HasSubstr("sensor.opencv_camera 'camera': video file '" + missing + "' cannot be opened (it does not exist)"));
  const std::string text = scene::temp("not_a_video.avi", "this is not a video\n").string();
  EXPECT_THAT(run_error(run_config("file: " + text, 0.01)),
              HasSubstr("video file '" + text + "' cannot be opened (not a video OpenCV can decode)"));
}

TEST(OpenCvCamera, ADeviceThatCannotBeOpenedIsNamed) {
  EXPECT_THAT(run_error(run_config("device: 57", 0.01)),
              HasSubstr("sensor.opencv_camera 'camera': camera device 57 cannot be opened"));
}

TEST(OpenCvCamera, ItNeedsEitherADeviceOrAFile) {
  EXPECT_THAT(run_error(run_config("loop: true", 0.01)), HasSubstr("give either 'device'"));
  EXPECT_THAT(run_error(run_config("device: 0, file: x.avi", 0.01)), HasSubstr("not both or neither"));
}

TEST(OpenCvCamera, AMissingOrMalformedCalibrationIsNamed) {
  const std::string video = write_video("for_calibration.avi", 1, 99);
  const std::string missing = scene::temp("missing_calibration.yaml").string();
  EXPECT_THAT(run_error(run_config("file: " + video, 0.01, missing)),
              HasSubstr(missing + ": calibration file does not exist"));
  const std::string broken = scene::temp("broken_calibration.yaml", "%YAML:1.0\n---\nimage_width: 640\n").string();
  EXPECT_THAT(run_error(run_config("file: " + video, 0.01, broken)),
              HasSubstr(broken + ": calibration has no 'image_height'"));
}
