// The component registry: every type a plugin provides, keyed by a role-namespaced name
// (`sensor.virtual_human`, `percept.tree`, `actions.buttons`...), with its parameter
// schema and factory; and every percept kind a plugin adds to the percept trees
// (`percept.pressure`, written `kind: pressure` in a tree file). Types and kinds share
// one namespace. A registered type or kind holds the library it came from, and so does
// every component or percept made from it: a plugin's code is never unloaded while in use.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <shared_mutex>
#include <string>
#include <type_traits>
#include <vector>

#include "selfsim/component/component.hpp"
#include "selfsim/params/param_spec.hpp"
#include "selfsim/perception_system/percept_factory.hpp"

namespace selfsim {

class Library;
class Registry;

// The roles a type name may start with, e.g. "sensor" in "sensor.bvh_file".
[[nodiscard]] const std::vector<std::string>& known_roles();
// The stage a role's components run in unless the type or the config says otherwise.
[[nodiscard]] Stage default_stage_for_role(const std::string& role);

using ComponentFactory = std::function<std::unique_ptr<Component>(const ComponentArgs&)>;
// A factory that also sees the registry it was called through, for a type built from what
// other plugins registered (percept.tree and the percept kinds). The registry must not be
// kept beyond the call: take what is needed from it (the kinds, which hold their libraries).
using RegistryComponentFactory = std::function<std::unique_ptr<Component>(const ComponentArgs&, const Registry&)>;

struct TypeInfo {
  std::string name;     // "role.name"
  std::string summary;  // one line
  std::optional<Stage> stage;  // none: the role's default stage
  std::vector<ParamSpec> params;
  ComponentFactory factory;
  // Set instead of `factory` by types that need the registry (see RegistryComponentFactory).
  RegistryComponentFactory factory_with_registry = nullptr;

  [[nodiscard]] std::string role() const { return name.substr(0, name.find('.')); }
  [[nodiscard]] Stage effective_stage() const { return stage ? *stage : default_stage_for_role(role()); }
  [[nodiscard]] const ParamSpec* find_param(const std::string& param) const;
};

// A percept kind a plugin adds to every percept tree. Its name is `percept.KIND`; a tree
// file writes `kind: KIND`. The builder reads the node's parameters (PerceptParams, whose
// errors name file:line:column) and returns the percept.
struct PerceptKindInfo {
  std::string name;     // "percept.KIND"
  std::string summary;  // one line, with its parameters
  perception_system::PerceptFactory::Builder build;

  // What a tree file writes: "pressure" for "percept.pressure".
  [[nodiscard]] std::string kind() const { return name.substr(name.find('.') + 1); }
};

// What a plugin's register function sees; collects types and percept kinds until the
// loader commits them.
class PluginRegistrar {
 public:
  void add(TypeInfo info);

  // A component type. A T constructible from (const ComponentArgs&, const Registry&) gets
  // the registry it is created through (see RegistryComponentFactory); otherwise T is
  // constructed from the ComponentArgs alone.
  template <typename T>
  void add(std::string name, std::string summary, std::vector<ParamSpec> params = {},
           std::optional<Stage> stage = std::nullopt) {
    TypeInfo info{std::move(name), std::move(summary), stage, std::move(params), nullptr};
    if constexpr (std::is_constructible_v<T, const ComponentArgs&, const Registry&>) {
      info.factory_with_registry = [](const ComponentArgs& args, const Registry& registry) -> std::unique_ptr<Component> {
        return std::make_unique<T>(args, registry);
      };
    } else {
      info.factory = [](const ComponentArgs& args) -> std::unique_ptr<Component> { return std::make_unique<T>(args); };
    }
    add(std::move(info));
  }

  // A percept kind, named `percept.KIND` (KIND: letters, digits, '_'), e.g.
  //   registrar.add_percept_kind("percept.pressure", "pressure on a pad {full: newtons}",
  //       [](const std::string& name, const PerceptParams& p) { return std::make_unique<Pressure>(name, ...); });
  void add_percept_kind(PerceptKindInfo info);
  void add_percept_kind(std::string name, std::string summary, perception_system::PerceptFactory::Builder build);

  [[nodiscard]] std::vector<TypeInfo>& types() { return types_; }
  [[nodiscard]] std::vector<PerceptKindInfo>& percept_kinds() { return percept_kinds_; }

 private:
  std::vector<TypeInfo> types_;
  std::vector<PerceptKindInfo> percept_kinds_;
};

// Where a type came from.
struct PluginInfo {
  std::string name;
  std::string version;
  std::string path;  // empty for types built into the core
  std::string compiler;
  std::string selfsim_version;
  std::vector<std::string> types;
  std::vector<std::string> percept_kinds = {};  // "percept.KIND" names
};

struct RegisteredType {
  // First, so it is destroyed last: `info.factory` is code inside the library.
  std::shared_ptr<const Library> library;
  TypeInfo info;
  PluginInfo plugin;
};

struct RegisteredPerceptKind {
  // First, so it is destroyed last: `info.build` is code inside the library.
  std::shared_ptr<const Library> library;
  PerceptKindInfo info;
  PluginInfo plugin;
};

class Registry {
 public:
  Registry() = default;
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  // Adds all of `types` and `percept_kinds` or none: throws selfsim::Error (registry
  // unchanged) on a bad name, or a name that exists already as a type or a kind (or is one
  // of the core's standard percept kinds), naming the plugin and the name.
  void commit(PluginInfo plugin, std::shared_ptr<const Library> library, std::vector<TypeInfo> types,
              std::vector<PerceptKindInfo> percept_kinds = {});

  [[nodiscard]] std::shared_ptr<const RegisteredType> find(const std::string& type) const;
  [[nodiscard]] std::vector<std::shared_ptr<const RegisteredType>> types() const;  // sorted by name
  [[nodiscard]] std::vector<std::string> type_names() const;
  [[nodiscard]] std::vector<PluginInfo> plugins() const;
  [[nodiscard]] std::optional<PluginInfo> find_plugin(const std::string& name) const;
  [[nodiscard]] std::size_t size() const;  // the number of component types

  // Percept kinds by their full name, "percept.pressure".
  [[nodiscard]] std::shared_ptr<const RegisteredPerceptKind> find_percept_kind(const std::string& name) const;
  [[nodiscard]] std::vector<std::shared_ptr<const RegisteredPerceptKind>> percept_kinds() const;  // sorted by name
  [[nodiscard]] std::vector<std::string> percept_kind_names() const;

  // Makes a component; the result keeps its plugin loaded. Throws selfsim::Error naming the
  // component, its type and plugin if the type is unknown or the factory throws.
  [[nodiscard]] std::shared_ptr<Component> create(const ComponentArgs& args) const;

 private:
  mutable std::shared_mutex mutex_;
  std::vector<std::shared_ptr<const RegisteredType>> types_;
  std::vector<std::shared_ptr<const RegisteredPerceptKind>> percept_kinds_;
  std::vector<PluginInfo> plugins_;
};

}  // namespace selfsim
