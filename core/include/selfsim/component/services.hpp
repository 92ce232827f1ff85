// Services: objects that the components of one run share, such as the Action System
// that every action library adds to, or the virtual world that the virtual robot,
// human and cameras all live in. Keyed by type and an optional instance name; made on
// first request. Owned by the Runtime, destroyed after the components and before the
// plugins' libraries are closed. Thread-safe.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <typeinfo>
#include <utility>

#include "selfsim/util/error.hpp"

namespace selfsim {

class Services {
 public:
  Services() = default;
  Services(const Services&) = delete;
  Services& operator=(const Services&) = delete;

  // The shared T named `instance`, default-constructed on first request.
  template <typename T>
  [[nodiscard]] std::shared_ptr<T> get(const std::string& instance = "") {
    std::lock_guard lock(mutex_);
    auto& slot = services_[key<T>(instance)];
    if (!slot) slot = std::make_shared<T>();
    return std::static_pointer_cast<T>(slot);
  }

  // Installs a ready-made T (for example built from parameters); refuses a second one.
  template <typename T>
  void put(std::shared_ptr<T> service, const std::string& instance = "") {
    std::lock_guard lock(mutex_);
    auto& slot = services_[key<T>(instance)];
    if (slot) throw Error("a shared " + std::string(typeid(T).name()) + " named '" + instance + "' already exists");
    slot = std::move(service);
  }

  // The shared T named `instance`, or nullptr if nobody made one.
  template <typename T>
  [[nodiscard]] std::shared_ptr<T> find(const std::string& instance = "") const {
    std::lock_guard lock(mutex_);
    auto it = services_.find(key<T>(instance));
    return it == services_.end() ? nullptr : std::static_pointer_cast<T>(it->second);
  }

  void clear() {
    std::lock_guard lock(mutex_);
    services_.clear();
  }

 private:
  template <typename T>
  static std::pair<std::string, std::string> key(const std::string& instance) {
    return {typeid(T).name(), instance};  // names, not type_info addresses: equal across plugins
  }

  mutable std::mutex mutex_;
  std::map<std::pair<std::string, std::string>, std::shared_ptr<void>> services_;
};

}  // namespace selfsim
