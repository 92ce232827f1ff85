// The face map of one region (thesis 3.1.5): a two-layer network, `hidden` tanh nodes (7,
// as the thesis found best) and linear outputs, from the region's facial feature points,
// normalised for the face's scale, translation and rotation (normalised_face_points), to
// the robot's joint angles of that region (the left eye and brow, the right eye and brow,
// the mouth). Trained by Levenberg-Marquardt on inputs and outputs standardised per
// dimension, with a little weight decay, from several seeded starts (the best is kept).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "selfsim/mocap/face_frame.hpp"

namespace selfsim::mapping {

struct FaceNetworkOptions {
  int hidden = 7;
  int iterations = 300;        // Levenberg-Marquardt steps per start at most
  int starts = 3;              // seeded random starts; the lowest training error is kept
  double weight_decay = 1e-3;  // on the standardised weights
  std::uint64_t seed = 1;
};

struct FaceFitReport {
  std::size_t samples = 0;
  double rms = 0.0;  // the training error, in output units
};

class FaceNetwork {
 public:
  // inputs: one column per sample (I rows), outputs: one column per sample (O rows), at
  // least 2 samples. Throws selfsim::Error for mismatched sizes, too few samples or a
  // non-finite value; the network is then left as it was.
  FaceFitReport fit(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& outputs,
                    const FaceNetworkOptions& options = {});
  // y = the network at x (sizes as trained; nothing checked, nothing allocated).
  void map(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y) const;

  // The trained weights as map() uses them (the standardisation folded in): hidden x
  // inputs, hidden, outputs x hidden, outputs. What a face map file keeps.
  [[nodiscard]] const Eigen::MatrixXd& hidden_weights() const { return w1_; }
  [[nodiscard]] const Eigen::VectorXd& hidden_biases() const { return b1_; }
  [[nodiscard]] const Eigen::MatrixXd& output_weights() const { return w2_; }
  [[nodiscard]] const Eigen::VectorXd& output_biases() const { return b2_; }
  // A trained network from those weights. Throws selfsim::Error for sizes that do not fit
  // together or a non-finite number; the network is then left as it was.
  void restore(Eigen::MatrixXd hidden_weights, Eigen::VectorXd hidden_biases, Eigen::MatrixXd output_weights,
               Eigen::VectorXd output_biases);

  [[nodiscard]] bool trained() const { return trained_; }
  [[nodiscard]] Eigen::Index hidden() const { return w1_.rows(); }
  [[nodiscard]] Eigen::Index inputs() const { return w1_.cols(); }
  [[nodiscard]] Eigen::Index outputs() const { return w2_.rows(); }

 private:
  Eigen::MatrixXd w1_, w2_;  // hidden x inputs, outputs x hidden
  Eigen::VectorXd b1_, b2_;
  Eigen::VectorXd in_mean_, in_scale_, out_mean_, out_scale_;
  bool trained_ = false;
};

// The named points of `frame` as (x, y) pairs, translated to the nose tip, rotated so the
// line between the eyes' inner corners is level and scaled by its length: the same face
// gives the same numbers wherever, however big and however tilted it is in the image.
// nullopt when the frame lacks one of `points`, the nose tip or an eye's inner corner, or
// holds a non-finite coordinate.
[[nodiscard]] std::optional<Eigen::VectorXd> normalised_face_points(const mocap::FaceFrame& frame,
                                                                    const std::vector<std::string>& points);

}  // namespace selfsim::mapping
