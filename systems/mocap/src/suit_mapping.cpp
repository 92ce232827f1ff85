#include "selfsim/mocap/suit_mapping.hpp"

#include "selfsim/util/nearest.hpp"

namespace selfsim::mocap {

SuitMapping::SuitMapping(const BvhClip& clip, const std::map<std::string, std::string>& joint_map,
                         double metres_per_unit) {
  std::vector<std::string> names;
  for (const auto& j : clip.joints()) names.push_back(j.name);
  for (const auto& [file_joint, suit_segment] : joint_map) {
    if (!clip.find_joint(file_joint)) {
      std::string sentence =
          "the joint map names joint '" + file_joint + "', which " + clip.source() + " does not have";
      if (auto near = nearest_name(file_joint, names)) sentence += " (did you mean '" + *near + "'?)";
      throw Error(sentence);
    }
    if (suit_segment.empty()) throw Error("the joint map gives joint '" + file_joint + "' an empty suit segment name");
  }
  auto channels = std::make_shared<std::vector<std::string>>();
  for (const auto& joint : clip.joints()) {
    std::string segment = joint.name;
    if (!joint_map.empty()) {
      auto it = joint_map.find(joint.name);
      if (it == joint_map.end()) continue;
      segment = it->second;
    }
    for (std::size_t k = 0; k < joint.channels.size(); ++k) {
      channels->push_back(segment + "." + to_string(joint.channels[k]));
      picks_.push_back({joint.first_channel + k, is_rotation(joint.channels[k]) ? 1.0 : metres_per_unit});
    }
  }
  channels_ = std::move(channels);
}

void SuitMapping::apply(std::span<const double> bvh_values, std::vector<double>& suit_values) const {
  suit_values.resize(picks_.size());
  for (std::size_t i = 0; i < picks_.size(); ++i) suit_values[i] = bvh_values[picks_[i].bvh_index] * picks_[i].scale;
}

}  // namespace selfsim::mocap
