// Services: objects that the components of one run share, such as the Action System
// that every action library adds to, or the virtual world that the virtual robot,
// human and cameras all live in. Keyed by type and an optional instance name. Owned by
// the Runtime, destroyed after the components and before the plugins' libraries are
// closed. Thread-safe.
//
// Two kinds:
// - declared services: a component provides one (Setup::provide) and others require it
//   (Setup::require, Setup::require_optional). Both are recorded, as the bus records
//   producers and consumers, so a config whose required service nobody provides is
//   refused before the first tick (Services::requirement_errors), by `selfsim validate` too.
//   Their types are matched by mangled name, so one declared in an anonymous namespace is
//   refused (refuse_anonymous_type): two plugins' such types may share a name.
// - caches made on first use (get<T>()), such as robot::RobotModelCache: shared, with no
//   provider component.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#include "selfsim/util/error.hpp"
#include "selfsim/util/type_name.hpp"

namespace selfsim {

// A type's name as people read it: demangled, without "selfsim::" (world::VirtualWorld).
[[nodiscard]] std::string readable_type_name(const std::type_info& type);

// Who provides a service, for the sentence validation gives when no component does
// ("{instance}" stands for the required instance's name). Specialise it next to the
// service's type, e.g.
//   template <> struct ServiceProvidedBy<segmentable_actions::WorldView> {
//     static constexpr const char* text = "world.virtual with world_view: true provides it";
//   };
template <typename T>
struct ServiceProvidedBy {
  static constexpr const char* text = "";
};

class Services;

// What Setup::require gives: the required service, from start() on.
template <typename T>
class Required {
 public:
  Required() = default;
  Required(Services* services, std::string instance, bool optional, std::string component)
      : services_(services), instance_(std::move(instance)), optional_(optional), component_(std::move(component)) {}

  // The service. Once the run is configured (in start() and tick()) a required one is
  // there: the run refused to start otherwise. Not there (a component tested on its own,
  // or a call before its provider was configured): an optional one gives nullptr, a
  // required one throws a selfsim::Error naming the component and the service.
  [[nodiscard]] std::shared_ptr<T> get() const;
  // The service, or nullptr if nobody provides it (yet); never throws.
  [[nodiscard]] std::shared_ptr<T> find() const;

  [[nodiscard]] bool declared() const noexcept { return services_ != nullptr; }
  [[nodiscard]] bool optional() const noexcept { return optional_; }
  [[nodiscard]] const std::string& instance() const noexcept { return instance_; }

 private:
  Services* services_ = nullptr;
  std::string instance_;
  bool optional_ = false;
  std::string component_;
};

class Services {
 public:
  // A service a component provides or requires, as recorded.
  struct Declaration {
    std::string component;       // the component's instance name
    std::string component_type;  // its registered type ("" if unknown)
    std::string type_name;       // the service's mangled type name (equal across plugins)
    std::string readable;        // readable_type_name() of it
    std::string instance;        // the service's instance name ("" for the unnamed one)
    bool optional = false;       // requirements only: the component can do without
    std::string provided_by;     // requirements only: ServiceProvidedBy<T>::text
  };

  Services() = default;
  Services(const Services&) = delete;
  Services& operator=(const Services&) = delete;

  // The shared T named `instance`, default-constructed on first request (a cache).
  template <typename T>
  [[nodiscard]] std::shared_ptr<T> get(const std::string& instance = "") {
    if (in_anonymous_namespace<T>()) refuse_anonymous_type(typeid(T), "a shared cache is asked for");
    std::lock_guard lock(mutex_);
    auto& slot = services_[key<T>(instance)];
    if (!slot) slot = std::make_shared<T>();
    return std::static_pointer_cast<T>(slot);
  }

  // Installs a ready-made T with no provider component (a test standing in for one);
  // refuses a second one.
  template <typename T>
  void put(std::shared_ptr<T> service, const std::string& instance = "") {
    provide<T>(std::move(service), instance, "", "");
  }

  // Installs the T that `component` provides (Setup::provide); refuses a second one.
  template <typename T>
  void provide(std::shared_ptr<T> service, const std::string& instance, const std::string& component,
               const std::string& component_type) {
    if (in_anonymous_namespace<T>()) {
      refuse_anonymous_type(typeid(T), service_use(component, component_type, "provides", instance));
    }
    Declaration d{component, component_type, typeid(T).name(), readable_type_name(typeid(T)), instance};
    std::lock_guard lock(mutex_);
    install(std::move(d), std::move(service));
  }

  // Records that `component` requires (or, optional, would use) the T named `instance`.
  template <typename T>
  void require(const std::string& instance, const std::string& component, const std::string& component_type,
               bool optional) {
    if (in_anonymous_namespace<T>()) {
      refuse_anonymous_type(typeid(T), service_use(component, component_type, "requires", instance));
    }
    Declaration d{component, component_type, typeid(T).name(), readable_type_name(typeid(T)), instance};
    d.optional = optional;
    d.provided_by = ServiceProvidedBy<T>::text;
    std::lock_guard lock(mutex_);
    requirements_.push_back(std::move(d));
  }

  // The shared T named `instance`, or nullptr if nobody made one.
  template <typename T>
  [[nodiscard]] std::shared_ptr<T> find(const std::string& instance = "") const {
    std::lock_guard lock(mutex_);
    auto it = services_.find(key<T>(instance));
    return it == services_.end() ? nullptr : std::static_pointer_cast<T>(it->second);
  }

  // One sentence per required (not optional) service that nothing provides; only
  // `component`'s when one is named.
  [[nodiscard]] std::vector<std::string> requirement_errors(const std::string& component = "") const;
  [[nodiscard]] std::vector<Declaration> providers() const;
  [[nodiscard]] std::vector<Declaration> requirements() const;
  // Drops what a component that will not run declared: its requirements, and the
  // services it provided (a hot-added component that was rejected).
  void forget(const std::string& component);

  void clear();

 private:
  template <typename T>
  static std::pair<std::string, std::string> key(const std::string& instance) {
    return {typeid(T).name(), instance};  // names, not type_info addresses: equal across plugins
  }
  // "component 'a' (sensor.x) provides the service 'tool'", for refuse_anonymous_type.
  [[nodiscard]] static std::string service_use(const std::string& component, const std::string& component_type,
                                               const std::string& verb, const std::string& instance);
  void install(Declaration declaration, std::shared_ptr<void> service);            // mutex_ held
  [[nodiscard]] std::string unmet_sentence(const Declaration& requirement) const;  // mutex_ held

  mutable std::mutex mutex_;
  std::map<std::pair<std::string, std::string>, std::shared_ptr<void>> services_;
  std::vector<Declaration> providers_;  // by components (put() records none)
  std::vector<Declaration> requirements_;
};

template <typename T>
std::shared_ptr<T> Required<T>::find() const {
  return services_ == nullptr ? nullptr : services_->find<T>(instance_);
}

template <typename T>
std::shared_ptr<T> Required<T>::get() const {
  auto service = find();
  if (!service && !optional_) {
    throw Error(
        "component '" + component_ + "' requires the service " + readable_type_name(typeid(T)) +
        (instance_.empty() ? std::string() : " '" + instance_ + "'") +
        (services_ == nullptr ? ", which it never declared (Setup::require)" : ", which no component provides (yet)"));
  }
  return service;
}

}  // namespace selfsim
