#include "selfsim/registry/registry.hpp"

#include <algorithm>
#include <map>
#include <mutex>

#include "selfsim/util/error.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim {

const std::vector<std::string>& known_roles() {
  static const std::vector<std::string> roles = {"sensor",  "actuator", "percept", "belief", "mapper", "segmenter",
                                                 "matcher", "infer",    "actions", "motor",  "guard",  "world"};
  return roles;
}

Stage default_stage_for_role(const std::string& role) {
  static const std::map<std::string, Stage> stages = {
      {"sensor", Stage::Sense},     {"world", Stage::Sense},      {"percept", Stage::Perceive},
      {"belief", Stage::Believe},   {"mapper", Stage::Map},       {"segmenter", Stage::Segment},
      {"matcher", Stage::Match},    {"infer", Stage::Infer},      {"actions", Stage::Act},
      {"motor", Stage::Motor},      {"guard", Stage::Guard},      {"actuator", Stage::Actuate}};
  auto it = stages.find(role);
  return it == stages.end() ? Stage::Act : it->second;
}

const ParamSpec* TypeInfo::find_param(const std::string& param) const {
  for (const auto& spec : params) {
    if (spec.name == param) return &spec;
  }
  return nullptr;
}

void PluginRegistrar::add(TypeInfo info) { types_.push_back(std::move(info)); }

namespace {

void check_type_name(const std::string& plugin, const TypeInfo& info) {
  const auto dot = info.name.find('.');
  const auto& roles = known_roles();
  if (dot == std::string::npos || dot == 0 || dot + 1 == info.name.size()) {
    throw Error("plugin '" + plugin + "' registers type '" + info.name +
                "', which is not of the form ROLE.NAME (for example sensor.bvh_file)");
  }
  if (std::find(roles.begin(), roles.end(), info.role()) == roles.end()) {
    std::string list;
    for (const auto& r : roles) list += (list.empty() ? "" : ", ") + r;
    throw Error("plugin '" + plugin + "' registers type '" + info.name + "' with unknown role '" + info.role() +
                "'; roles are " + list);
  }
  if (!info.factory) throw Error("plugin '" + plugin + "' registers type '" + info.name + "' without a factory");
  for (std::size_t i = 0; i < info.params.size(); ++i) {
    for (std::size_t j = i + 1; j < info.params.size(); ++j) {
      if (info.params[i].name == info.params[j].name) {
        throw Error("plugin '" + plugin + "' declares parameter '" + info.params[i].name + "' of type '" +
                    info.name + "' twice");
      }
    }
  }
}

}  // namespace

void Registry::commit(PluginInfo plugin, std::shared_ptr<const Library> library, std::vector<TypeInfo> types) {
  std::unique_lock lock(mutex_);
  for (const auto& existing : plugins_) {
    if (existing.name == plugin.name) {
      throw Error("plugin '" + plugin.name + "' is already loaded" +
                  (existing.path.empty() ? std::string() : " from " + existing.path) +
                  "; nothing from " + (plugin.path.empty() ? plugin.name : plugin.path) + " was registered");
    }
  }
  for (std::size_t i = 0; i < types.size(); ++i) {
    check_type_name(plugin.name, types[i]);
    for (std::size_t j = 0; j < i; ++j) {
      if (types[j].name == types[i].name) {
        throw Error("plugin '" + plugin.name + "' registers type '" + types[i].name +
                    "' twice; nothing from it was registered");
      }
    }
    for (const auto& existing : types_) {
      if (existing->info.name == types[i].name) {
        throw Error("plugin '" + plugin.name + "' registers type '" + types[i].name + "', which plugin '" +
                    existing->plugin.name + "' already registered" +
                    (existing->plugin.path.empty() ? std::string() : " from " + existing->plugin.path) +
                    "; nothing from '" + plugin.name + "' was registered");
      }
    }
  }
  plugin.types.clear();
  for (const auto& t : types) plugin.types.push_back(t.name);
  // Nothing below throws except allocation; build the new list aside and swap it in.
  auto next = types_;
  for (auto& t : types) {
    next.push_back(std::make_shared<const RegisteredType>(RegisteredType{library, std::move(t), plugin}));
  }
  std::sort(next.begin(), next.end(), [](const auto& a, const auto& b) { return a->info.name < b->info.name; });
  auto next_plugins = plugins_;
  next_plugins.push_back(std::move(plugin));
  types_.swap(next);
  plugins_.swap(next_plugins);
}

std::shared_ptr<const RegisteredType> Registry::find(const std::string& type) const {
  std::shared_lock lock(mutex_);
  for (const auto& t : types_) {
    if (t->info.name == type) return t;
  }
  return nullptr;
}

std::vector<std::shared_ptr<const RegisteredType>> Registry::types() const {
  std::shared_lock lock(mutex_);
  return types_;
}

std::vector<std::string> Registry::type_names() const {
  std::shared_lock lock(mutex_);
  std::vector<std::string> names;
  for (const auto& t : types_) names.push_back(t->info.name);
  return names;
}

std::vector<PluginInfo> Registry::plugins() const {
  std::shared_lock lock(mutex_);
  return plugins_;
}

std::optional<PluginInfo> Registry::find_plugin(const std::string& name) const {
  std::shared_lock lock(mutex_);
  for (const auto& p : plugins_) {
    if (p.name == name) return p;
  }
  return std::nullopt;
}

std::size_t Registry::size() const {
  std::shared_lock lock(mutex_);
  return types_.size();
}

std::shared_ptr<Component> Registry::create(const ComponentArgs& args) const {
  auto type = find(args.type);
  if (!type) {
    std::string sentence = "component '" + args.name + "' has unknown type '" + args.type + "'";
    if (auto near = nearest_name(args.type, type_names())) sentence += " (did you mean '" + *near + "'?)";
    throw Error(sentence);
  }
  std::unique_ptr<Component> made;
  try {
    made = type->info.factory(args);
  } catch (const std::exception& e) {
    throw Error("component '" + args.name + "' (type " + args.type + " from plugin '" + type->plugin.name +
                "') could not be created: " + e.what());
  } catch (...) {
    throw Error("component '" + args.name + "' (type " + args.type + " from plugin '" + type->plugin.name +
                "') could not be created: its factory threw a non-standard exception");
  }
  if (!made) {
    throw Error("component '" + args.name + "' (type " + args.type + " from plugin '" + type->plugin.name +
                "') could not be created: its factory returned nothing");
  }
  // The deleter owns the type (and so the library): the destructor's code stays mapped.
  return std::shared_ptr<Component>(made.release(), [type](Component* c) { delete c; });
}

}  // namespace selfsim
