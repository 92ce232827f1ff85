// OverheadRenderer: draws the virtual world as a calibrated camera sees it (the table,
// the buttons' caps lit or unlit in their colours, the sliding doors' panels' top faces in
// their colours (bright, as lit), the human's hand in skin colour and
// the sleeved forearm, the robot's links in grey-blue), with seeded pixel noise and an
// optional occluding rectangle. sensor.virtual_camera renders with it; tests and the
// benchmark make frames with it. It draws what the vision chain needs to see, not a
// photograph: flat-shaded, everything painted from the lowest to the highest, so what
// is above hides what is below it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <span>
#include <vector>

#include "selfsim/guard/world.hpp"
#include "selfsim/perception_system/percept_datum.hpp"
#include "selfsim/vision/calibration.hpp"
#include "selfsim/vision/vision_chain.hpp"
#include "selfsim/world/virtual_world.hpp"

namespace selfsim::vision {

struct RenderOptions {
  double noise_sigma = 0.0;           // Gaussian pixel noise (grey levels, 0..255)
  std::optional<cv::Rect> occlusion;  // a rectangle painted over the image (pixels)
};

// BGR colours of the render; the vision's default segmentation ranges match them.
[[nodiscard]] cv::Scalar button_colour(const std::string& colour_name, bool lit);

// The robot's body colour (BGR) at `height` (m, base frame): a low-saturation grey-blue that
// no default segmentation colour takes, lighter the higher the body, so links read as 3D.
[[nodiscard]] cv::Scalar robot_colour(double height);

// A robot body (VirtualWorld::robot_bodies()) as the camera sees it.
struct BodyView {
  std::size_t body = 0;         // its index in the bodies given
  double height = 0.0;          // its place in the painter's order: the middle of its z extent (m)
  std::vector<cv::Point> hull;  // its outline: the convex hull of its projected points, in pixels * 16
};

// Projects robot bodies through a calibration: each body's outline is the convex hull of
// its projected points (a box's corners, samples of a cylinder's rims, the circle along
// which the camera's rays touch a sphere, a mesh's points), which is exact for a convex
// body up to the sampling of curved rims. Reuses its buffers from call to call.
class BodyProjector {
 public:
  // The bodies that appear in the image, wholly or in part, in the order given; bodies
  // wholly outside the image or reaching behind the camera are left out. Valid until
  // the next call.
  [[nodiscard]] std::span<const BodyView> project(const Calibration& calibration,
                                                  const std::vector<guard::WorldObject>& bodies);

 private:
  std::vector<Eigen::Vector3d> points_;  // every body's sample points, base frame
  std::vector<std::size_t> first_;       // where each body's points start (one more entry at the end)
  std::vector<double> heights_;
  std::vector<cv::Point3d> camera_points_;
  std::vector<cv::Point2d> pixels_;
  std::vector<cv::Point> fixed_;
  std::vector<BodyView> views_;
  std::size_t used_ = 0;  // views_ entries in use (the rest keep their buffers)
};

// What the vision chain gives for this world when it sees everything: one datum per button
// whose cap is in the image (its cap's centre at `options.button_plane_z`, its render
// colour, lit when on), one per door whose panel's top face is in the image (class door,
// the face's centre at its height, its render colour, lit false) and one for the hand (the
// centre of the back of the hand). A button or door whose cap's or top face's centre is
// covered by a robot body above it (seen from the camera: inside the body's outline) is not
// seen, as in the rendered image. The ground-truth mode of
// sensor.virtual_camera posts these instead of rendering.
[[nodiscard]] std::vector<perception_system::PerceptDatum> ground_truth_percepts(
    const world::WorldState& state, const std::vector<guard::WorldObject>& obstacles,
    const std::vector<guard::WorldObject>& robot_bodies, const Calibration& calibration, const VisionOptions& options,
    double t, const std::string& camera);
// The same for a world without a robot.
[[nodiscard]] std::vector<perception_system::PerceptDatum> ground_truth_percepts(
    const world::WorldState& state, const std::vector<guard::WorldObject>& obstacles, const Calibration& calibration,
    const VisionOptions& options, double t, const std::string& camera);

class OverheadRenderer {
 public:
  OverheadRenderer(Calibration calibration, RenderOptions options, std::uint64_t seed);

  // Renders the world into `image` (made the calibration's size, CV_8UC3): the buttons
  // from `state` (lit when on), the doors' panels' top faces from `state`, the table and the human's hand and forearm
  // from the world's obstacles (VirtualWorld::obstacles(): "table", "human_hand", "human_forearm"), the robot from its
  // bodies (VirtualWorld::robot_bodies(), each filled as its outline, see BodyProjector, in robot_colour() with a
  // darker rim). Painted in order of height: the table by its top, a button by its cap, a door by its top face, a human
  // part or a robot body by its middle.
  void render(const world::WorldState& state, const std::vector<guard::WorldObject>& obstacles,
              const std::vector<guard::WorldObject>& robot_bodies, cv::Mat& image);
  // The same without a robot.
  void render(const world::WorldState& state, const std::vector<guard::WorldObject>& obstacles, cv::Mat& image);

  [[nodiscard]] const Calibration& calibration() const noexcept { return calibration_; }

 private:
  void fill_polygon(cv::Mat& image, const std::vector<Eigen::Vector3d>& corners, const cv::Scalar& colour) const;

  Calibration calibration_;
  RenderOptions options_;
  cv::RNG rng_;
  cv::Mat noise_;
  BodyProjector projector_;
};

}  // namespace selfsim::vision
