// CameraFrame: one image from a camera driver (sensor.virtual_camera, sensor.opencv_camera)
// as it travels on the bus to the vision chain (percept.vision), without the core
// depending on OpenCV: the plugins wrap `pixels` as a cv::Mat header, no copy.
// ImageDetections: what the vision chain found in one frame, in pixels, for drawing
// (`selfsim camera snapshot`) and for inspection; the percept data it posts carry the
// same detections placed in the base frame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "selfsim/perception_system/percept_datum.hpp"

namespace selfsim::perception_system {

struct CameraFrame {
  double t = 0.0;      // run time when the image was taken (s)
  std::string camera;  // the producing component's name
  int width = 0;
  int height = 0;
  int channels = 3;                  // 3: BGR, 8 bits per channel, rows packed without padding
  std::vector<std::uint8_t> pixels;  // width * height * channels bytes, row by row

  // The byte count the size and channels call for.
  [[nodiscard]] std::size_t expected_bytes() const noexcept {
    if (width <= 0 || height <= 0 || channels <= 0) return 0;
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(channels);
  }
};

// One blob the vision chain accepted.
struct ImageDetection {
  std::string object_class;  // "button" or "hand"
  std::string colour;        // the segmentation colour that found it: "red", "skin"...
  double u = 0.0;            // centroid, pixels
  double v = 0.0;
  int x = 0, y = 0, w = 0, h = 0;  // bounding box, pixels
  double area = 0.0;               // pixels
  bool lit = false;
  Hsv mean_colour;  // the mean colour of the blob's pixels (what to draw it in)
};

struct ImageDetections {
  double t = 0.0;
  std::string camera;
  int width = 0;
  int height = 0;
  std::vector<ImageDetection> detections;
};

}  // namespace selfsim::perception_system
