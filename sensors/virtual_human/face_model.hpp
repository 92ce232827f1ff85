// The virtual human's face as a face tracker sees it: 2D facial feature points (brows, eye
// corners, lids, mouth corners, lips, nose tip) that move with facial expressions, placed
// in the image by the head's translation, scale and in-plane rotation, with seeded
// tracker noise and natural blinks. The facial mapping learns one small network per
// facial region (left eye and brow, right eye and brow, mouth) from these points, so
// each expression moves named regions only, and there are expressions that move one
// region (or one side) alone.
//
// Canonical shape: units of face width, origin at the face's centre (the point a tracker
// reports as the head's translation), x towards the image's right, y down. "left" and
// "right" are the person's own sides: facing a camera (not mirrored), the person's left
// is on the image's right, at positive x. The nose tip is a stable reference that no
// expression moves.
//
// Expressions (regions they move):
//   neutral        none: blends every other expression back towards zero
//   smile          mouth (corners up and out, lips part slightly); lower lids (cheek raise)
//   sad            brows (inner ends up, outer ends down); upper lids droop; mouth corners down
//   surprise       brows up; eyes wide (upper lids up); mouth open (jaw drop)
//   anger          brows down and together; lids tighten; lips pressed
//   disgust        upper lip raised; brows lowered; lower lids up; mouth corners down
//   brows_up       both brows only
//   brows_down     both brows only (down and together)
//   left_brow_up   the left brow only (a cocked eyebrow)
//   right_brow_up  the right brow only
//   mouth_open     mouth only (jaw drop)
//   eyes_closed    both eyes' lids only
//   left_wink      the left eye's lids only
//   right_wink     the right eye's lids only
//   left_brow_inner_up, right_brow_inner_up   one brow's inner end (and a little its middle)
//   left_brow_outer_up, right_brow_outer_up   one brow's outer end (and a little its middle)
//   left_brow_down, right_brow_down           one brow, down and in
//   left_eye_wide, right_eye_wide             one eye's lids apart
//   left_lower_lid_up, right_lower_lid_up     one eye's lower lid up
//   mouth_corners_up, mouth_corners_down      both mouth corners only (no cheek raise)
//   mouth_stretch                             both mouth corners outwards
//   upper_lip_up, lower_lip_down              one lip only
//   blink          both eyes' lids, briefly: a deliberate blink that leaves the blend alone
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "selfsim/mocap/face_frame.hpp"

namespace selfsim::virtual_human {

// Where the face is in the image, as a face tracker would report it.
struct HeadInImage {
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();  // the face's centre, pixels
  double scale = 1.0;                                     // size relative to the reference distance (> 0)
  double roll = 0.0;  // in-plane rotation, radians, counter-clockwise as seen in the image
};

struct FaceOptions {
  double point_noise_px = 0.3;         // tracker noise, standard deviation per coordinate (>= 0)
  double face_width_px = 120.0;        // the face's width in the image at scale 1 (> 0)
  double mean_blink_interval_s = 4.0;  // natural blinks, on average this far apart; 0: none
  double blink_duration_s = 0.15;      // one blink, closing and reopening (> 0)
};

// Not thread-safe: one owner calls it (the virtual human's tick).
class FaceModel {
 public:
  // Throws selfsim::Error naming a bad option.
  FaceModel(FaceOptions options, std::uint64_t seed);

  // The documented list above, in that order.
  [[nodiscard]] static const std::vector<std::string>& expressions();

  // Starts blending from the face's shape at time t towards `expression` alone at
  // `intensity` in [0,1] (every other expression towards 0), over `blend_s` >= 0 seconds
  // with a minimum-jerk profile; blend_s 0 switches at once. "neutral" at intensity i
  // scales every expression's weight by (1 - i): 1 is fully neutral. "blink" starts a
  // deliberate blink of depth `intensity` at t lasting blend_s (0: the options' blink
  // duration) and leaves the expression blend as it is. Throws selfsim::Error for an
  // unknown expression (naming the nearest known one), an intensity outside [0,1], a
  // negative blend, or a t earlier than the previous call's.
  void set_expression(const std::string& expression, double intensity, double t, double blend_s);

  // Like set_expression, towards several expressions at once (each weight in [0,1];
  // expressions left out go to 0), e.g. a cocked brow with a smile. "neutral" and
  // "blink" are not weights here. Throws selfsim::Error as set_expression does.
  void set_weights(const std::vector<std::pair<std::string, double>>& weights, double t, double blend_s);

  // Ground truth at time t: every expression in expressions() order with its weight.
  // "neutral" is 1 minus the sum of the others (at least 0); "blink" is how closed the
  // lids are by blinks (natural or deliberate), 0 to 1. A t before the last
  // set_expression sees the state that call started from.
  [[nodiscard]] std::vector<std::pair<std::string, double>> weights(double t) const;

  // The noise-free shape at time t in canonical coordinates (face widths, head-aligned),
  // one point per point_names() entry.
  [[nodiscard]] std::vector<Eigen::Vector2d> shape(double t) const;

  // The tracker's reading at time t: shape(t) scaled by face_width_px * head.scale,
  // rotated by head.roll, moved to head.translation, plus seeded Gaussian noise per point
  // (each call draws fresh noise; the same seed and calls give the same frames). The
  // frame's head fields are the head's exact pose. Throws selfsim::Error for a
  // non-finite t or head, or a scale that is not positive.
  [[nodiscard]] mocap::FaceFrame frame(double t, const HeadInImage& head, const std::string& source);

  // The points' names, one shared list for every frame of this model.
  [[nodiscard]] const std::shared_ptr<const std::vector<std::string>>& point_names() const { return names_; }

 private:
  struct Blink {
    double start = 0.0;
    double duration = 0.0;
    double depth = 1.0;
  };

  void check_time(double t, const std::string& what) const;
  void start_blend(std::vector<double> target, double t, double blend_s);
  [[nodiscard]] std::vector<double> blend_weights(double t) const;  // one per expression shape
  [[nodiscard]] double blink_closure(double t) const;
  [[nodiscard]] double natural_blink(double t) const;

  FaceOptions options_;
  std::uint64_t blink_seed_;
  std::shared_ptr<const std::vector<std::string>> names_;
  std::mt19937_64 noise_rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};

  std::vector<double> blend_from_;
  std::vector<double> blend_to_;
  double blend_start_ = 0.0;
  double blend_s_ = 0.0;
  bool any_call_ = false;
  double last_call_t_ = 0.0;
  std::vector<Blink> deliberate_blinks_;
};

}  // namespace selfsim::virtual_human
