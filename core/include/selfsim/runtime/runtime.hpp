// Runtime: turns a Config into a running system. It loads the plugins, builds and
// configures every component, checks the bus wiring and that every required service
// has a provider (all of this is `selfsim validate`), then runs the scheduler. While running it accepts new plugins and
// components from other threads (the control interface, the watched folder): they are
// loaded and configured off the tick thread and join at a tick boundary. The config's
// timeline does the same by itself at the run times it names.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "selfsim/bus/bus.hpp"
#include "selfsim/config/config.hpp"
#include "selfsim/events/event_log.hpp"
#include "selfsim/plugin/loader.hpp"
#include "selfsim/registry/registry.hpp"
#include "selfsim/scheduler/scheduler.hpp"

namespace selfsim {

struct RuntimeOptions {
  std::vector<std::string> extra_plugin_paths;  // searched before the config's
  std::optional<std::uint64_t> seed;            // overrides the config's
  std::optional<double> duration_s;
  std::optional<ClockKind> clock;
};

class Runtime {
 public:
  Runtime(Config config, EventLog& events, RuntimeOptions options = {});
  Runtime(const Runtime&) = delete;
  Runtime& operator=(const Runtime&) = delete;
  ~Runtime();

  // Loads plugins, builds and configures components, checks wiring. Throws
  // ValidationError listing every problem found. Starts nothing.
  void prepare();
  // prepare() if not done, then runs until the duration ends or stop is requested.
  std::uint64_t run();
  void request_stop() { scheduler_->request_stop(); }

  // Thread-safe, blocking, never on the tick thread: loads a plugin, then builds the
  // config's await_plugin components it provides. Returns what it registered; throws
  // selfsim::Error with the loader's sentence (the running system is unchanged).
  PluginInfo hot_load(const std::string& path);
  // Thread-safe: builds and configures a component, which joins at the next tick boundary.
  // Throws ValidationError (and emits component_rejected) if it cannot be built or
  // requires a service that no component provides.
  void hot_add(const ComponentConfig& component);
  // Starts a thread that hot-loads each new plugin file appearing in `folder`.
  void watch_folder(const std::string& folder, double interval_s);

  [[nodiscard]] const Config& config() const { return config_; }
  [[nodiscard]] Registry& registry() { return registry_; }
  [[nodiscard]] Bus& bus() { return bus_; }
  [[nodiscard]] Services& services() { return services_; }
  [[nodiscard]] Scheduler& scheduler() { return *scheduler_; }
  [[nodiscard]] EventLog& events() { return events_; }
  [[nodiscard]] const std::vector<std::string>& search_path() const { return search_path_; }

  // A component's seed: the run's seed mixed with its name (stable across runs).
  [[nodiscard]] static std::uint64_t component_seed(std::uint64_t run_seed, const std::string& name);

 private:
  // Builds and configures one component; appends problems instead of throwing. One that
  // `joins_running` must also find every service it requires (else it is refused).
  std::optional<ScheduledComponent> build(const ComponentConfig& component, std::vector<std::string>& problems,
                                          bool joins_running);
  void emit(const std::string& type, nlohmann::json payload);
  void emit_plugin_loaded(const PluginInfo& info);
  void watch_loop(std::string folder, double interval_s);
  // The timeline's thread: each entry waits for its tick, is loaded and added, and releases
  // the scheduler's hold on that tick.
  void play_timeline();
  [[nodiscard]] std::uint64_t tick_of(double at_s) const;

  Config config_;
  EventLog& events_;
  RuntimeOptions options_;
  // Declaration order is destruction order reversed: the libraries (in the registry) go
  // last, after the channels and services whose code they hold.
  Registry registry_;
  Bus bus_;
  Services services_;
  std::unique_ptr<Scheduler> scheduler_;
  std::vector<std::string> search_path_;
  bool prepared_ = false;

  std::mutex hot_mutex_;  // one hot-load or hot-add at a time
  std::vector<ComponentConfig> awaiting_;

  std::atomic<bool> watching_{false};
  std::thread watcher_;
  std::atomic<bool> run_over_{false};
  std::thread timeline_;
};

}  // namespace selfsim
