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
      {"sensor", Stage::Sense},   {"world", Stage::Sense}, {"percept", Stage::Perceive},
      {"belief", Stage::Believe}, {"mapper", Stage::Map},  {"segmenter", Stage::Segment},
      {"matcher", Stage::Match},  {"infer", Stage::Infer}, {"actions", Stage::Act},
      {"motor", Stage::Motor},    {"guard", Stage::Guard}, {"actuator", Stage::Actuate}};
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

void PluginRegistrar::add_extension(ExtensionInfo info) { extensions_.push_back(std::move(info)); }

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
  if (!info.factory && !info.factory_with_registry) {
    throw Error("plugin '" + plugin + "' registers type '" + info.name + "' without a factory");
  }
  if (info.factory && info.factory_with_registry) {
    throw Error("plugin '" + plugin + "' registers type '" + info.name +
                "' with two factories (factory and factory_with_registry); give one");
  }
  for (std::size_t i = 0; i < info.params.size(); ++i) {
    for (std::size_t j = i + 1; j < info.params.size(); ++j) {
      if (info.params[i].name == info.params[j].name) {
        throw Error("plugin '" + plugin + "' declares parameter '" + info.params[i].name + "' of type '" + info.name +
                    "' twice");
      }
    }
  }
}

bool is_name_character(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

void check_extension(const std::string& plugin, const ExtensionInfo& info) {
  if (info.point.empty()) {
    throw Error("plugin '" + plugin + "' registers extension '" + info.name + "' without naming its extension point");
  }
  const auto dot = info.name.find('.');
  const bool well_formed =
      dot != std::string::npos && dot != 0 && dot + 1 < info.name.size() &&
      std::all_of(info.name.begin(), info.name.begin() + static_cast<std::ptrdiff_t>(dot), is_name_character) &&
      std::all_of(info.name.begin() + static_cast<std::ptrdiff_t>(dot) + 1, info.name.end(), is_name_character);
  if (!well_formed) {
    throw Error("plugin '" + plugin + "' registers " + info.point + " '" + info.name +
                "', which is not of the form PREFIX.NAME made of letters, digits and '_'");
  }
  if (!info.factory.has_value()) {
    throw Error("plugin '" + plugin + "' registers " + info.point + " '" + info.name + "' without a factory");
  }
}

std::string from_path(const PluginInfo& plugin) { return plugin.path.empty() ? std::string() : " from " + plugin.path; }

}  // namespace

void Registry::commit(PluginInfo plugin, std::shared_ptr<const Library> library, std::vector<TypeInfo> types,
                      std::vector<ExtensionInfo> extensions) {
  std::unique_lock lock(mutex_);
  for (const auto& existing : plugins_) {
    if (existing.name == plugin.name) {
      throw Error("plugin '" + plugin.name + "' is already loaded" + from_path(existing) + "; nothing from " +
                  (plugin.path.empty() ? plugin.name : plugin.path) + " was registered");
    }
  }
  const std::string nothing = "; nothing from '" + plugin.name + "' was registered";
  // Types and extensions share one namespace: a name is refused if it exists as either.
  auto refuse_if_taken = [&](const std::string& what, const std::string& name) {
    for (const auto& existing : types_) {
      if (existing->info.name == name) {
        throw Error("plugin '" + plugin.name + "' registers " + what + " '" + name + "', which plugin '" +
                    existing->plugin.name + "' already registered" + from_path(existing->plugin) +
                    (what == "type" ? "" : " as a component type") + nothing);
      }
    }
    for (const auto& existing : extensions_) {
      if (existing->info.name == name) {
        throw Error("plugin '" + plugin.name + "' registers " + what + " '" + name + "', which plugin '" +
                    existing->plugin.name + "' already registered" + from_path(existing->plugin) +
                    (what == existing->info.point ? "" : " as a " + existing->info.point) + nothing);
      }
    }
  };
  for (std::size_t i = 0; i < types.size(); ++i) {
    check_type_name(plugin.name, types[i]);
    for (std::size_t j = 0; j < i; ++j) {
      if (types[j].name == types[i].name) {
        throw Error("plugin '" + plugin.name + "' registers type '" + types[i].name + "' twice" + nothing);
      }
    }
    refuse_if_taken("type", types[i].name);
  }
  for (std::size_t i = 0; i < extensions.size(); ++i) {
    const ExtensionInfo& extension = extensions[i];
    check_extension(plugin.name, extension);
    for (std::size_t j = 0; j < i; ++j) {
      if (extensions[j].name == extension.name) {
        throw Error("plugin '" + plugin.name + "' registers " + extension.point + " '" + extension.name + "' twice" +
                    nothing);
      }
    }
    for (const auto& own : types) {
      if (own.name == extension.name) {
        throw Error("plugin '" + plugin.name + "' registers '" + own.name + "' both as a type and as a " +
                    extension.point + nothing);
      }
    }
    refuse_if_taken(extension.point, extension.name);
  }
  plugin.types.clear();
  for (const auto& t : types) plugin.types.push_back(t.name);
  plugin.extensions.clear();
  for (const auto& e : extensions) plugin.extensions.push_back(e.name);
  // Nothing below throws except allocation; build the new lists aside and swap them in.
  auto by_name = [](const auto& a, const auto& b) { return a->info.name < b->info.name; };
  auto next = types_;
  for (auto& t : types) {
    next.push_back(std::make_shared<const RegisteredType>(RegisteredType{library, std::move(t), plugin}));
  }
  std::sort(next.begin(), next.end(), by_name);
  auto next_extensions = extensions_;
  for (auto& e : extensions) {
    next_extensions.push_back(
        std::make_shared<const RegisteredExtension>(RegisteredExtension{library, std::move(e), plugin}));
  }
  std::sort(next_extensions.begin(), next_extensions.end(), by_name);
  auto next_plugins = plugins_;
  next_plugins.push_back(std::move(plugin));
  types_.swap(next);
  extensions_.swap(next_extensions);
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

std::shared_ptr<const RegisteredExtension> Registry::find_extension(const std::string& name) const {
  std::shared_lock lock(mutex_);
  for (const auto& e : extensions_) {
    if (e->info.name == name) return e;
  }
  return nullptr;
}

std::vector<std::shared_ptr<const RegisteredExtension>> Registry::extensions() const {
  std::shared_lock lock(mutex_);
  return extensions_;
}

std::vector<std::shared_ptr<const RegisteredExtension>> Registry::extensions(const std::string& point) const {
  std::shared_lock lock(mutex_);
  std::vector<std::shared_ptr<const RegisteredExtension>> of_point;
  for (const auto& e : extensions_) {
    if (e->info.point == point) of_point.push_back(e);
  }
  return of_point;
}

std::vector<std::string> Registry::extension_names() const {
  std::shared_lock lock(mutex_);
  std::vector<std::string> names;
  for (const auto& e : extensions_) names.push_back(e->info.name);
  return names;
}

std::shared_ptr<Component> Registry::create(const ComponentArgs& args) const {
  auto type = find(args.type);
  if (!type) {
    std::string sentence = "component '" + args.name + "' has unknown type '" + args.type + "'";
    if (auto extension = find_extension(args.type)) {
      sentence += ": it is a " + extension->info.point + " (from plugin '" + extension->plugin.name +
                  "'), not a component type";
      if (!extension->info.usage.empty()) sentence += "; use it as " + extension->info.usage;
    } else if (auto near = nearest_name(args.type, type_names())) {
      sentence += " (did you mean '" + *near + "'?)";
    }
    throw Error(sentence);
  }
  std::unique_ptr<Component> made;
  try {
    made = type->info.factory_with_registry ? type->info.factory_with_registry(args, *this) : type->info.factory(args);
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
