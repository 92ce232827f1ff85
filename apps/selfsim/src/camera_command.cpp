// `selfsim camera snapshot CONFIG OUT.png [--tick N]`: runs a configuration's first N
// ticks, takes the latest CameraFrame a camera published and the detections the vision
// chain (percept.vision) made in it, draws the detections on the frame (each in the hue of
// its blob, labelled by the detection's own colour name and class) and writes a PNG.
// The only part of the command line that uses OpenCV (drawing and PNG encoding).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "commands.hpp"
#include "selfsim/log.hpp"
#include "selfsim/perception_system/camera_frame.hpp"
#include "selfsim/runtime/runtime.hpp"

namespace selfsim::cli {

namespace {

namespace ps = selfsim::perception_system;

// The colour to outline a detection in: the hue of its blob's mean colour at full
// saturation and brightness, so a lit and an unlit button of one colour, and a colour no
// one wrote down here, are drawn alike and readably. A grey blob (no hue to speak of) is
// outlined in mid grey.
cv::Scalar draw_colour(const ps::ImageDetection& d) {
  constexpr double kGreyBelowSaturation = 0.15;
  if (!(d.mean_colour.s >= kGreyBelowSaturation)) return {128, 128, 128};
  const double hue = std::fmod(std::fmod(d.mean_colour.h, 360.0) + 360.0, 360.0);
  // OpenCV's 8-bit HSV: hue in 2-degree steps [0, 180).
  const cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(std::min(179.0, std::round(hue / 2.0)), 255, 255));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

void draw(cv::Mat& image, const ps::ImageDetections& detections) {
  for (const auto& d : detections.detections) {
    const cv::Scalar colour = draw_colour(d);
    cv::rectangle(image, cv::Rect(d.x - 2, d.y - 2, d.w + 4, d.h + 4), cv::Scalar(255, 255, 255), 2);
    cv::rectangle(image, cv::Rect(d.x - 2, d.y - 2, d.w + 4, d.h + 4), colour, 1);
    const cv::Point centre(static_cast<int>(d.u), static_cast<int>(d.v));
    cv::drawMarker(image, centre, cv::Scalar(255, 255, 255), cv::MARKER_CROSS, 8, 1);
    // Everything in the label comes from the detection: its colour's name, its class, lit.
    const std::string label = d.colour + " " + d.object_class + (d.lit ? " lit" : "");
    cv::putText(image, label, cv::Point(d.x, std::max(12, d.y - 6)), cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
}

}  // namespace

void add_camera_command(CLI::App& app) {
  auto* camera = app.add_subcommand("camera", "Look through a configuration's camera");
  camera->require_subcommand(1);
  auto* cmd = camera->add_subcommand("snapshot",
                                     "Run a config's first ticks and write the camera's last frame "
                                     "with the vision's detections drawn on it as a PNG");
  struct Options {
    std::string config;
    std::string out;
    std::uint64_t tick = 1;
    std::string channel = "camera.image";
    std::string detections = "vision.detections";
    std::vector<std::string> plugin_paths;
  };
  auto options = std::make_shared<Options>();
  cmd->add_option("CONFIG", options->config,
                  "The YAML configuration (with a camera and, for detections, percept.vision)")
      ->required();
  cmd->add_option("OUT", options->out, "The PNG file to write")->required();
  cmd->add_option("--tick", options->tick, "Run this many ticks first")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--channel", options->channel, "The CameraFrame channel")->capture_default_str();
  cmd->add_option("--detections", options->detections, "The vision's detections channel")->capture_default_str();
  cmd->add_option("--plugin-path", options->plugin_paths, "Also search DIR for plugins (repeatable)");
  cmd->callback([options] {
    try {
      EventLog events;
      Config config = load_config(options->config);
      RuntimeOptions runtime_options;
      runtime_options.extra_plugin_paths = options->plugin_paths;
      runtime_options.clock = ClockKind::Sim;
      runtime_options.duration_s = static_cast<double>(options->tick) / config.scheduler.rate_hz;
      Runtime runtime(std::move(config), events, runtime_options);
      runtime.prepare();
      auto frames = runtime.bus().consume<ps::CameraFrame>("camera snapshot", options->channel, true);
      auto detections = runtime.bus().consume<ps::ImageDetections>("camera snapshot", options->detections, true);
      const std::uint64_t ticks = runtime.run();
      const ps::CameraFrame* frame = frames.latest();
      if (frame == nullptr) {
        throw Error("no camera published a frame on channel '" + options->channel + "' in the first " +
                    std::to_string(ticks) + " ticks of " + options->config +
                    " (is there a camera, not in ground-truth mode, and is --tick past its first frame?)");
      }
      if (frame->channels != 3 || frame->pixels.size() != frame->expected_bytes()) {
        throw Error("the frame on channel '" + options->channel + "' is not a " + std::to_string(frame->width) + "x" +
                    std::to_string(frame->height) + " BGR image");
      }
      cv::Mat image =
          cv::Mat(frame->height, frame->width, CV_8UC3, const_cast<std::uint8_t*>(frame->pixels.data())).clone();
      std::size_t drawn = 0;
      if (const ps::ImageDetections* d = detections.latest()) {
        draw(image, *d);
        drawn = d->detections.size();
      } else {
        log().warn("no detections on channel '{}' (no percept.vision in the config?): writing the frame alone",
                   options->detections);
      }
      bool written = false;
      try {
        written = cv::imwrite(options->out, image);
      } catch (const cv::Exception& e) {
        throw Error("cannot write '" + options->out + "': " + e.err);
      }
      if (!written)
        throw Error("cannot write '" + options->out + "' (is the folder there, and does the name end in .png?)");
      std::cout << "wrote " << options->out << ": frame of '" << frame->camera << "' at t = " << frame->t << " s, "
                << drawn << (drawn == 1 ? " detection" : " detections") << "\n";
    } catch (const Exit&) {
      throw;
    } catch (const std::exception& e) {
      throw Exit{print_problems(e)};
    }
  });
}

}  // namespace selfsim::cli
