// Component: the unit the scheduler runs. Every plugin type (sensor, percept, mapper,
// matcher, action library, world, actuator...) is a Component made by a factory from
// checked parameters.
//
// Lifecycle: construct (read parameters) -> configure (declare bus channels and the
// services it provides and requires; nothing else, so `selfsim validate` can run it)
// -> start (acquire devices, sockets, threads; required services are there) -> tick,
// tick, ... -> stop. A component on the motor path also implements
// hold_last_safe_pose(), which the scheduler calls when anything on that path fails.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "selfsim/bus/bus.hpp"
#include "selfsim/component/services.hpp"
#include "selfsim/component/stage.hpp"
#include "selfsim/events/event.hpp"
#include "selfsim/params/params.hpp"

namespace selfsim {

// The robot model a config names (its `robot:` block), for components that need it.
struct RobotModelRef {
  std::string model_path;                            // absolute, or empty when the config names none
  std::map<std::string, std::string> package_paths;  // package://NAME/... -> DIR
};

// Everything a factory gets to build one component.
struct ComponentArgs {
  std::string name;        // the instance name from the config
  std::string type;        // the registered type name, e.g. "sensor.virtual_human"
  Params params;           // checked against the type's schema, defaults filled in
  std::string config_dir;  // folder of the config file (Path parameters are already resolved)
  std::uint64_t seed = 0;  // derived from the run's seed and the instance name
  RobotModelRef robot;
};

// What configure() sees: the bus, for declaring channels, and the run's shared services,
// for declaring the services it provides and requires.
class Setup {
 public:
  Setup(Bus& bus, Services& services, std::string component_name, std::string component_type = "")
      : bus_(bus), services_(services), name_(std::move(component_name)), type_(std::move(component_type)) {}

  template <typename T>
  [[nodiscard]] Publisher<T> produce(const std::string& channel) {
    return bus_.produce<T>(name_, channel);
  }
  template <typename T>
  [[nodiscard]] Subscriber<T> consume(const std::string& channel) {
    return bus_.consume<T>(name_, channel, false);
  }
  // A channel this component can do without: validation does not require a producer.
  template <typename T>
  [[nodiscard]] Subscriber<T> consume_optional(const std::string& channel) {
    return bus_.consume<T>(name_, channel, true);
  }

  // Shares `service` as the T named `instance` ("" for the unnamed one), recorded as this
  // component's; refuses a second T of that name.
  template <typename T>
  void provide(std::shared_ptr<T> service, const std::string& instance = "") {
    services_.provide<T>(std::move(service), instance, name_, type_);
  }
  // A service this component needs: once every component is configured, the run checks
  // that one provides it (refusing the config with a sentence naming both otherwise), and
  // the handle's get() gives it from start() on.
  template <typename T>
  [[nodiscard]] Required<T> require(const std::string& instance = "") {
    services_.require<T>(instance, name_, type_, false);
    return Required<T>(&services_, instance, false, name_);
  }
  // A service this component can do without: get() gives nullptr when nobody provides it.
  template <typename T>
  [[nodiscard]] Required<T> require_optional(const std::string& instance = "") {
    services_.require<T>(instance, name_, type_, true);
    return Required<T>(&services_, instance, true, name_);
  }

  [[nodiscard]] const std::string& component_name() const { return name_; }
  [[nodiscard]] const std::string& component_type() const { return type_; }
  // Every shared object, for caches made on first use (services().get<T>()).
  [[nodiscard]] Services& services() { return services_; }

 private:
  Bus& bus_;
  Services& services_;
  std::string name_;
  std::string type_;
};

// What tick() sees: the time and a way to publish events.
class TickContext {
 public:
  // `source` (the component's name) must outlive the context, so a temporary is refused.
  // `stop` (the scheduler's stop flag) receives request_stop(); none: the request is ignored.
  TickContext(double t, double dt, std::uint64_t index, EventSink& events, const std::string& source,
              std::atomic<bool>* stop = nullptr)
      : t_(t), dt_(dt), index_(index), events_(events), source_(source), stop_(stop) {}
  TickContext(double, double, std::uint64_t, EventSink&, std::string&&, std::atomic<bool>* = nullptr) = delete;

  [[nodiscard]] double t() const { return t_; }    // seconds since the run started (its clock)
  [[nodiscard]] double dt() const { return dt_; }  // seconds per tick
  [[nodiscard]] std::uint64_t index() const { return index_; }

  // Publishes an event with this component as its source.
  void emit(const std::string& type, nlohmann::json payload = nlohmann::json::object()) {
    events_.publish(Event{t_, type, source_, std::move(payload)});
  }
  // Ends the run after this tick (a scripted scenario that is over, for example), with a
  // `run_stop_requested` event naming this component and the reason.
  void request_stop(const std::string& reason) {
    emit("run_stop_requested", {{"reason", reason}});
    if (stop_ != nullptr) stop_->store(true, std::memory_order_relaxed);
  }

 private:
  double t_;
  double dt_;
  std::uint64_t index_;
  EventSink& events_;
  const std::string& source_;
  std::atomic<bool>* stop_;
};

class Component {
 public:
  Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;
  virtual ~Component() = default;

  virtual void configure(Setup& /*setup*/) {}
  virtual void start() {}
  virtual void tick(TickContext& tick) = 0;
  virtual void stop() {}
  // Motor-path components: stop moving and hold the last pose the guard approved.
  virtual void hold_last_safe_pose() {}
};

}  // namespace selfsim
