#include "selfsim/config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "selfsim/config/yaml_reader.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim {

namespace fs = std::filesystem;

ValidationError::ValidationError(std::vector<std::string> problems)
    : Error([&] {
        std::string text;
        for (const auto& p : problems) text += (text.empty() ? "" : "\n") + p;
        return text;
      }()),
      problems_(std::move(problems)) {}

namespace {

std::string resolve_path(const std::string& dir, const std::string& p) {
  if (p.empty()) return p;
  fs::path path(p);
  if (path.is_absolute()) return path.lexically_normal().string();
  return (fs::path(dir) / path).lexically_normal().string();
}

bool is_quoted(const YAML::Node& node) { return node.Tag() == "!"; }

// A scalar as YAML 1.2's core schema reads it: null, bool, int, float or string.
nlohmann::json scalar_to_json(const YAML::Node& node) {
  const std::string& s = node.Scalar();
  if (is_quoted(node)) return s;
  if (s == "~" || s == "null" || s == "Null" || s == "NULL") return nullptr;
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  if (!s.empty()) {
    char* end = nullptr;
    errno = 0;
    long long i = std::strtoll(s.c_str(), &end, 10);
    if (end && *end == '\0' && errno == 0) return static_cast<std::int64_t>(i);
    errno = 0;
    double d = std::strtod(s.c_str(), &end);
    if (end && *end == '\0' && errno == 0) return d;
    if (s == ".inf" || s == "+.inf") return std::numeric_limits<double>::infinity();
    if (s == "-.inf") return -std::numeric_limits<double>::infinity();
    if (s == ".nan" || s == ".NaN") return std::numeric_limits<double>::quiet_NaN();
  }
  return s;
}

nlohmann::json to_json(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return nullptr;
    case YAML::NodeType::Scalar:
      return scalar_to_json(node);
    case YAML::NodeType::Sequence: {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& item : node) out.push_back(to_json(item));
      return out;
    }
    case YAML::NodeType::Map: {
      nlohmann::json out = nlohmann::json::object();
      for (const auto& kv : node) out[kv.first.Scalar()] = to_json(kv.second);
      return out;
    }
  }
  return nullptr;
}

// Walks one YAML mapping of the config, refusing keys it does not know (naming the
// nearest one); its problems go to the config's YamlReader.
class MapReader {
 public:
  MapReader(YamlReader& reader, const YAML::Node& node, std::string what, const std::vector<std::string>& known)
      : reader_(reader), node_(node), what_(std::move(what)) {
    ok_ = reader_.check_map(node, what_, known);
  }
  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] YAML::Node get(const std::string& key) const { return ok_ ? node_[key] : YAML::Node(); }

  template <typename T>
  bool read(const std::string& key, T& out, const char* type_words) const {
    YAML::Node value = get(key);
    if (!value || value.IsNull()) return false;
    try {
      if (!value.IsScalar()) throw YAML::Exception(value.Mark(), "not a scalar");
      out = value.as<T>();
      return true;
    } catch (const YAML::Exception&) {
      reader_.problem(value, "'" + key + "' in " + what_ + " must be " + type_words);
      return false;
    }
  }

 private:
  YamlReader& reader_;
  YAML::Node node_;
  std::string what_;
  bool ok_ = true;
};

std::vector<std::string> read_string_list(YamlReader& r, const YAML::Node& node, const std::string& what,
                                          std::vector<SourceLocation>* locations = nullptr) {
  std::vector<std::string> out;
  if (!node || node.IsNull()) return out;
  if (node.IsScalar()) {
    out.push_back(node.Scalar());
    if (locations) locations->push_back(r.at(node));
    return out;
  }
  if (!node.IsSequence()) {
    r.problem(node, what + " must be a list of strings");
    return out;
  }
  for (const auto& item : node) {
    if (!item.IsScalar()) {
      r.problem(item, "each entry of " + what + " must be a string");
      continue;
    }
    out.push_back(item.Scalar());
    if (locations) locations->push_back(r.at(item));
  }
  return out;
}

ComponentConfig read_component(YamlReader& r, const YAML::Node& node) {
  ComponentConfig c;
  c.where = r.at(node);
  MapReader reader(r, node, "a component", {"name", "type", "stage", "params", "await_plugin"});
  if (!reader.ok()) return c;
  reader.read("name", c.name, "a string");
  if (!reader.read("type", c.type, "a string")) {
    if (!reader.get("type")) r.problem(c.where, "a component needs a 'type' (e.g. sensor.bvh_file)");
  }
  if (auto type = reader.get("type")) c.type_at = r.at(type);
  if (c.name.empty()) c.name = c.type;
  std::string stage;
  if (reader.read("stage", stage, "a string")) {
    if (auto s = stage_from_string(stage)) {
      c.stage = *s;
    } else {
      std::vector<std::string> names;
      for (Stage st : kAllStages) names.emplace_back(to_string(st));
      std::string sentence = "unknown stage '" + stage + "'";
      if (auto near = nearest_name(stage, names)) sentence += " (did you mean '" + *near + "'?)";
      r.problem(reader.get("stage"), sentence);
    }
  }
  reader.read("await_plugin", c.await_plugin, "true or false");
  if (YAML::Node params = reader.get("params"); params && !params.IsNull()) {
    if (!params.IsMap()) {
      r.problem(params, "'params' of component '" + c.name + "' must be a mapping");
    } else {
      for (const auto& kv : params) {
        RawParam p;
        p.key = kv.first.Scalar();
        p.key_at = r.at(kv.first);
        p.value_at = r.at(kv.second);
        p.is_scalar = kv.second.IsScalar();
        if (p.is_scalar) {
          p.scalar_text = kv.second.Scalar();
          p.is_quoted = is_quoted(kv.second);
        }
        p.value = to_json(kv.second);
        c.params.push_back(std::move(p));
      }
    }
  }
  return c;
}

YAML::Node parse_yaml(const YamlReader& r, const std::string& text) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(r.at(e.mark), "is not valid YAML: " + e.msg);
  }
}

// yaml-cpp keeps every entry of a mapping that names a key twice, and a lookup finds only
// the first: the second would be silently ignored. Each repeated key is a problem at the
// repeat, naming where the key first appeared, in every mapping of the file.
void check_duplicate_keys(YamlReader& r, const YAML::Node& node, int depth = 0) {
  if (depth > 256) return;  // deeper than any config; aliases cannot make it loop further
  if (node.IsSequence()) {
    for (const auto& item : node) check_duplicate_keys(r, item, depth + 1);
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, SourceLocation> first;
  for (const auto& kv : node) {
    if (kv.first.IsScalar()) {
      auto [it, inserted] = first.emplace(kv.first.Scalar(), r.at(kv.first));
      if (!inserted) {
        r.problem(kv.first, "duplicate key '" + kv.first.Scalar() + "': it first appeared at " + it->second.str() +
                                "; a mapping names each key once");
      }
    }
    check_duplicate_keys(r, kv.second, depth + 1);
  }
}

}  // namespace

namespace {

void read_timeline(YamlReader& r, const YAML::Node& timeline, Config& config) {
  if (!timeline.IsSequence()) {
    r.problem(timeline, "'timeline' must be a list such as - {at_s: 40, load: [actions_door]}");
    return;
  }
  std::set<std::string> names;
  for (const auto& c : config.components) names.insert(c.name);
  for (const auto& node : timeline) {
    TimelineEntry entry;
    entry.where = r.at(node);
    MapReader reader(r, node, "a timeline entry", {"at_s", "load", "add"});
    if (!reader.ok()) continue;
    if (!reader.read("at_s", entry.at_s, "a number of seconds")) {
      if (!reader.get("at_s")) r.problem(node, "a timeline entry needs 'at_s', the run time (s) it happens at");
      continue;
    }
    if (!(entry.at_s >= 0.0 && std::isfinite(entry.at_s))) {
      r.problem(reader.get("at_s"), "'at_s' in a timeline entry must be >= 0");
      continue;
    }
    if (config.scheduler.duration_s > 0.0 && entry.at_s >= config.scheduler.duration_s) {
      r.problem(reader.get("at_s"), "'at_s' (" + reader.get("at_s").Scalar() +
                                        " s) is not before the end of the run (scheduler.duration_s), so it would "
                                        "never happen");
    }
    std::vector<SourceLocation> where;
    auto plugins = read_string_list(r, reader.get("load"), "'load' in a timeline entry", &where);
    for (std::size_t i = 0; i < plugins.size(); ++i) {
      std::string name = plugins[i];
      if (name.find('/') != std::string::npos) name = resolve_path(config.dir, name);
      entry.load.push_back({name, where[i]});
    }
    if (YAML::Node add = reader.get("add"); add && !add.IsNull()) {
      if (!add.IsSequence()) {
        r.problem(add, "'add' in a timeline entry must be a list of components");
      } else {
        for (const auto& item : add) {
          ComponentConfig c = read_component(r, item);
          if (!c.name.empty() && !names.insert(c.name).second) {
            r.problem(c.where, "a second component is named '" + c.name + "'; give each a distinct 'name'");
          }
          entry.add.push_back(std::move(c));
        }
      }
    }
    if (entry.load.empty() && entry.add.empty()) {
      r.problem(node, "a timeline entry must 'load' a plugin or 'add' a component (or both)");
      continue;
    }
    config.timeline.push_back(std::move(entry));
  }
  std::stable_sort(config.timeline.begin(), config.timeline.end(),
                   [](const TimelineEntry& a, const TimelineEntry& b) { return a.at_s < b.at_s; });
}

}  // namespace

Config parse_config(const std::string& text, const std::string& path) {
  Config config;
  config.path = path;
  config.dir = fs::absolute(fs::path(path)).parent_path().lexically_normal().string();
  YamlReader r(path);
  YAML::Node root = parse_yaml(r, text);
  check_duplicate_keys(r, root);
  if (!root.IsMap()) {
    throw InputError(SourceLocation{path, 0, 0},
                     "is not a selfsim config: expected a YAML mapping with 'components', 'scheduler' and 'plugins'");
  }
  MapReader top(r, root, "the config",
                {"description", "seed", "plugins", "scheduler", "robot", "components", "timeline"});
  top.read("description", config.description, "a string");
  top.read("seed", config.seed, "a non-negative integer");

  if (YAML::Node plugins = top.get("plugins")) {
    MapReader reader(r, plugins, "'plugins'", {"search_paths", "load", "watch", "watch_interval_s"});
    if (reader.ok()) {
      for (const auto& dir : read_string_list(r, reader.get("search_paths"), "'plugins.search_paths'")) {
        config.plugins.search_paths.push_back(resolve_path(config.dir, dir));
      }
      std::vector<SourceLocation> where;
      auto names = read_string_list(r, reader.get("load"), "'plugins.load'", &where);
      for (std::size_t i = 0; i < names.size(); ++i) {
        std::string name = names[i];
        if (name.find('/') != std::string::npos) name = resolve_path(config.dir, name);
        config.plugins.load.push_back({name, where[i]});
      }
      std::string watch;
      if (reader.read("watch", watch, "a folder")) config.plugins.watch = resolve_path(config.dir, watch);
      if (reader.read("watch_interval_s", config.plugins.watch_interval_s, "a number of seconds") &&
          !(config.plugins.watch_interval_s > 0.0)) {
        r.problem(reader.get("watch_interval_s"), "'watch_interval_s' must be > 0");
      }
    }
  }

  if (YAML::Node scheduler = top.get("scheduler")) {
    MapReader reader(r, scheduler, "'scheduler'", {"rate_hz", "clock", "duration_s"});
    if (reader.ok()) {
      if (reader.read("rate_hz", config.scheduler.rate_hz, "a number (ticks per second)") &&
          !(config.scheduler.rate_hz > 0.0 && config.scheduler.rate_hz <= 10000.0)) {
        r.problem(reader.get("rate_hz"), "'rate_hz' must be in (0, 10000], not " + reader.get("rate_hz").Scalar());
      }
      std::string clock;
      if (reader.read("clock", clock, "'sim' or 'real'")) {
        if (clock == "sim") {
          config.scheduler.clock = ClockKind::Sim;
        } else if (clock == "real") {
          config.scheduler.clock = ClockKind::Real;
        } else {
          r.problem(reader.get("clock"), "'clock' must be 'sim' or 'real', not '" + clock + "'");
        }
      }
      if (reader.read("duration_s", config.scheduler.duration_s, "a number of seconds") &&
          !(config.scheduler.duration_s >= 0.0 && std::isfinite(config.scheduler.duration_s))) {
        r.problem(reader.get("duration_s"), "'duration_s' must be >= 0 (0 runs until stopped)");
      }
    }
  }

  if (YAML::Node robot = top.get("robot")) {
    MapReader reader(r, robot, "'robot'", {"model", "package_paths"});
    if (reader.ok()) {
      std::string model;
      if (reader.read("model", model, "a path to a URDF")) config.robot.model_path = resolve_path(config.dir, model);
      if (YAML::Node packages = reader.get("package_paths"); packages && !packages.IsNull()) {
        if (!packages.IsMap()) {
          r.problem(packages, "'robot.package_paths' must map package names to folders");
        } else {
          for (const auto& kv : packages) {
            if (!kv.first.IsScalar()) {
              r.problem(kv.first, "'robot.package_paths' must map package names to folders; a key is not a name");
              continue;
            }
            const std::string name = kv.first.Scalar();
            if (!kv.second.IsScalar() || kv.second.Scalar().empty()) {
              r.problem(kv.second.IsDefined() && !kv.second.IsNull() ? r.at(kv.second) : r.at(kv.first),
                        "package '" + name + "' in 'robot.package_paths' must be a folder (a string), not " +
                            (kv.second.IsSequence() ? std::string("a list")
                             : kv.second.IsMap()    ? std::string("a mapping")
                                                    : std::string("empty")));
              continue;
            }
            config.robot.package_paths[name] = resolve_path(config.dir, kv.second.Scalar());
          }
        }
      }
    }
  }

  if (YAML::Node components = top.get("components"); components && !components.IsNull()) {
    if (!components.IsSequence()) {
      r.problem(components, "'components' must be a list");
    } else {
      std::set<std::string> names;
      for (const auto& node : components) {
        ComponentConfig c = read_component(r, node);
        if (!c.name.empty() && !names.insert(c.name).second) {
          r.problem(c.where, "a second component is named '" + c.name + "'; give each a distinct 'name'");
        }
        config.components.push_back(std::move(c));
      }
    }
  }
  if (YAML::Node timeline = top.get("timeline"); timeline && !timeline.IsNull()) {
    read_timeline(r, timeline, config);
  }
  if (!r.problems().empty()) throw ValidationError(r.problems());
  return config;
}

Config load_config(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(SourceLocation{path, 0, 0}, "config file does not exist");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourceLocation{path, 0, 0}, "config file cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  const std::string content = text.str();
  if (content.find('\0') != std::string::npos) {
    throw InputError(SourceLocation{path, 0, 0}, "is not a selfsim config: it is a binary file, not YAML text");
  }
  return parse_config(content, path);
}

ComponentConfig parse_component(const std::string& text, const std::string& origin) {
  YamlReader r(origin);
  YAML::Node node = parse_yaml(r, text);
  check_duplicate_keys(r, node);
  ComponentConfig c = read_component(r, node);
  if (!r.problems().empty()) throw ValidationError(r.problems());
  return c;
}

namespace {

std::string describe_json(const nlohmann::json& v) {
  if (v.is_string()) return "the string '" + v.get<std::string>() + "'";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number()) return v.dump();
  if (v.is_array()) return "a list";
  if (v.is_object()) return "a mapping";
  return "nothing";
}

std::optional<double> as_number(const nlohmann::json& v) {
  if (v.is_number()) return v.get<double>();
  return std::nullopt;
}

}  // namespace

std::vector<std::string> check_params(const TypeInfo& type, const ComponentConfig& component,
                                      const std::string& config_dir, Params& params) {
  std::vector<std::string> problems;
  std::vector<std::string> names;
  for (const auto& spec : type.params) names.push_back(spec.name);
  const std::string owner = "component '" + component.name + "' (" + type.name + ")";

  for (const auto& raw : component.params) {
    const ParamSpec* spec = type.find_param(raw.key);
    if (!spec) {
      std::string sentence = raw.key_at.str() + ": " + owner + " has no parameter '" + raw.key + "'";
      if (auto near = nearest_name(raw.key, names)) {
        sentence += " (did you mean '" + *near + "'?)";
      } else if (!names.empty()) {
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        sentence += "; it takes " + list;
      } else {
        sentence += "; it takes none";
      }
      problems.push_back(sentence);
      continue;
    }
    auto wrong = [&](const std::string& expected) {
      problems.push_back(raw.value_at.str() + ": parameter '" + raw.key + "' of " + owner + " must be " + expected +
                         ", not " + describe_json(raw.value));
    };
    auto check_range = [&](double v) {
      if (!std::isfinite(v)) {
        problems.push_back(raw.value_at.str() + ": parameter '" + raw.key + "' of " + owner +
                           " must be a finite number");
        return false;
      }
      if ((spec->min && v < *spec->min) || (spec->max && v > *spec->max)) {
        std::ostringstream value;
        value << v;
        problems.push_back(raw.value_at.str() + ": parameter '" + raw.key + "' of " + owner + " is " + value.str() +
                           ", outside its range " + spec->range_text());
        return false;
      }
      return true;
    };
    switch (spec->type) {
      case ParamType::Bool:
        if (!raw.value.is_boolean()) {
          wrong("true or false");
        } else {
          params.set(raw.key, raw.value.get<bool>());
        }
        break;
      case ParamType::Int:
        if (!raw.value.is_number_integer()) {
          wrong("an integer");
        } else if (check_range(static_cast<double>(raw.value.get<std::int64_t>()))) {
          params.set(raw.key, raw.value.get<std::int64_t>());
        }
        break;
      case ParamType::Double:
        if (auto v = as_number(raw.value); !v) {
          wrong("a number");
        } else if (check_range(*v)) {
          params.set(raw.key, *v);
        }
        break;
      case ParamType::String:
      case ParamType::Path: {
        if (!raw.is_scalar || raw.value.is_null()) {
          wrong(spec->type == ParamType::Path ? "a path" : "a string");
          break;
        }
        std::string text = raw.scalar_text;
        if (!spec->choices.empty()) {
          bool allowed = false;
          for (const auto& c : spec->choices) allowed = allowed || c == text;
          if (!allowed) {
            std::string sentence = raw.value_at.str() + ": parameter '" + raw.key + "' of " + owner + " is '" + text +
                                   "', but must be " + spec->range_text();
            if (auto near = nearest_name(text, spec->choices)) sentence += " (did you mean '" + *near + "'?)";
            problems.push_back(sentence);
            break;
          }
        }
        if (spec->type == ParamType::Path) text = resolve_path(config_dir, text);
        params.set(raw.key, text);
        break;
      }
      case ParamType::Vec3: {
        bool ok = raw.value.is_array() && raw.value.size() == 3;
        for (std::size_t i = 0; ok && i < 3; ++i) ok = raw.value[i].is_number();
        if (!ok) {
          wrong("three numbers [x, y, z]");
          break;
        }
        Eigen::Vector3d v(raw.value[0].get<double>(), raw.value[1].get<double>(), raw.value[2].get<double>());
        if (!v.allFinite()) {
          problems.push_back(raw.value_at.str() + ": parameter '" + raw.key + "' of " + owner +
                             " must be three finite numbers");
          break;
        }
        params.set(raw.key, v);
        break;
      }
      case ParamType::StringList: {
        bool ok = raw.value.is_array();
        for (std::size_t i = 0; ok && i < raw.value.size(); ++i) ok = raw.value[i].is_string();
        if (!ok) {
          wrong("a list of strings");
          break;
        }
        params.set(raw.key, raw.value.get<std::vector<std::string>>());
        break;
      }
      case ParamType::Json:
        params.set(raw.key, raw.value);
        break;
    }
  }
  for (const auto& spec : type.params) {
    if (params.contains(spec.name)) continue;
    bool written = false;
    for (const auto& raw : component.params) written = written || raw.key == spec.name;
    if (written) continue;  // already reported
    if (spec.is_required()) {
      problems.push_back(component.where.str() + ": " + owner + " needs parameter '" + spec.name + "' (" +
                         to_string(spec.type) + ": " + spec.doc + ")");
    } else {
      ParamValue value = *spec.default_value;
      if (spec.type == ParamType::Path) {
        const auto& p = std::get<std::string>(value);
        if (!p.empty()) value = resolve_path(config_dir, p);
      }
      params.set(spec.name, std::move(value));
    }
  }
  return problems;
}

void override_param(ComponentConfig& component, const std::string& key, nlohmann::json value) {
  RawParam p;
  p.key = key;
  p.is_scalar = !value.is_array() && !value.is_object();
  if (value.is_string()) {
    p.scalar_text = value.get<std::string>();
    p.is_quoted = true;
  } else if (p.is_scalar) {
    p.scalar_text = value.dump();
  }
  p.value = std::move(value);
  p.key_at = p.value_at = component.where;
  std::erase_if(component.params, [&](const RawParam& old) { return old.key == key; });
  component.params.push_back(std::move(p));
}

}  // namespace selfsim
