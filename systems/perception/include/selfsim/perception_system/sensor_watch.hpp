// SensorWatch: notices a sensor that stops delivering. note() each datum's sensor and
// time; check(now) reports each sensor that has been silent for longer than the timeout
// (once, until it delivers again) and each stale sensor that came back.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace selfsim::perception_system {

class SensorWatch {
 public:
  struct Transition {
    std::string sensor;
    bool stale = false;      // true: went stale; false: delivered again
    double last_seen = 0.0;  // time of its last datum
  };

  // `timeout_s` > 0. Sensors in `expected` are watched from time 0 even before their first datum.
  explicit SensorWatch(double timeout_s, const std::vector<std::string>& expected = {});

  void note(const std::string& sensor, double t);
  // The transitions since the last check, sorted by sensor name.
  [[nodiscard]] std::vector<Transition> check(double now);
  [[nodiscard]] bool is_stale(const std::string& sensor) const;
  [[nodiscard]] std::vector<std::string> stale_sensors() const;  // sorted
  [[nodiscard]] double timeout() const noexcept { return timeout_; }

 private:
  struct State {
    double last_seen = 0.0;
    bool stale = false;
    bool recovered = false;  // delivered since it went stale; reported at the next check
  };
  double timeout_;
  std::map<std::string, State> sensors_;
};

}  // namespace selfsim::perception_system
