// Test support: one plugin component ticked by hand, outside a Runtime (the approach of
// tests/sensors/bvh): its plugin loaded into a registry of its own, the component made
// from its parameters' defaults and the test's values, configured on a bus of its own,
// and ticked one tick at a time with the events it publishes kept in memory.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "selfsim/events/event_log.hpp"
#include "selfsim/plugin/loader.hpp"
#include "selfsim/registry/registry.hpp"

namespace selfsim::test_support {

class ComponentRig {
 public:
  // `plugin_file`: the plugin's .so; `params`: JSON values by parameter name (strings,
  // booleans, integers, numbers and lists of strings become those parameter types, anything else stays JSON).
  // `robot`: the config's `robot:` block, for components that load the robot's model.
  // `before_configure`: provides the services the component requires, as other components
  // of a run would.
  ComponentRig(const std::string& plugin_file, const std::string& type, const nlohmann::json& params,
               std::string name = "rig", RobotModelRef robot = {},
               const std::function<void(Services&)>& before_configure = {})
      : name_(std::move(name)) {
    PluginLoader(registry_).load(plugin_file);
    log_.keep_in_memory();
    const auto registered = registry_.find(type);
    if (!registered) throw Error(plugin_file + " registers no type '" + type + "'");
    ComponentArgs args;
    args.name = name_;
    args.type = type;
    args.robot = std::move(robot);
    for (const auto& spec : registered->info.params) {
      if (spec.default_value) args.params.set(spec.name, *spec.default_value);
    }
    for (const auto& [key, value] : params.items()) {
      if (value.is_string()) {
        args.params.set(key, value.get<std::string>());
      } else if (value.is_boolean()) {
        args.params.set(key, value.get<bool>());
      } else if (value.is_number_integer()) {
        args.params.set(key, value.get<std::int64_t>());
      } else if (value.is_number()) {
        args.params.set(key, value.get<double>());
      } else if (value.is_array() &&
                 std::all_of(value.begin(), value.end(), [](const auto& v) { return v.is_string(); })) {
        args.params.set(key, value.get<std::vector<std::string>>());
      } else {
        args.params.set(key, value);
      }
    }
    component_ = registry_.create(args);
    if (before_configure) before_configure(services_);
    Setup setup(bus_, services_, name_, type);
    component_->configure(setup);
  }
  ComponentRig(const ComponentRig&) = delete;
  ComponentRig& operator=(const ComponentRig&) = delete;
  ~ComponentRig() {
    if (started_) component_->stop();
  }

  // A consumer of one of the component's channels, as another component would hold it.
  template <typename T>
  [[nodiscard]] Subscriber<T> consume(const std::string& channel) {
    return bus_.consume<T>("test", channel);
  }

  // A producer on one of the channels the component consumes, as another component would hold it.
  template <typename T>
  [[nodiscard]] Publisher<T> produce(const std::string& channel) {
    return bus_.produce<T>("test", channel);
  }

  void start() {
    component_->start();
    started_ = true;
  }
  void stop() {
    if (started_) component_->stop();
    started_ = false;
  }
  // Tick `index` at t = index * dt, as the scheduler runs it.
  void tick(std::uint64_t index, double dt) {
    tick(index, dt, [] {});
  }
  // The same, with `inputs` posting this tick's values on the component's input channels
  // first (after the bus cleared the last tick's events).
  template <typename Inputs>
  void tick(std::uint64_t index, double dt, Inputs&& inputs) {
    bus_.begin_tick(index);
    inputs();
    TickContext context(static_cast<double>(index) * dt, dt, index, log_, name_);
    component_->tick(context);
  }
  [[nodiscard]] std::vector<Event> events() const { return log_.events(); }
  [[nodiscard]] Component& component() { return *component_; }
  [[nodiscard]] Services& services() { return services_; }

 private:
  // First, so it goes last: the component, its channels' values and events hold its code.
  Registry registry_;
  Bus bus_;
  Services services_;
  EventLog log_;
  std::string name_;
  std::shared_ptr<Component> component_;
  bool started_ = false;
};

}  // namespace selfsim::test_support
