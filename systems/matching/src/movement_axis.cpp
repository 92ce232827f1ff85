#include "selfsim/matching/movement_axis.hpp"

#include <algorithm>
#include <cmath>

namespace selfsim::matching {

double axis_distance(const AxisModel& a, const AxisModel& b) noexcept {
  double d = (a.mean - b.mean).norm() + std::abs(a.length - b.length);
  if (a.length > 0.0 && b.length > 0.0) {
    const double angle = std::acos(std::clamp(std::abs(a.axis.dot(b.axis)), 0.0, 1.0));
    d += angle * 0.5 * (a.length + b.length);
  }
  return d;
}

double movement_axis_distance(const MovementAxisModel& a, const MovementAxisModel& b) noexcept {
  double d = 0.0;
  for (std::size_t e = 0; e < kEffectorCount; ++e) d += axis_distance(a.effectors[e], b.effectors[e]);
  return d;
}

void MovementAxisBuilder::reset() {
  model_ = MovementAxisModel{};
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    sum_[e].setZero();
    points_[e].clear();
    best_[e] = 0.0;
  }
}

void MovementAxisBuilder::add(const EffectorSample& sample) {
  ++model_.samples;
  const double n = static_cast<double>(model_.samples);
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    const Eigen::Vector3d& p = sample.points[e];
    sum_[e] += p;
    AxisModel& m = model_.effectors[e];
    m.mean = sum_[e] / n;
    auto& seen = points_[e];
    std::size_t far = seen.size();
    double best = best_[e];
    for (std::size_t i = 0; i < seen.size(); ++i) {
      const double d = (p - seen[i]).squaredNorm();
      if (d > best) {
        best = d;
        far = i;
      }
    }
    if (far != seen.size()) {
      best_[e] = best;
      m.length = std::sqrt(best);
      m.axis = (p - seen[far]) / m.length;  // from the earlier sample to this later one
    }
    seen.push_back(p);
  }
}

MovementAxisModel movement_axis_model(std::span<const EffectorSample> samples) {
  MovementAxisBuilder builder;
  for (const auto& s : samples) builder.add(s);
  return builder.model();
}

}  // namespace selfsim::matching
