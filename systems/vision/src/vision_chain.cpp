// The vision chain (see vision_chain.hpp).
#include "selfsim/vision/vision_chain.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace selfsim::vision {

namespace ps = selfsim::perception_system;

std::vector<ColourRange> default_colours() {
  // OpenCV's 8-bit HSV: hue in 2-degree steps; these ranges are in degrees.
  return {
      {"red", "button", 340.0, 15.0, 0.6, 1.0, 0.25, 1.0},
      {"green", "button", 90.0, 150.0, 0.6, 1.0, 0.25, 1.0},
      {"blue", "button", 195.0, 240.0, 0.6, 1.0, 0.25, 1.0},
      // A sliding door's panel; skin (hue 10-40, saturation 0.2-0.6) stays out of it.
      {"yellow", "door", 45.0, 70.0, 0.6, 1.0, 0.25, 1.0},
      {"skin", "hand", 10.0, 40.0, 0.2, 0.6, 0.5, 1.0},
  };
}

VisionChain::VisionChain(Calibration calibration, VisionOptions options)
    : calibration_(std::move(calibration)), options_(std::move(options)) {
  if (options_.colours.empty()) options_.colours = default_colours();
}

namespace {

int hue8(double degrees) { return std::clamp(static_cast<int>(std::lround(degrees / 2.0)), 0, 180); }
// cos and sin of each 8-bit hue (2-degree steps).
const std::array<std::array<double, 2>, 256> unit_hue = [] {
  std::array<std::array<double, 2>, 256> table{};
  for (std::size_t k = 0; k < table.size(); ++k) {
    const double a = static_cast<double>(k) * 2.0 * std::numbers::pi / 180.0;
    table[k] = {std::cos(a), std::sin(a)};
  }
  return table;
}();

int unit8(double x) { return std::clamp(static_cast<int>(std::lround(x * 255.0)), 0, 255); }

}  // namespace

VisionResult VisionChain::process(const cv::Mat& bgr, double t, const std::string& camera) {
  VisionResult result;
  result.detections.t = t;
  result.detections.camera = camera;
  result.detections.width = bgr.cols;
  result.detections.height = bgr.rows;
  cv::cvtColor(bgr, hsv_, cv::COLOR_BGR2HSV);
  // One image of colour indices (1 + the colour's index, 0: none), then one pass of
  // connected components over it: the pass costs more than all the thresholds together.
  colour_ids_.create(hsv_.size(), CV_8U);
  colour_ids_.setTo(0);
  for (std::size_t k = 0; k < options_.colours.size() && k < 254; ++k) {
    const auto& colour = options_.colours[k];
    const int s0 = unit8(colour.s_min), s1 = unit8(colour.s_max), v0 = unit8(colour.v_min), v1 = unit8(colour.v_max);
    const int h0 = hue8(colour.h_min);
    const int h1 = hue8(colour.h_max);
    if (h0 <= h1) {
      cv::inRange(hsv_, cv::Scalar(h0, s0, v0), cv::Scalar(h1, s1, v1), mask_);
    } else {  // wraps through 0
      cv::inRange(hsv_, cv::Scalar(h0, s0, v0), cv::Scalar(180, s1, v1), mask_);
      cv::inRange(hsv_, cv::Scalar(0, s0, v0), cv::Scalar(h1, s1, v1), part_);
      cv::bitwise_or(mask_, part_, mask_);
    }
    colour_ids_.setTo(static_cast<int>(k + 1), mask_);
  }
  const int n = cv::connectedComponentsWithStats(colour_ids_, labels_, stats_, centroids_, 8, CV_32S);

  struct Candidate {
    int label;
    std::size_t colour;
    cv::Rect box;
    int area;
  };
  std::vector<Candidate> candidates;
  std::vector<int> votes(options_.colours.size() + 1);
  for (int i = 1; i < n; ++i) {
    const int area = stats_.at<int>(i, cv::CC_STAT_AREA);
    if (area < options_.min_area_px) continue;
    const cv::Rect box(stats_.at<int>(i, cv::CC_STAT_LEFT), stats_.at<int>(i, cv::CC_STAT_TOP),
                       stats_.at<int>(i, cv::CC_STAT_WIDTH), stats_.at<int>(i, cv::CC_STAT_HEIGHT));
    // The blob's colour: the one most of its pixels have.
    std::fill(votes.begin(), votes.end(), 0);
    for (int r = box.y; r < box.y + box.height; ++r) {
      const auto* lr = labels_.ptr<int>(r);
      const auto* cr = colour_ids_.ptr<std::uint8_t>(r);
      for (int c = box.x; c < box.x + box.width; ++c) {
        if (lr[c] == i) ++votes[cr[c]];
      }
    }
    const auto best = static_cast<std::size_t>(std::max_element(votes.begin() + 1, votes.end()) - votes.begin());
    candidates.push_back({i, best - 1, box, area});
  }
  // In the order of the configured colours (then the image's raster order), as each
  // colour once had its own pass: a stable order for the percept tree and the beliefs.
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.colour < b.colour; });
  // One hand per colour of class hand: its largest blob.
  std::vector<int> largest(options_.colours.size(), -1);
  for (const auto& c : candidates) {
    if (options_.colours[c.colour].object_class != "hand") continue;
    if (largest[c.colour] < 0 || c.area > stats_.at<int>(largest[c.colour], cv::CC_STAT_AREA))
      largest[c.colour] = c.label;
  }

  for (const auto& cand : candidates) {
    const auto& colour = options_.colours[cand.colour];
    const bool is_hand = colour.object_class == "hand";
    const bool is_door = colour.object_class == "door";
    if (is_hand && cand.label != largest[cand.colour]) continue;
    const cv::Rect& box = cand.box;
    const int area = cand.area;
    const int i = cand.label;
    {
      const cv::Point2d centroid(centroids_.at<double>(i, 0), centroids_.at<double>(i, 1));
      // Mean colour; hue is circular (a red blob straddles 0/360), so as a mean of unit vectors.
      double sx = 0.0, sy = 0.0, ss = 0.0, sv = 0.0;
      for (int r = box.y; r < box.y + box.height; ++r) {
        const auto* lr = labels_.ptr<int>(r);
        const auto* hr = hsv_.ptr<cv::Vec3b>(r);
        for (int c = box.x; c < box.x + box.width; ++c) {
          if (lr[c] != i) continue;
          sx += unit_hue[hr[c][0]][0];
          sy += unit_hue[hr[c][0]][1];
          ss += hr[c][1];
          sv += hr[c][2];
        }
      }
      double h = std::atan2(sy, sx) * 180.0 / std::numbers::pi;
      if (h < 0.0) h += 360.0;
      const ps::Hsv hsv{h, ss / area / 255.0, sv / area / 255.0};
      const double plane = is_hand ? options_.hand_plane_z : is_door ? options_.door_plane_z : options_.button_plane_z;
      const auto position = calibration_.on_plane(centroid, plane);
      if (!position || !position->allFinite()) {
        ++result.dropped_not_finite;
        continue;
      }
      ps::PerceptDatum datum;
      datum.modality = ps::Modality::Visual;
      datum.sensor = camera;
      datum.t = t;
      datum.position = *position;
      datum.colour = hsv;
      datum.object_class = colour.object_class;
      // A door is painted, not lit: however bright, it says lit false.
      const bool lit = !is_door && hsv.v > options_.lit_value;
      if (!is_hand) datum.lit = lit;
      datum.confidence = std::min(1.0, area / (4.0 * options_.min_area_px));
      datum.values["area_px"] = area;
      datum.values["u"] = centroid.x;
      datum.values["v"] = centroid.y;
      result.percepts.push_back(std::move(datum));
      result.detections.detections.push_back(ps::ImageDetection{colour.object_class, colour.name, centroid.x,
                                                                centroid.y, box.x, box.y, box.width, box.height,
                                                                static_cast<double>(area), !is_hand && lit, hsv});
    }
  }
  return result;
}

cv::Mat as_mat(const ps::CameraFrame& frame) {
  // OpenCV's Mat header takes a non-const pointer; the chain only reads it.
  return cv::Mat(frame.height, frame.width, CV_8UC3, const_cast<std::uint8_t*>(frame.pixels.data()));
}

std::string frame_problem(const ps::CameraFrame& frame, const Calibration& calibration) {
  if (frame.channels != 3) {
    return "has " + std::to_string(frame.channels) + " channels, expected 3 (BGR)";
  }
  if (frame.width != calibration.width || frame.height != calibration.height) {
    return "is " + std::to_string(frame.width) + "x" + std::to_string(frame.height) + ", the calibration is " +
           std::to_string(calibration.width) + "x" + std::to_string(calibration.height);
  }
  if (frame.pixels.size() != frame.expected_bytes()) {
    return "has " + std::to_string(frame.pixels.size()) + " bytes, expected " + std::to_string(frame.expected_bytes());
  }
  return "";
}

ps::CameraFrame to_frame(const cv::Mat& bgr, double t, const std::string& camera) {
  ps::CameraFrame frame;
  frame.t = t;
  frame.camera = camera;
  frame.width = bgr.cols;
  frame.height = bgr.rows;
  frame.channels = 3;
  const cv::Mat continuous = bgr.isContinuous() ? bgr : bgr.clone();
  frame.pixels.assign(continuous.datastart, continuous.dataend);
  return frame;
}

}  // namespace selfsim::vision
