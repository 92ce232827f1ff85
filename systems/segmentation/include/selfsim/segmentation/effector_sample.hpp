// EffectorSample: one instant of the end effectors that segmentation and matching read (the
// person's hands and head in the robot's base frame, or the robot's own), in metres.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>

namespace selfsim::segmentation {

enum class Effector : std::size_t { RightHand = 0, LeftHand = 1, Head = 2 };
inline constexpr std::size_t kEffectorCount = 3;
[[nodiscard]] constexpr const char* to_string(Effector e) noexcept {
  switch (e) {
    case Effector::RightHand:
      return "right_hand";
    case Effector::LeftHand:
      return "left_hand";
    case Effector::Head:
      return "head";
  }
  return "?";
}

struct EffectorSample {
  double time = 0.0;  // s
  std::array<Eigen::Vector3d, kEffectorCount> points{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                     Eigen::Vector3d::Zero()};

  [[nodiscard]] const Eigen::Vector3d& operator[](Effector e) const { return points[static_cast<std::size_t>(e)]; }
  [[nodiscard]] Eigen::Vector3d& operator[](Effector e) { return points[static_cast<std::size_t>(e)]; }
};

}  // namespace selfsim::segmentation
