#include "selfsim/mapping/zone_layout.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "selfsim/util/error.hpp"

namespace selfsim::mapping {

namespace {

void check_names(const std::string& zone, const std::vector<std::string>& names, const std::string& what) {
  if (names.empty()) throw Error("zone '" + zone + "' has no " + what + "s");
  std::set<std::string> seen;
  for (const auto& name : names) {
    if (name.empty()) throw Error("zone '" + zone + "' has a " + what + " with an empty name");
    if (!seen.insert(name).second) throw Error("zone '" + zone + "' names " + what + " '" + name + "' twice");
  }
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace

void ZoneLayout::validate() const {
  if (zone.empty()) throw Error("a body-map zone of robot '" + robot + "' has no name");
  if (robot.empty()) throw Error("zone '" + zone + "' names no robot");
  check_names(zone, channels, "channel");
  check_names(zone, joints, "joint");
  for (const auto& pair : defaults) {
    if (!contains(joints, pair.joint)) {
      throw Error("zone '" + zone + "' has a default for joint '" + pair.joint + "', which is not one of its joints");
    }
    if (!contains(channels, pair.channel)) {
      throw Error("the default of joint '" + pair.joint + "' in zone '" + zone + "' reads channel '" + pair.channel +
                  "', which is not one of the zone's channels");
    }
    if (!std::isfinite(pair.gain) || pair.gain == 0.0 || !std::isfinite(pair.offset)) {
      throw Error("the default of joint '" + pair.joint + "' in zone '" + zone +
                  "' needs a finite, non-zero gain and a finite offset");
    }
  }
  for (const auto& joint : joints) {
    const auto count = std::count_if(defaults.begin(), defaults.end(), [&](const auto& p) { return p.joint == joint; });
    if (count == 0) throw Error("joint '" + joint + "' of zone '" + zone + "' has no default channel");
    if (count > 1)
      throw Error("joint '" + joint + "' of zone '" + zone + "' has " + std::to_string(count) + " defaults");
  }
}

DefaultMapping::DefaultMapping(const ZoneLayout& layout) {
  for (const auto& joint : layout.joints) {
    const auto pair = std::find_if(layout.defaults.begin(), layout.defaults.end(),
                                   [&](const DefaultPair& p) { return p.joint == joint; });
    if (pair == layout.defaults.end())
      throw Error("joint '" + joint + "' of zone '" + layout.zone + "' has no default");
    const auto channel = std::find(layout.channels.begin(), layout.channels.end(), pair->channel);
    if (channel == layout.channels.end()) {
      throw Error("the default of joint '" + joint + "' reads a channel zone '" + layout.zone + "' does not have");
    }
    terms_.push_back({channel - layout.channels.begin(), pair->gain, pair->offset});
  }
}

void DefaultMapping::apply(const Eigen::Ref<const Eigen::VectorXd>& reading, Eigen::Ref<Eigen::VectorXd> joints) const {
  for (std::size_t j = 0; j < terms_.size(); ++j) {
    const Term& t = terms_[j];
    joints[static_cast<Eigen::Index>(j)] = t.gain * (reading[t.channel] - t.offset);
  }
}

}  // namespace selfsim::mapping
