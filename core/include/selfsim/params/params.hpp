// The checked parameter values of one component: every declared parameter is present
// (from the config or its default) and has its declared type and range.
#pragma once

#include <map>
#include <string>

#include "selfsim/params/param_spec.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim {

class Params {
 public:
  Params() = default;

  void set(const std::string& name, ParamValue value) { values_[name] = std::move(value); }
  [[nodiscard]] bool contains(const std::string& name) const { return values_.count(name) != 0; }
  [[nodiscard]] const ParamValue& at(const std::string& name) const;

  // Typed access; throws selfsim::Error naming the parameter on a missing name or wrong type.
  template <typename T>
  [[nodiscard]] const T& get(const std::string& name) const {
    const ParamValue& value = at(name);
    if (const T* typed = std::get_if<T>(&value)) return *typed;
    throw Error("parameter '" + name + "' is not of the requested type");
  }
  [[nodiscard]] bool get_bool(const std::string& name) const { return get<bool>(name); }
  [[nodiscard]] std::int64_t get_int(const std::string& name) const { return get<std::int64_t>(name); }
  [[nodiscard]] double get_double(const std::string& name) const { return get<double>(name); }
  [[nodiscard]] const std::string& get_string(const std::string& name) const { return get<std::string>(name); }
  [[nodiscard]] const Eigen::Vector3d& get_vec3(const std::string& name) const { return get<Eigen::Vector3d>(name); }
  [[nodiscard]] const std::vector<std::string>& get_string_list(const std::string& name) const {
    return get<std::vector<std::string>>(name);
  }
  [[nodiscard]] const nlohmann::json& get_json(const std::string& name) const { return get<nlohmann::json>(name); }

  [[nodiscard]] const std::map<std::string, ParamValue>& values() const { return values_; }
  [[nodiscard]] nlohmann::json to_json() const;

 private:
  std::map<std::string, ParamValue> values_;
};

}  // namespace selfsim
