// The component registry: every type a plugin provides, keyed by a role-namespaced name
// (`sensor.virtual_human`, `percept.color`, `actions.buttons`...), with its parameter
// schema and factory. A registered type holds the library it came from, and so does
// every component made from it: a plugin's code is never unloaded while in use.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <shared_mutex>
#include <string>
#include <vector>

#include "selfsim/component/component.hpp"
#include "selfsim/params/param_spec.hpp"

namespace selfsim {

class Library;

// The roles a type name may start with, e.g. "sensor" in "sensor.bvh_file".
[[nodiscard]] const std::vector<std::string>& known_roles();
// The stage a role's components run in unless the type or the config says otherwise.
[[nodiscard]] Stage default_stage_for_role(const std::string& role);

using ComponentFactory = std::function<std::unique_ptr<Component>(const ComponentArgs&)>;

struct TypeInfo {
  std::string name;     // "role.name"
  std::string summary;  // one line
  std::optional<Stage> stage;  // none: the role's default stage
  std::vector<ParamSpec> params;
  ComponentFactory factory;

  [[nodiscard]] std::string role() const { return name.substr(0, name.find('.')); }
  [[nodiscard]] Stage effective_stage() const { return stage ? *stage : default_stage_for_role(role()); }
  [[nodiscard]] const ParamSpec* find_param(const std::string& param) const;
};

// What a plugin's register function sees; collects types until the loader commits them.
class PluginRegistrar {
 public:
  void add(TypeInfo info);

  template <typename T>
  void add(std::string name, std::string summary, std::vector<ParamSpec> params = {},
           std::optional<Stage> stage = std::nullopt) {
    add(TypeInfo{std::move(name), std::move(summary), stage, std::move(params),
                 [](const ComponentArgs& args) -> std::unique_ptr<Component> { return std::make_unique<T>(args); }});
  }

  [[nodiscard]] std::vector<TypeInfo>& types() { return types_; }

 private:
  std::vector<TypeInfo> types_;
};

// Where a type came from.
struct PluginInfo {
  std::string name;
  std::string version;
  std::string path;  // empty for types built into the core
  std::string compiler;
  std::string selfsim_version;
  std::vector<std::string> types;
};

struct RegisteredType {
  // First, so it is destroyed last: `info.factory` is code inside the library.
  std::shared_ptr<const Library> library;
  TypeInfo info;
  PluginInfo plugin;
};

class Registry {
 public:
  Registry() = default;
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  // Adds all of `types` or none: throws selfsim::Error (registry unchanged) on a bad or
  // duplicate name, naming the plugin and the type.
  void commit(PluginInfo plugin, std::shared_ptr<const Library> library, std::vector<TypeInfo> types);

  [[nodiscard]] std::shared_ptr<const RegisteredType> find(const std::string& type) const;
  [[nodiscard]] std::vector<std::shared_ptr<const RegisteredType>> types() const;  // sorted by name
  [[nodiscard]] std::vector<std::string> type_names() const;
  [[nodiscard]] std::vector<PluginInfo> plugins() const;
  [[nodiscard]] std::optional<PluginInfo> find_plugin(const std::string& name) const;
  [[nodiscard]] std::size_t size() const;

  // Makes a component; the result keeps its plugin loaded. Throws selfsim::Error naming the
  // component, its type and plugin if the type is unknown or the factory throws.
  [[nodiscard]] std::shared_ptr<Component> create(const ComponentArgs& args) const;

 private:
  mutable std::shared_mutex mutex_;
  std::vector<std::shared_ptr<const RegisteredType>> types_;
  std::vector<PluginInfo> plugins_;
};

}  // namespace selfsim
