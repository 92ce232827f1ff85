// How a BVH skeleton's channels become a suit's channels: a joint-name map from the
// file's joints to the suit's segments, and a length unit. Joints the map leaves out are
// dropped; a map naming a joint the file does not have is an error naming it (and the
// nearest joint the file has). Positions are converted to metres.
#pragma once

#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "selfsim/mocap/bvh.hpp"
#include "selfsim/mocap/mocap_frame.hpp"

namespace selfsim::mocap {

class SuitMapping {
 public:
  // `joint_map` empty: every joint keeps its own name. Throws selfsim::Error.
  SuitMapping(const BvhClip& clip, const std::map<std::string, std::string>& joint_map, double metres_per_unit);

  [[nodiscard]] const std::shared_ptr<const std::vector<std::string>>& channels() const { return channels_; }
  // The suit's values for one BVH frame (all of the file's channels, in file order).
  void apply(std::span<const double> bvh_values, std::vector<double>& suit_values) const;

 private:
  struct Pick {
    std::size_t bvh_index;
    double scale;  // metres per unit for positions, 1 for rotations
  };
  std::shared_ptr<const std::vector<std::string>> channels_;
  std::vector<Pick> picks_;
};

}  // namespace selfsim::mocap
