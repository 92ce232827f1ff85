// A selfsim run's configuration, read from YAML: the plugins to load, the components
// with their parameters, the scheduler and the robot model. Every error names the file,
// line and column; for an unknown name, the nearest known one. docs/config.md documents
// the format.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "selfsim/component/component.hpp"
#include "selfsim/registry/registry.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim {

enum class ClockKind { Sim, Real };

// A parameter as written in the config, before it is checked against the schema.
struct RawParam {
  std::string key;
  nlohmann::json value;     // scalars: int, double, bool or string as YAML would read them
  std::string scalar_text;  // the scalar's text as written (for string parameters)
  bool is_scalar = false;
  bool is_quoted = false;  // a quoted scalar is always a string
  SourceLocation key_at;
  SourceLocation value_at;
};

struct ComponentConfig {
  std::string name;
  std::string type;
  std::optional<Stage> stage;  // overrides the type's stage
  bool await_plugin = false;   // the type may arrive later through hot-add
  std::vector<RawParam> params;
  SourceLocation where;
  SourceLocation type_at;
};

struct SchedulerConfig {
  double rate_hz = 100.0;
  ClockKind clock = ClockKind::Sim;
  double duration_s = 0.0;  // 0: until stopped (SIGINT/SIGTERM or the control interface)
};

struct PluginsConfig {
  std::vector<std::string> search_paths;  // absolute
  struct Load {
    std::string name;  // plugin name or file path
    SourceLocation where;
  };
  std::vector<Load> load;
  std::string watch;  // a folder whose new plugins are hot-added; empty: none
  double watch_interval_s = 0.25;
};

// Something the run does by itself at a time of its run: hot-loads plugins (which also
// builds the await_plugin components they provide) and hot-adds components, as the
// control interface would. With the simulated clock the entry joins at exactly the tick
// of `at_s` (the scheduler waits for it there, so a run stays deterministic); with the
// real clock the ticks never wait: it joins at the first tick boundary after it is ready.
struct TimelineEntry {
  double at_s = 0.0;
  std::vector<PluginsConfig::Load> load;
  std::vector<ComponentConfig> add;
  SourceLocation where;
};

struct Config {
  std::string path;  // the file it came from
  std::string dir;   // its folder; relative paths in it resolve against this
  std::uint64_t seed = 1;
  std::string description;
  PluginsConfig plugins;
  SchedulerConfig scheduler;
  RobotModelRef robot;
  std::vector<ComponentConfig> components;
  std::vector<TimelineEntry> timeline;  // ascending at_s
};

// Several problems found at once; what() lists them one per line.
class ValidationError : public Error {
 public:
  explicit ValidationError(std::vector<std::string> problems);
  [[nodiscard]] const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

// Reads and structurally checks a config file. Throws InputError (not YAML, bad
// structure) or ValidationError (several problems).
[[nodiscard]] Config load_config(const std::string& path);
// The same from text; `path` names it in errors and sets the folder for relative paths.
[[nodiscard]] Config parse_config(const std::string& text, const std::string& path);

// One component entry (a YAML flow map, as the control interface's `add` takes it).
[[nodiscard]] ComponentConfig parse_component(const std::string& text, const std::string& origin);

// Sets a parameter of `component` as if its config had written `value` there (replacing
// any it had), for commands and benchmarks that run a config with changes; it is checked
// like any other when the run starts.
void override_param(ComponentConfig& component, const std::string& key, nlohmann::json value);

// Checks a component's parameters against its type's schema and fills in defaults. Each
// problem is a sentence starting with file:line:column; none means `params` is complete.
[[nodiscard]] std::vector<std::string> check_params(const TypeInfo& type, const ComponentConfig& component,
                                                    const std::string& config_dir, Params& params);

}  // namespace selfsim
