#include "selfsim/mapping/zone_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "selfsim/config/yaml_reader.hpp"
#include "selfsim/util/error.hpp"
#include "selfsim/util/nearest.hpp"
#include "yaml_file.hpp"

namespace selfsim::mapping {

namespace {

bool contains(const std::vector<std::string>& list, const std::string& name) {
  return std::find(list.begin(), list.end(), name) != list.end();
}

void read_default(YamlReader& r, const YAML::Node& item, const std::string& zone_what, ZoneLayout& layout) {
  const std::string what = "a default of " + zone_what;
  if (!r.check_map(item, what, {"joint", "channel", "gain", "offset"})) return;
  DefaultPair pair;
  const bool joint_ok = !r.missing(item, "joint", what) && r.string(item["joint"], "joint", what, pair.joint);
  const bool channel_ok = !r.missing(item, "channel", what) && r.string(item["channel"], "channel", what, pair.channel);
  const bool gain_ok = !r.missing(item, "gain", what) && r.number(item["gain"], "gain", what, pair.gain);
  if (const YAML::Node offset = YamlReader::field(item, "offset")) r.number(offset, "offset", what, pair.offset);
  if (gain_ok && pair.gain == 0.0) {
    r.problem(item["gain"], "'gain' of " + what + " is 0, which ignores its channel (pi/180 for a degree channel)");
  }
  if (joint_ok && contains(layout.joints, pair.joint)) {
    r.problem(item["joint"], "joint '" + pair.joint + "' has two defaults in " + zone_what);
    return;
  }
  if (channel_ok && contains(layout.channels, pair.channel)) {
    r.problem(item["channel"], "channel '" + pair.channel + "' is the default of two joints in " + zone_what +
                                   " (one channel per joint)");
    return;
  }
  if (!joint_ok || !channel_ok) return;
  layout.joints.push_back(pair.joint);
  layout.channels.push_back(pair.channel);
  layout.defaults.push_back(std::move(pair));
}

ZoneDefinition read_zone(YamlReader& r, const std::string& robot, const YAML::Node& key, const YAML::Node& node,
                         const std::vector<std::string>& taken_joints) {
  ZoneDefinition zone;
  zone.layout.robot = robot;
  zone.layout.zone = key.Scalar();
  const std::string what = "zone '" + zone.layout.zone + "'";
  if (!r.check_map(node, what, {"defaults", "extra_channels", "effector"})) return zone;
  if (const YAML::Node effector = YamlReader::field(node, "effector")) {
    r.string(effector, "effector", what, zone.effector);
  }
  const YAML::Node defaults = YamlReader::field(node, "defaults");
  if (!defaults.IsSequence() || defaults.size() == 0) {
    r.problem(defaults.IsDefined() ? defaults : node,
              what + " needs 'defaults': a list of {joint, channel, gain, offset}, one per joint it drives");
    return zone;
  }
  for (const auto& item : defaults) {
    const std::size_t before = zone.layout.joints.size();
    read_default(r, item, what, zone.layout);
    if (zone.layout.joints.size() > before && contains(taken_joints, zone.layout.joints.back())) {
      r.problem(item["joint"], "joint '" + zone.layout.joints.back() + "' of " + what +
                                   " is already in another zone (a joint belongs to one zone)");
    }
  }
  if (const YAML::Node extra = YamlReader::field(node, "extra_channels")) {
    if (!extra.IsSequence()) {
      r.problem(extra, "'extra_channels' of " + what + " must be a list of suit channels");
    } else {
      for (const auto& item : extra) {
        std::string channel;
        if (!r.string(item, "extra_channels", what, channel)) continue;
        if (contains(zone.layout.channels, channel)) {
          r.problem(item, "channel '" + channel + "' is twice in " + what);
          continue;
        }
        zone.layout.channels.push_back(channel);
      }
    }
  }
  return zone;
}

}  // namespace

std::vector<ZoneDefinition> load_zones(const std::filesystem::path& file) {
  return parse_zones(detail::read_text_file(file, "the zones file"), file.string());
}

std::vector<ZoneDefinition> parse_zones(const std::string& yaml, const std::string& source_name) {
  YamlReader r(source_name);
  const YAML::Node loaded = detail::load_yaml(yaml, r);
  const YAML::Node& root = loaded;
  if (!root.IsMap()) r.stop(root, "a zones file is a mapping with 'robot' and 'zones'");
  r.check_map(root, "a zones file", {"robot", "zones"});
  std::string robot;
  if (!r.missing(root, "robot", "the zones file")) r.string(root["robot"], "robot", "the zones file", robot);
  std::vector<ZoneDefinition> zones;
  const YAML::Node list = YamlReader::field(root, "zones");
  if (!list.IsMap() || list.size() == 0) {
    r.stop(list.IsDefined() ? list : root, "'zones' must be a mapping from zone names to {defaults, effector}");
  }
  std::vector<std::string> joints;
  for (const auto& kv : list) {
    zones.push_back(read_zone(r, robot, kv.first, kv.second, joints));
    joints.insert(joints.end(), zones.back().layout.joints.begin(), zones.back().layout.joints.end());
  }
  r.throw_if_problems();
  for (const auto& z : zones) {
    try {
      z.layout.validate();
    } catch (const Error& e) {
      r.problem(list[z.layout.zone], e.what());
    }
  }
  r.throw_if_problems();
  return zones;
}

const ZoneDefinition& find_zone(const std::vector<ZoneDefinition>& zones, const std::string& zone,
                                const std::string& source_name) {
  std::vector<std::string> names;
  for (const auto& z : zones) {
    if (z.layout.zone == zone) return z;
    names.push_back(z.layout.zone);
  }
  std::string sentence = source_name + " has no zone '" + zone + "'";
  if (auto near = nearest_name(zone, names)) sentence += " (did you mean '" + *near + "'?)";
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw Error(sentence + "; its zones are " + list);
}

}  // namespace selfsim::mapping
