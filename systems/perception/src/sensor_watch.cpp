#include "selfsim/perception_system/sensor_watch.hpp"

#include <algorithm>

#include "selfsim/util/error.hpp"

namespace selfsim::perception_system {

SensorWatch::SensorWatch(double timeout_s, const std::vector<std::string>& expected) : timeout_(timeout_s) {
  if (!(timeout_s > 0.0)) throw Error("a sensor staleness timeout must be positive");
  for (const auto& s : expected) sensors_[s] = State{};
}

void SensorWatch::note(const std::string& sensor, double t) {
  State& s = sensors_[sensor];
  s.last_seen = std::max(s.last_seen, t);
  if (s.stale) {
    s.stale = false;
    s.recovered = true;
  }
}

std::vector<SensorWatch::Transition> SensorWatch::check(double now) {
  std::vector<Transition> out;
  for (auto& [name, s] : sensors_) {
    if (s.recovered) {
      s.recovered = false;
      out.push_back({name, false, s.last_seen});
    }
    if (!s.stale && now - s.last_seen > timeout_) {
      s.stale = true;
      out.push_back({name, true, s.last_seen});
    }
  }
  return out;
}

bool SensorWatch::is_stale(const std::string& sensor) const {
  auto it = sensors_.find(sensor);
  return it != sensors_.end() && it->second.stale;
}

std::vector<std::string> SensorWatch::stale_sensors() const {
  std::vector<std::string> out;
  for (const auto& [name, s] : sensors_) {
    if (s.stale) out.push_back(name);
  }
  return out;
}

}  // namespace selfsim::perception_system
