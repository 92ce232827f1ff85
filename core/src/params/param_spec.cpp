#include "selfsim/params/param_spec.hpp"

#include <sstream>

#include "selfsim/params/params.hpp"

namespace selfsim {

const char* to_string(ParamType type) {
  switch (type) {
    case ParamType::Bool:
      return "bool";
    case ParamType::Int:
      return "int";
    case ParamType::Double:
      return "double";
    case ParamType::String:
      return "string";
    case ParamType::Path:
      return "path";
    case ParamType::Vec3:
      return "vec3";
    case ParamType::StringList:
      return "string list";
    case ParamType::Json:
      return "yaml";
  }
  return "?";
}

nlohmann::json to_json(const ParamValue& value) {
  return std::visit(
      [](const auto& v) -> nlohmann::json {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
          return nlohmann::json::array({v.x(), v.y(), v.z()});
        } else {
          return nlohmann::json(v);
        }
      },
      value);
}

std::string to_display_string(const ParamValue& value) {
  if (const auto* s = std::get_if<std::string>(&value)) return "\"" + *s + "\"";
  return to_json(value).dump();
}

namespace {
ParamSpec make(std::string name, ParamType type, ParamValue value, std::string doc) {
  ParamSpec spec;
  spec.name = std::move(name);
  spec.type = type;
  spec.default_value = std::move(value);
  spec.doc = std::move(doc);
  return spec;
}

std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}
}  // namespace

ParamSpec ParamSpec::Bool(std::string name, bool v, std::string doc) {
  return make(std::move(name), ParamType::Bool, v, std::move(doc));
}
ParamSpec ParamSpec::Int(std::string name, std::int64_t v, std::string doc) {
  return make(std::move(name), ParamType::Int, v, std::move(doc));
}
ParamSpec ParamSpec::Double(std::string name, double v, std::string doc) {
  return make(std::move(name), ParamType::Double, v, std::move(doc));
}
ParamSpec ParamSpec::String(std::string name, std::string v, std::string doc) {
  return make(std::move(name), ParamType::String, std::move(v), std::move(doc));
}
ParamSpec ParamSpec::Path(std::string name, std::string v, std::string doc) {
  return make(std::move(name), ParamType::Path, std::move(v), std::move(doc));
}
ParamSpec ParamSpec::Vec3(std::string name, Eigen::Vector3d v, std::string doc) {
  return make(std::move(name), ParamType::Vec3, v, std::move(doc));
}
ParamSpec ParamSpec::StringList(std::string name, std::vector<std::string> v, std::string doc) {
  return make(std::move(name), ParamType::StringList, std::move(v), std::move(doc));
}
ParamSpec ParamSpec::Json(std::string name, nlohmann::json v, std::string doc) {
  return make(std::move(name), ParamType::Json, std::move(v), std::move(doc));
}

ParamSpec& ParamSpec::range(double lo, double hi) {
  min = lo;
  max = hi;
  return *this;
}
ParamSpec& ParamSpec::at_least(double lo) {
  min = lo;
  return *this;
}
ParamSpec& ParamSpec::one_of(std::vector<std::string> allowed) {
  choices = std::move(allowed);
  return *this;
}
ParamSpec& ParamSpec::required() {
  default_value.reset();
  return *this;
}

std::string ParamSpec::range_text() const {
  if (!choices.empty()) {
    std::string out = "one of ";
    for (std::size_t i = 0; i < choices.size(); ++i) out += (i ? "|" : "") + choices[i];
    return out;
  }
  if (min && max) return "[" + number_text(*min) + ", " + number_text(*max) + "]";
  if (min) return ">= " + number_text(*min);
  if (max) return "<= " + number_text(*max);
  return "";
}

const ParamValue& Params::at(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw Error("no parameter named '" + name + "'");
  return it->second;
}

nlohmann::json Params::to_json() const {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, value] : values_) out[name] = selfsim::to_json(value);
  return out;
}

}  // namespace selfsim
