// VisionChain: from one BGR image to percept data. HSV segmentation per configured
// colour, connected components into blobs, each blob's pixel centroid back-projected
// through the calibration onto the horizontal plane its object class lies on (the
// buttons' tops, the doors' top faces, the hand's back), lit from the blob's brightness
// (a door is never lit). The largest skin
// blob is the hand. percept.vision runs it on every new CameraFrame; the benchmark and
// the CLI's snapshot call it directly.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "selfsim/perception_system/camera_frame.hpp"
#include "selfsim/perception_system/percept_datum.hpp"
#include "selfsim/vision/calibration.hpp"

namespace selfsim::vision {

// One segmentation colour. Hue in degrees [0, 360) (h_min > h_max wraps through 0),
// saturation and value in [0, 1].
struct ColourRange {
  std::string name;          // "red"
  std::string object_class;  // what its blobs are: "button", "door" or "hand"
  double h_min = 0.0, h_max = 360.0;
  double s_min = 0.0, s_max = 1.0;
  double v_min = 0.0, v_max = 1.0;
};

struct VisionOptions {
  std::vector<ColourRange> colours;  // empty: default_colours()
  double min_area_px = 40.0;         // smaller blobs are noise
  double lit_value = 0.75;           // a button whose mean value (HSV V) is above is lit
  double button_plane_z = 0.03;      // the buttons' caps (base frame, m)
  double door_plane_z = 0.05;        // the sliding doors' panels' top faces (m; worlds/buttons_and_door.yaml's)
  double hand_plane_z = 0.135;       // the back of the hand (m)
};

// red, green, blue (buttons, lit or unlit as sensor.virtual_camera renders them), yellow
// (doors: a sliding door's panel, painted bright) and skin (hand).
[[nodiscard]] std::vector<ColourRange> default_colours();

struct VisionResult {
  std::vector<perception_system::PerceptDatum> percepts;
  perception_system::ImageDetections detections;
  std::uint64_t dropped_not_finite = 0;  // blobs whose position could not be computed
};

class VisionChain {
 public:
  VisionChain(Calibration calibration, VisionOptions options);

  // Runs the chain on a CV_8UC3 BGR image of the calibration's size (checked by the caller).
  [[nodiscard]] VisionResult process(const cv::Mat& bgr, double t, const std::string& camera);

  [[nodiscard]] const Calibration& calibration() const noexcept { return calibration_; }
  [[nodiscard]] const VisionOptions& options() const noexcept { return options_; }

 private:
  Calibration calibration_;
  VisionOptions options_;
  cv::Mat hsv_, mask_, part_, colour_ids_, labels_, stats_, centroids_;  // reused buffers
};

// A CameraFrame's pixels as a cv::Mat header (no copy). The frame must outlive the Mat.
[[nodiscard]] cv::Mat as_mat(const perception_system::CameraFrame& frame);
// Why a frame does not fit `calibration` ("" when it does): size, channels or byte count.
[[nodiscard]] std::string frame_problem(const perception_system::CameraFrame& frame, const Calibration& calibration);
// Copies an image (CV_8UC3) into a CameraFrame.
[[nodiscard]] perception_system::CameraFrame to_frame(const cv::Mat& bgr, double t, const std::string& camera);

}  // namespace selfsim::vision
