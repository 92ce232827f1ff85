// `selfsim camera snapshot` draws each detection in the colour of what was detected, so a
// world with a button of a colour the command line never heard of (yellow) is drawn in
// that colour with no code change: the command line names no scene object.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "run_cli.hpp"

using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

using selfsim::cli_test::run_cli;

fs::path scratch(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("selfsim_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A table with a yellow and a red button under the overhead camera, no robot, no human;
// the vision segments yellow and red.
fs::path yellow_and_red_config(const fs::path& dir) {
  std::ofstream(dir / "world.yaml") << "description: a yellow and a red button\n"
                                       "table: {position: [0.50, 0.0, -0.02], size: [0.80, 1.20, 0.04]}\n"
                                       "buttons:\n"
                                       "  - {id: sun, color: yellow, position: [0.36, -0.30, 0.0]}\n"
                                       "  - {id: fire, color: red, position: [0.27, -0.06, 0.0], on: true}\n";
  const std::string calibration = std::string(SELFSIM_SOURCE_DIR) + "/configs/cameras/overhead.yaml";
  std::ofstream(dir / "config.yaml")
      << "plugins: {load: [virtual_world, virtual_camera, vision]}\n"
         "scheduler: {rate_hz: 100, clock: sim}\n"
         "components:\n"
         "  - {name: world, type: world.virtual, params: {file: world.yaml, robot: false}}\n"
         "  - {name: camera, type: sensor.virtual_camera, params: {world: world, calibration: '"
      << calibration
      << "', robot: false}}\n"
         "  - name: vision\n"
         "    type: percept.vision\n"
         "    params:\n"
         "      calibration: '"
      << calibration
      << "'\n"
         "      colours:\n"
         "        - {name: yellow, class: button, h: [45, 70], s: [0.6, 1.0], v: [0.25, 1.0]}\n"
         "        - {name: red, class: button, h: [340, 15], s: [0.6, 1.0], v: [0.25, 1.0]}\n";
  return dir / "config.yaml";
}

// Hue in degrees of a BGR pixel, or -1 when it is too grey to have one.
double hue_of(const cv::Vec3b& bgr) {
  cv::Mat hsv;
  cv::cvtColor(cv::Mat(1, 1, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2])), hsv, cv::COLOR_BGR2HSV);
  const cv::Vec3b p = hsv.at<cv::Vec3b>(0, 0);
  return p[1] < 128 || p[2] < 128 ? -1.0 : 2.0 * p[0];
}

}  // namespace

TEST(CameraSnapshot, EachDetectionIsDrawnInTheColourOfWhatWasDetected) {
  const fs::path dir = scratch("snapshot_colours");
  const fs::path config = yellow_and_red_config(dir);
  const auto drawn = run_cli("camera snapshot " + config.string() + " " + (dir / "drawn.png").string());
  ASSERT_EQ(drawn.status, 0) << drawn.text;
  EXPECT_THAT(drawn.text, HasSubstr("2 detections"));
  // The same frame without detections (no channel has them): what differs is the drawing.
  const auto plain = run_cli("camera snapshot " + config.string() + " " + (dir / "plain.png").string() +
                             " --detections no.detections");
  ASSERT_EQ(plain.status, 0) << plain.text;
  const cv::Mat with = cv::imread((dir / "drawn.png").string());
  const cv::Mat without = cv::imread((dir / "plain.png").string());
  ASSERT_FALSE(with.empty());
  ASSERT_EQ(with.size(), without.size());

  int yellow = 0, red = 0, other = 0;
  for (int r = 0; r < with.rows; ++r) {
    for (int c = 0; c < with.cols; ++c) {
      const cv::Vec3b p = with.at<cv::Vec3b>(r, c);
      if (p == without.at<cv::Vec3b>(r, c)) continue;
      const double hue = hue_of(p);
      if (hue < 0) continue;  // white outlines, markers and labels
      if (hue >= 45 && hue <= 70)
        ++yellow;
      else if (hue >= 340 || hue <= 15)
        ++red;
      else
        ++other;
    }
  }
  EXPECT_GT(yellow, 40) << "the yellow button's outline is not drawn in yellow";
  EXPECT_GT(red, 40) << "the red button's outline is not drawn in red";
  EXPECT_LT(other, (yellow + red) / 10) << "outline pixels of other colours";
}
