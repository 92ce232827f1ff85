// The parameter schema of a component type: each parameter's name, type, default,
// range and one-line doc. `selfsim plugins --describe` prints it and the config loader
// checks every component's parameters against it before anything starts.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace selfsim {

enum class ParamType {
  Bool,
  Int,     // 64-bit signed
  Double,  // integers are accepted
  String,
  Path,        // a string; relative paths resolve against the config file's folder
  Vec3,        // three numbers: [x, y, z]
  StringList,  // a sequence of strings
  Json,        // any nested YAML value, handed over as JSON
};

[[nodiscard]] const char* to_string(ParamType type);

using ParamValue =
    std::variant<bool, std::int64_t, double, std::string, Eigen::Vector3d, std::vector<std::string>, nlohmann::json>;

// A value as JSON (for --json output and the event log).
[[nodiscard]] nlohmann::json to_json(const ParamValue& value);
// A value as it would be written in a config.
[[nodiscard]] std::string to_display_string(const ParamValue& value);

// One parameter of a component type. Build with the named constructors:
//   ParamSpec::Double("rate_hz", 10.0, "How often to publish").range(0.1, 1000)
//   ParamSpec::String("channel", "signal", "Bus channel to publish on")
//   ParamSpec::Path("model", "URDF of the robot").required()
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Double;
  std::optional<ParamValue> default_value;  // none: the parameter is required
  std::optional<double> min;                // numeric types: inclusive bounds
  std::optional<double> max;
  std::vector<std::string> choices;  // String: the allowed values, if not empty
  std::string doc;

  static ParamSpec Bool(std::string name, bool default_value, std::string doc);
  static ParamSpec Int(std::string name, std::int64_t default_value, std::string doc);
  static ParamSpec Double(std::string name, double default_value, std::string doc);
  static ParamSpec String(std::string name, std::string default_value, std::string doc);
  static ParamSpec Path(std::string name, std::string default_value, std::string doc);
  static ParamSpec Vec3(std::string name, Eigen::Vector3d default_value, std::string doc);
  static ParamSpec StringList(std::string name, std::vector<std::string> default_value, std::string doc);
  static ParamSpec Json(std::string name, nlohmann::json default_value, std::string doc);

  ParamSpec& range(double lo, double hi);
  ParamSpec& at_least(double lo);
  ParamSpec& one_of(std::vector<std::string> allowed);
  ParamSpec& required();  // drops the default

  [[nodiscard]] bool is_required() const { return !default_value.has_value(); }
  // "[0.1, 1000]", ">= 0", "one of a|b" or "" when unconstrained.
  [[nodiscard]] std::string range_text() const;
};

}  // namespace selfsim
