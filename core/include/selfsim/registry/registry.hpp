// The component registry: every type a plugin provides, keyed by a role-namespaced name
// (`sensor.virtual_human`, `percept.tree`, `actions.buttons`...), with its parameter
// schema and factory; and every extension a plugin adds for a system to build from (a
// percept kind, `percept.pressure`, that the Perception System's trees use as
// `kind: pressure`). Types and extensions share one namespace. A registered type or
// extension holds the library it came from, and so does every component or object made
// from it: a plugin's code is never unloaded while in use. The registry knows no system:
// an extension's factory is the system's own type, carried here as std::any.
#pragma once

#include <any>
#include <concepts>
#include <functional>
#include <memory>
#include <optional>
#include <shared_mutex>
#include <string>
#include <type_traits>
#include <vector>

#include "selfsim/component/component.hpp"
#include "selfsim/params/param_spec.hpp"

namespace selfsim {

class Library;
class Registry;

// The roles a type name may start with, e.g. "sensor" in "sensor.bvh_file".
[[nodiscard]] const std::vector<std::string>& known_roles();
// The stage a role's components run in unless the type or the config says otherwise.
[[nodiscard]] Stage default_stage_for_role(const std::string& role);

using ComponentFactory = std::function<std::unique_ptr<Component>(const ComponentArgs&)>;
// A factory that also sees the registry it was called through, for a type built from what
// other plugins registered (percept.tree and the percept kinds, which are extensions).
// The registry must not be kept beyond the call: take what is needed from it (the
// extensions, which hold their libraries).
using RegistryComponentFactory = std::function<std::unique_ptr<Component>(const ComponentArgs&, const Registry&)>;

struct TypeInfo {
  std::string name;            // "role.name"
  std::string summary;         // one line
  std::optional<Stage> stage;  // none: the role's default stage
  std::vector<ParamSpec> params;
  ComponentFactory factory;
  // Set instead of `factory` by types that need the registry (see RegistryComponentFactory).
  RegistryComponentFactory factory_with_registry = nullptr;

  [[nodiscard]] std::string role() const { return name.substr(0, name.find('.')); }
  [[nodiscard]] Stage effective_stage() const { return stage ? *stage : default_stage_for_role(role()); }
  [[nodiscard]] const ParamSpec* find_param(const std::string& param) const;
};

// Something other than a component type that a plugin adds for a system to build from,
// such as a percept kind (perception_system::add_percept_kind). `point` names the
// extension point in words ("percept kind") for messages and listings; `name` is
// "PREFIX.NAME" (letters, digits and '_'), in the types' namespace; `factory` is the
// system's own factory type, which only that system reads back (std::any_cast);
// `usage` says how a config uses it, for messages ("'kind: pressure' in a percept.tree's
// tree"); `params` is its schema where the system has one.
struct ExtensionInfo {
  std::string point;
  std::string name;
  std::string summary;  // one line
  std::any factory;
  std::string usage = {};
  std::vector<ParamSpec> params = {};

  // The part after the prefix: "pressure" for "percept.pressure".
  [[nodiscard]] std::string short_name() const { return name.substr(name.find('.') + 1); }
};

// A component type that declares its parameter schema on its class, next to the
// constructor that reads it (BehaviorTree.CPP's providedPorts() habit):
//   static std::vector<ParamSpec> params();
template <typename T>
concept DeclaresParams = requires {
  T::params();
};

// What a plugin's register function sees; collects types and extensions until the loader
// commits them.
class PluginRegistrar {
 public:
  void add(TypeInfo info);

  // A component type, with the schema T declares (`static std::vector<ParamSpec>
  // params()`; none if T declares none) and the role's stage or `stage`:
  //   registrar.add<MySensor>("sensor.my_sensor", "What it does, in one line");
  // A T constructible from (const ComponentArgs&, const Registry&) gets the registry it is
  // created through (see RegistryComponentFactory); otherwise T is constructed from the
  // ComponentArgs alone.
  template <typename T>
  void add(std::string name, std::string summary) {
    add_type<T>(std::move(name), std::move(summary), declared_params<T>(), std::nullopt);
  }
  template <typename T, typename S>
  requires std::convertible_to<S, std::optional<Stage>>
  void add(std::string name, std::string summary, S stage) {
    add_type<T>(std::move(name), std::move(summary), declared_params<T>(), std::optional<Stage>(stage));
  }

  // A component type whose schema is given here, for a T that declares no params()
  // (the older style, kept for plugins built outside this tree). A T that declares
  // params() is refused at compile time: its schema has one place.
  template <typename T>
  void add(std::string name, std::string summary, std::vector<ParamSpec> params,
           std::optional<Stage> stage = std::nullopt) {
    static_assert(!DeclaresParams<T>,
                  "PluginRegistrar::add<T>(name, summary, params, ...): T declares static params(), so its "
                  "parameters are declared twice; register it with add<T>(name, summary) or "
                  "add<T>(name, summary, stage), which use T::params()");
    add_type<T>(std::move(name), std::move(summary), std::move(params), stage);
  }

  // An extension for a system (systems wrap this in a typed helper, e.g.
  // perception_system::add_percept_kind(registrar, "percept.pressure", summary, builder)).
  void add_extension(ExtensionInfo info);

  [[nodiscard]] std::vector<TypeInfo>& types() { return types_; }
  [[nodiscard]] std::vector<ExtensionInfo>& extensions() { return extensions_; }

 private:
  template <typename T>
  static std::vector<ParamSpec> declared_params() {
    if constexpr (DeclaresParams<T>) {
      static_assert(std::is_convertible_v<decltype(T::params()), std::vector<ParamSpec>>,
                    "T::params() must return std::vector<ParamSpec>");
      return T::params();
    } else {
      return {};
    }
  }

  template <typename T>
  void add_type(std::string name, std::string summary, std::vector<ParamSpec> params, std::optional<Stage> stage) {
    TypeInfo info{std::move(name), std::move(summary), stage, std::move(params), nullptr};
    if constexpr (std::is_constructible_v<T, const ComponentArgs&, const Registry&>) {
      info.factory_with_registry = [](const ComponentArgs& args,
                                      const Registry& registry) -> std::unique_ptr<Component> {
        return std::make_unique<T>(args, registry);
      };
    } else {
      info.factory = [](const ComponentArgs& args) -> std::unique_ptr<Component> { return std::make_unique<T>(args); };
    }
    add(std::move(info));
  }

  std::vector<TypeInfo> types_;
  std::vector<ExtensionInfo> extensions_;
};

// Where a type came from.
struct PluginInfo {
  std::string name;
  std::string version;
  std::string path;  // empty for types built into the core
  std::string compiler;
  std::string selfsim_version;
  std::vector<std::string> types;
  std::vector<std::string> extensions = {};  // their names, e.g. "percept.pressure"
};

struct RegisteredType {
  // First, so it is destroyed last: `info.factory` is code inside the library.
  std::shared_ptr<const Library> library;
  TypeInfo info;
  PluginInfo plugin;
};

struct RegisteredExtension {
  // First, so it is destroyed last: `info.factory` is code inside the library.
  std::shared_ptr<const Library> library;
  ExtensionInfo info;
  PluginInfo plugin;
};

class Registry {
 public:
  Registry() = default;
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  // Adds all of `types` and `extensions` or none: throws selfsim::Error (registry
  // unchanged) on a bad name, or a name that exists already as a type or an extension,
  // naming the plugin and the name.
  void commit(PluginInfo plugin, std::shared_ptr<const Library> library, std::vector<TypeInfo> types,
              std::vector<ExtensionInfo> extensions = {});

  [[nodiscard]] std::shared_ptr<const RegisteredType> find(const std::string& type) const;
  [[nodiscard]] std::vector<std::shared_ptr<const RegisteredType>> types() const;  // sorted by name
  [[nodiscard]] std::vector<std::string> type_names() const;
  [[nodiscard]] std::vector<PluginInfo> plugins() const;
  [[nodiscard]] std::optional<PluginInfo> find_plugin(const std::string& name) const;
  [[nodiscard]] std::size_t size() const;  // the number of component types

  // Extensions by their full name, "percept.pressure"; all of them, or those of one point
  // ("percept kind"), sorted by name.
  [[nodiscard]] std::shared_ptr<const RegisteredExtension> find_extension(const std::string& name) const;
  [[nodiscard]] std::vector<std::shared_ptr<const RegisteredExtension>> extensions() const;
  [[nodiscard]] std::vector<std::shared_ptr<const RegisteredExtension>> extensions(const std::string& point) const;
  [[nodiscard]] std::vector<std::string> extension_names() const;

  // Makes a component; the result keeps its plugin loaded. Throws selfsim::Error naming the
  // component, its type and plugin if the type is unknown or the factory throws.
  [[nodiscard]] std::shared_ptr<Component> create(const ComponentArgs& args) const;

 private:
  mutable std::shared_mutex mutex_;
  std::vector<std::shared_ptr<const RegisteredType>> types_;
  std::vector<std::shared_ptr<const RegisteredExtension>> extensions_;
  std::vector<PluginInfo> plugins_;
};

}  // namespace selfsim
