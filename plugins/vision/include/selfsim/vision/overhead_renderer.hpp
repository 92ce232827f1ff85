// OverheadRenderer: draws the virtual world as a calibrated camera sees it (the table,
// the buttons' caps lit or unlit in their colours, the human's hand in skin colour and
// the sleeved forearm), with seeded pixel noise and an optional occluding rectangle.
// sensor.virtual_camera renders with it; tests and the benchmark make frames with it.
// It draws what the vision chain needs to see, not a photograph: flat-shaded, no robot.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>

#include "selfsim/guard/world.hpp"
#include "selfsim/perception_system/percept_datum.hpp"
#include "selfsim/vision/calibration.hpp"
#include "selfsim/vision/vision_chain.hpp"
#include "selfsim/world/virtual_world.hpp"

namespace selfsim::vision {

struct RenderOptions {
  double noise_sigma = 0.0;          // Gaussian pixel noise (grey levels, 0..255)
  std::optional<cv::Rect> occlusion;  // a rectangle painted over the image (pixels)
};

// BGR colours of the render; the vision's default segmentation ranges match them.
[[nodiscard]] cv::Scalar button_colour(const std::string& colour_name, bool lit);

// What the vision chain gives for this world when it sees everything: one datum per button
// whose cap is in the image (its cap's centre at `options.button_plane_z`, its render
// colour, lit when on) and one for the hand (the centre of the back of the hand). The
// ground-truth mode of sensor.virtual_camera posts these instead of rendering.
[[nodiscard]] std::vector<perception_system::PerceptDatum> ground_truth_percepts(
    const world::WorldState& state, const std::vector<guard::WorldObject>& obstacles, const Calibration& calibration,
    const VisionOptions& options, double t, const std::string& camera);

class OverheadRenderer {
 public:
  OverheadRenderer(Calibration calibration, RenderOptions options, std::uint64_t seed);

  // Renders the world into `image` (made the calibration's size, CV_8UC3): the buttons
  // from `state` (lit when on), the table and the human's hand and forearm from the
  // world's obstacles (VirtualWorld::obstacles(): "table", "human_hand", "human_forearm").
  void render(const world::WorldState& state, const std::vector<guard::WorldObject>& obstacles, cv::Mat& image);

  [[nodiscard]] const Calibration& calibration() const noexcept { return calibration_; }

 private:
  void fill_polygon(cv::Mat& image, const std::vector<Eigen::Vector3d>& corners, const cv::Scalar& colour) const;

  Calibration calibration_;
  RenderOptions options_;
  cv::RNG rng_;
  cv::Mat noise_;
};

}  // namespace selfsim::vision
