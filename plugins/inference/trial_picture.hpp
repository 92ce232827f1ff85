// TrialPicture: a picture of Leo's internal state for one trial of inference and help,
// drawn with OpenCV for people who would rather look than read the event log. Left, the
// table from above in the robot's base frame (x toward the person, drawn upward; y to the
// robot's left, drawn leftward): the objects the robot believes in (lit, locked, their
// relations), the person's hand and its path over the motion, the chunk's Movement Axis
// (mean and major axis), the robot's reach. Right, text panels: the motion the matcher
// recognised and its score per movement, the candidate actions with their fit, the
// inferred segment and its parameters, the goal's verdict in the simulation context, and
// the help chosen and why.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace selfsim::inference_plugin {

struct TrialScene {
  struct Object {
    std::string id, object_class, colour;  // colour: a name ("red", "blue", "green") or ""
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    bool lit = false, locked = false;
    std::string locks;  // the id of the object it locks, or ""
  };
  struct Candidate {
    std::string segment, parameters;  // "push_button", "target=blue"
    double fit = 0.0;                 // metres from the hand
  };

  double t = 0.0;           // run time the picture shows (s)
  std::uint64_t trial = 0;  // 0: a motion that fitted no action
  std::uint64_t chunk = 0;
  std::string motion;  // the recognised movement ("push")
  double chunk_start = 0.0, chunk_end = 0.0;
  std::vector<std::pair<std::string, double>> scores;  // the matcher's, best first
  std::size_t votes = 0, observations = 0;
  std::vector<Object> objects;
  std::optional<Eigen::Vector3d> human_hand, robot_hand;
  std::vector<Eigen::Vector3d> hand_path;  // the person's hand over the chunk, oldest first
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> movement_axis;  // its two ends
  Eigen::Vector3d robot_base = Eigen::Vector3d::Zero();
  double robot_reach = 0.0;
  std::vector<Candidate> candidates;  // best first
  std::string segment, parameters;    // inferred ("" if none)
  std::string goal;                   // "button_on(blue)"
  std::optional<bool> goal_met;       // nullopt: not evaluated yet
  std::vector<std::string> unmet;     // labels
  std::string strategy, reason;       // the help decided ("" if none yet)
};

class TrialPicture {
 public:
  // Pictures of `width` x `height` pixels; the table view shows x in [x_min, x_max] m.
  explicit TrialPicture(int width = 1280, int height = 720, double x_min = -0.1, double x_max = 1.0);

  // Draws the scene (BGR, 8 bits, width x height). Positions that are not finite are
  // skipped; empty fields show as "none" (or "not evaluated", "not decided yet").
  [[nodiscard]] cv::Mat draw(const TrialScene& scene) const;

  // The table drawn under the objects (base frame, m); by default that of
  // configs/worlds/buttons.yaml. A table that is not finite, empty or over 20 m is ignored.
  void set_table(double x_min, double x_max, double y_min, double y_max);

  // Where a point of the base frame lands in the picture (pixels; its z is ignored).
  [[nodiscard]] cv::Point2d to_pixel(const Eigen::Vector3d& p) const;
  // The width of the table view on the left (pixels); the text panels take the rest.
  [[nodiscard]] int view_width() const;

 private:
  [[nodiscard]] double ui_scale() const;          // font and line sizes relative to 1280 x 720
  [[nodiscard]] double metres_to_pixels() const;  // the table view's scale

  int width_, height_;
  double x_min_, x_max_;
  std::array<double, 4> table_{0.1, 0.9, -0.6, 0.6};  // x_min, x_max, y_min, y_max
};

}  // namespace selfsim::inference_plugin
