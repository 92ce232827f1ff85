// A robot's body-map zones, as written in a zones file (configs/robots/leo/body_zones.yaml):
// for each zone the robot babbles (an arm, the torso), the joints it drives, the suit
// channel its default one-to-one mapping reads for each joint with the gain and offset
// of that guess, and the link whose position measures a map's error (the hand). What the
// robot knows of the suit before it learns anything.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "selfsim/mapping/zone_layout.hpp"

namespace selfsim::mapping {

struct ZoneDefinition {
  ZoneLayout layout;     // robot, zone, channels (the defaults' in order, then any extra), joints, defaults
  std::string effector;  // the robot link whose position a map's error is measured at ("": none)
};

// Reads a zones file; every problem at its file:line:column (selfsim::InputError): unknown
// keys, a missing or repeated joint or channel, a gain of 0 or not a number, an empty zone.
[[nodiscard]] std::vector<ZoneDefinition> load_zones(const std::filesystem::path& file);
[[nodiscard]] std::vector<ZoneDefinition> parse_zones(const std::string& yaml, const std::string& source_name);

// The zone named `zone`; throws selfsim::Error listing the zones there are.
[[nodiscard]] const ZoneDefinition& find_zone(const std::vector<ZoneDefinition>& zones, const std::string& zone,
                                              const std::string& source_name);

}  // namespace selfsim::mapping
