// The Movement Axis Model (thesis 3.2.5): a stretch of end-effector motion summarised, per
// effector, by its mean position, its major axis (the vector between the two samples
// furthest apart) and that axis's length. Two models are as far apart as the distance of
// their means, plus the difference of their axes' lengths, plus the angle between the axes
// times their average length, summed over the effectors: three distances in metres,
// comparable for arm movements. The axes are lines, not arrows (the angle is at most
// pi/2): which of the two furthest samples came first says nothing of an out-and-back
// movement such as a wave, whose furthest pair may be on the way up or on the way down.
#pragma once

#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

#include "selfsim/segmentation/effector_sample.hpp"

namespace selfsim::matching {

using segmentation::EffectorSample;
using segmentation::kEffectorCount;

struct AxisModel {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();  // unit, from the earlier of the pair to the later;
                                                   // zero when the effector did not move
  double length = 0.0;                             // m
};

struct MovementAxisModel {
  std::array<AxisModel, kEffectorCount> effectors;
  std::size_t samples = 0;
};

// The thesis's distance between two effectors' models (m). Between an axis and a zero one
// (an effector that did not move) the angle term is 0: only the means and lengths differ.
[[nodiscard]] double axis_distance(const AxisModel& a, const AxisModel& b) noexcept;
// Summed over the effectors.
[[nodiscard]] double movement_axis_distance(const MovementAxisModel& a, const MovementAxisModel& b) noexcept;

// Builds a chunk's model sample by sample: the mean in O(1), the furthest pair in O(n) per
// sample (each new sample against the ones before), so the ongoing chunk's model is ready
// every tick. A chunk of one sample, or of identical ones, has zero-length axes.
class MovementAxisBuilder {
 public:
  void reset();
  void add(const EffectorSample& sample);
  [[nodiscard]] const MovementAxisModel& model() const noexcept { return model_; }
  [[nodiscard]] std::size_t size() const noexcept { return model_.samples; }

 private:
  MovementAxisModel model_;
  std::array<Eigen::Vector3d, kEffectorCount> sum_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                   Eigen::Vector3d::Zero()};
  std::array<std::vector<Eigen::Vector3d>, kEffectorCount> points_;
  std::array<double, kEffectorCount> best_{};  // squared length of the longest pair so far
};

[[nodiscard]] MovementAxisModel movement_axis_model(std::span<const EffectorSample> samples);

}  // namespace selfsim::matching
