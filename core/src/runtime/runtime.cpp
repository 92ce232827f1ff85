#include "selfsim/runtime/runtime.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "selfsim/log.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim {

namespace fs = std::filesystem;

Runtime::Runtime(Config config, EventLog& events, RuntimeOptions options)
    : config_(std::move(config)), events_(events), options_(std::move(options)) {
  if (options_.seed) config_.seed = *options_.seed;
  if (options_.duration_s) config_.scheduler.duration_s = *options_.duration_s;
  if (options_.clock) config_.scheduler.clock = *options_.clock;
  search_path_ = options_.extra_plugin_paths;
  for (const auto& dir : config_.plugins.search_paths) search_path_.push_back(dir);
  for (const auto& dir : PluginLoader::default_search_path()) search_path_.push_back(dir);
  scheduler_ = std::make_unique<Scheduler>(config_.scheduler, bus_, events_);
}

Runtime::~Runtime() {
  watching_.store(false);
  if (watcher_.joinable()) watcher_.join();
  run_over_.store(true);
  if (timeline_.joinable()) timeline_.join();
  // Components go before the services and channels they use, and those before the
  // registry entries (and libraries) that made them.
  scheduler_.reset();
  services_.clear();
}

std::uint64_t Runtime::component_seed(std::uint64_t run_seed, const std::string& name) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char ch : name) h = (h ^ ch) * 1099511628211ull;
  std::uint64_t z = run_seed + 0x9e3779b97f4a7c15ull + h;  // splitmix64
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

void Runtime::emit(const std::string& type, nlohmann::json payload) {
  events_.publish(Event{scheduler_->now(), type, "runtime", std::move(payload)});
}

void Runtime::emit_plugin_loaded(const PluginInfo& info) {
  emit("plugin_loaded", {{"plugin", info.name},
                         {"version", info.version},
                         {"file", fs::path(info.path).filename().string()},
                         {"types", info.types}});
}

std::optional<ScheduledComponent> Runtime::build(const ComponentConfig& component, std::vector<std::string>& problems,
                                                 bool joins_running) {
  auto type = registry_.find(component.type);
  if (!type) {
    std::string sentence =
        component.type_at.str() + ": component '" + component.name + "' has unknown type '" + component.type + "'";
    if (auto near = nearest_name(component.type, registry_.type_names())) {
      sentence += " (did you mean '" + *near + "'?)";
    } else {
      sentence += "; `selfsim plugins` lists the known types";
    }
    problems.push_back(sentence);
    return std::nullopt;
  }
  ComponentArgs args;
  args.name = component.name;
  args.type = component.type;
  args.config_dir = config_.dir;
  args.seed = component_seed(config_.seed, component.name);
  args.robot = config_.robot;
  auto param_problems = check_params(type->info, component, config_.dir, args.params);
  if (!param_problems.empty()) {
    problems.insert(problems.end(), param_problems.begin(), param_problems.end());
    return std::nullopt;
  }
  ScheduledComponent scheduled;
  scheduled.name = component.name;
  scheduled.type = component.type;
  scheduled.stage = component.stage ? *component.stage : type->info.effective_stage();
  try {
    scheduled.component = registry_.create(args);
    Setup setup(bus_, services_, component.name, component.type);
    scheduled.component->configure(setup);
  } catch (const std::exception& e) {
    problems.push_back(component.where.str() + ": " + e.what());
    // Nothing of a component that will not run stays behind: the channels and services it
    // declared before it threw would refuse a fixed one ("already produces").
    scheduled.component.reset();
    bus_.forget(component.name);
    services_.forget(component.name);
    return std::nullopt;
  }
  // A component joining a running system finds every service it will get already there;
  // one that requires a missing service is rejected now, not left waiting for it.
  if (joins_running) {
    const auto unmet = services_.requirement_errors(component.name);
    if (!unmet.empty()) {
      for (const auto& sentence : unmet) problems.push_back(component.where.str() + ": " + sentence);
      scheduled.component.reset();
      bus_.forget(component.name);
      services_.forget(component.name);
      return std::nullopt;
    }
  }
  return scheduled;
}

void Runtime::prepare() {
  if (prepared_) return;
  std::vector<std::string> problems;
  for (const auto& load : config_.plugins.load) {
    try {
      const std::string path = PluginLoader::resolve(load.name, search_path_);
      PluginLoader loader(registry_);
      emit_plugin_loaded(loader.load(path));
    } catch (const std::exception& e) {
      problems.push_back(load.where.str() + ": " + e.what());
    }
  }
  for (const auto& component : config_.components) {
    if (component.await_plugin && !registry_.find(component.type)) {
      awaiting_.push_back(component);
      continue;
    }
    if (auto built = build(component, problems, false)) scheduler_->add(std::move(*built));
  }
  // Wiring and services are checked once every component is built: a component that
  // failed to build would otherwise show up again as a missing producer or provider.
  if (problems.empty()) {
    for (const auto& sentence : bus_.wiring_errors()) problems.push_back(config_.path + ": " + sentence);
    for (const auto& component : config_.components) {
      for (const auto& sentence : services_.requirement_errors(component.name)) {
        problems.push_back(component.where.str() + ": " + sentence);
      }
    }
  }
  // A timeline's plugins must be there now; their types and the components' parameters
  // can only be checked when they are loaded.
  for (const auto& entry : config_.timeline) {
    for (const auto& load : entry.load) {
      try {
        (void)PluginLoader::resolve(load.name, search_path_);
      } catch (const std::exception& e) {
        problems.push_back(load.where.str() + ": the timeline's plugin: " + e.what());
      }
    }
  }
  if (!problems.empty()) throw ValidationError(std::move(problems));
  prepared_ = true;
}

std::uint64_t Runtime::tick_of(double at_s) const {
  return static_cast<std::uint64_t>(std::ceil(at_s * config_.scheduler.rate_hz - 1e-9));
}

void Runtime::play_timeline() {
  for (const auto& entry : config_.timeline) {
    const std::uint64_t tick = tick_of(entry.at_s);
    while (!run_over_.load() && scheduler_->ticks() < tick) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    if (run_over_.load()) break;
    nlohmann::json loaded = nlohmann::json::array(), added = nlohmann::json::array();
    for (const auto& load : entry.load) {
      try {
        loaded.push_back(hot_load(PluginLoader::resolve(load.name, search_path_)).name);
      } catch (const std::exception& e) {
        log().error("{}: the timeline could not load a plugin: {}", load.where.str(), e.what());
        emit("plugin_rejected", {{"file", load.name}, {"error", e.what()}});
      }
    }
    for (const auto& component : entry.add) {
      try {
        hot_add(component);
        added.push_back(component.name);
      } catch (const std::exception& e) {
        log().error("{}: the timeline could not add component '{}': {}", component.where.str(), component.name,
                    e.what());
      }
    }
    emit("timeline_entry", {{"at_s", entry.at_s}, {"loaded", loaded}, {"added", added}});
    scheduler_->release(tick);
  }
  scheduler_->release_all();
}

std::uint64_t Runtime::run() {
  prepare();
  if (!config_.plugins.watch.empty() && !watching_)
    watch_folder(config_.plugins.watch, config_.plugins.watch_interval_s);
  const char* clock = config_.scheduler.clock == ClockKind::Real ? "real" : "sim";
  emit("run_started", {{"config", fs::path(config_.path).filename().string()},
                       {"seed", config_.seed},
                       {"rate_hz", config_.scheduler.rate_hz},
                       {"clock", clock},
                       {"duration_s", config_.scheduler.duration_s},
                       {"components", scheduler_->components().size()}});
  if (!config_.timeline.empty()) {
    for (const auto& entry : config_.timeline) scheduler_->hold_before(tick_of(entry.at_s));
    timeline_ = std::thread([this] { play_timeline(); });
  }
  const std::uint64_t ticks = scheduler_->run();
  run_over_.store(true);
  scheduler_->release_all();
  if (timeline_.joinable()) timeline_.join();
  emit("run_finished", {{"ticks", ticks}, {"reason", scheduler_->stop_requested() ? "stopped" : "duration"}});
  events_.flush();
  return ticks;
}

PluginInfo Runtime::hot_load(const std::string& path) {
  std::lock_guard lock(hot_mutex_);
  PluginLoader loader(registry_);
  PluginInfo info = loader.load(PluginLoader::resolve(path, search_path_));
  emit_plugin_loaded(info);
  std::vector<ComponentConfig> still_waiting;
  for (const auto& component : awaiting_) {
    if (!registry_.find(component.type)) {
      still_waiting.push_back(component);
      continue;
    }
    std::vector<std::string> problems;
    if (auto built = build(component, problems, true)) {
      scheduler_->hand_over(std::move(*built));
    } else {
      for (const auto& p : problems) {
        log().error("{}", p);
        emit("component_rejected", {{"component", component.name}, {"error", p}});
      }
    }
  }
  awaiting_.swap(still_waiting);
  return info;
}

void Runtime::hot_add(const ComponentConfig& component) {
  std::lock_guard lock(hot_mutex_);
  for (const auto& c : config_.components) {
    if (c.name == component.name) throw Error("a component named '" + component.name + "' already exists");
  }
  std::vector<std::string> problems;
  auto built = build(component, problems, true);
  if (!built) {
    for (const auto& p : problems) emit("component_rejected", {{"component", component.name}, {"error", p}});
    throw ValidationError(std::move(problems));
  }
  for (const auto& sentence : bus_.wiring_errors()) log().warn("after adding '{}': {}", component.name, sentence);
  config_.components.push_back(component);
  scheduler_->hand_over(std::move(*built));
}

void Runtime::watch_folder(const std::string& folder, double interval_s) {
  if (watching_.exchange(true)) return;
  watcher_ = std::thread([this, folder, interval_s] { watch_loop(folder, interval_s); });
}

void Runtime::watch_loop(std::string folder, double interval_s) {
  // A file is loaded once its size has stayed the same for one interval (copy finished).
  std::set<std::string> seen;
  std::map<std::string, std::uintmax_t> pending;
  for (const auto& path : PluginLoader::discover({folder})) seen.insert(path);
  for (const auto& path : seen) {
    try {
      hot_load(path);
    } catch (const std::exception& e) {
      log().error("watched folder: {}", e.what());
      emit("plugin_rejected", {{"file", fs::path(path).filename().string()}, {"error", e.what()}});
    }
  }
  const auto step = std::chrono::duration<double>(interval_s);
  auto last_scan = std::chrono::steady_clock::now();
  while (watching_.load()) {
    // Short sleeps so that the destructor's join never waits a whole interval.
    std::this_thread::sleep_for(std::min(step, std::chrono::duration<double>(0.05)));
    if (std::chrono::steady_clock::now() - last_scan < step) continue;
    last_scan = std::chrono::steady_clock::now();
    for (const auto& path : PluginLoader::discover({folder})) {
      if (seen.count(path)) continue;
      std::error_code ec;
      const auto size = fs::file_size(path, ec);
      if (ec) continue;
      auto it = pending.find(path);
      if (it == pending.end() || it->second != size) {
        pending[path] = size;
        continue;
      }
      pending.erase(it);
      seen.insert(path);
      try {
        hot_load(path);
      } catch (const std::exception& e) {
        log().error("watched folder: {}", e.what());
        emit("plugin_rejected", {{"file", fs::path(path).filename().string()}, {"error", e.what()}});
      }
    }
  }
}

}  // namespace selfsim
