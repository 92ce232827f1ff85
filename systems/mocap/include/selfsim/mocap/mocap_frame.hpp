// One reading of a motion-capture suit: the suit's channel values at one time. Every
// motion-capture source (the virtual human's suit, BVH files, BVH streams) publishes
// this on the bus, so the mapping from the human's body to the robot's works on any of
// them. Channel names are "SEGMENT.CHANNEL", e.g. "right_shoulder.Zrotation"; the
// names are shared between frames of one source (compare them by pointer to see a
// change of skeleton).
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace selfsim::mocap {

struct MocapFrame {
  double t = 0.0;      // the run's clock, seconds
  std::string source;  // the component that produced it
  std::shared_ptr<const std::vector<std::string>> channels;
  std::vector<double> values;  // one per channel: degrees for rotations, metres for positions

  [[nodiscard]] std::optional<std::size_t> index_of(std::string_view channel) const {
    if (!channels) return std::nullopt;
    for (std::size_t i = 0; i < channels->size(); ++i) {
      if ((*channels)[i] == channel) return i;
    }
    return std::nullopt;
  }
  [[nodiscard]] std::optional<double> value(std::string_view channel) const {
    auto i = index_of(channel);
    return i ? std::optional<double>(values[*i]) : std::nullopt;
  }
};

}  // namespace selfsim::mocap
