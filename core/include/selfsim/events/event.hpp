// One entry of the event log: what happened (`type`), when (`t`, seconds of the run's
// clock), who said so (`source`, a component name or "scheduler"/"runtime"), and a
// JSON payload. docs/events.md lists the core's event types.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace selfsim {

struct Event {
  double t = 0.0;
  std::string type;
  std::string source;
  nlohmann::json payload = nlohmann::json::object();

  // {"t":...,"type":...,"source":...,"payload":{...}} on one line; the payload's keys sorted.
  [[nodiscard]] std::string to_json_line() const;
};

// Where components and the core publish events.
class EventSink {
 public:
  virtual ~EventSink() = default;
  virtual void publish(Event event) = 0;
};

}  // namespace selfsim
