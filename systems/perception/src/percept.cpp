#include "selfsim/perception_system/percept.hpp"

#include <cmath>

#include "selfsim/util/nearest.hpp"

namespace selfsim::perception_system {

Percept::~Percept() = default;

PerceptParams::PerceptParams(nlohmann::json values, std::map<std::string, SourceLocation> where, SourceLocation node)
    : values_(std::move(values)), where_(std::move(where)), node_(std::move(node)) {
  if (!values_.is_object()) values_ = nlohmann::json::object();
}

const nlohmann::json* PerceptParams::find(const std::string& key) const {
  used_.insert(key);
  auto it = values_.find(key);
  return it == values_.end() ? nullptr : &*it;
}

bool PerceptParams::has(const std::string& key) const { return find(key) != nullptr; }

void PerceptParams::fail(const std::string& key, const std::string& message) const {
  auto it = where_.find(key);
  throw InputError(it == where_.end() ? node_ : it->second, message);
}

double PerceptParams::number(const std::string& key, double fallback) const {
  const nlohmann::json* v = find(key);
  if (!v) return fallback;
  if (!v->is_number()) fail(key, "'" + key + "' must be a number, not " + v->dump());
  const double d = v->get<double>();
  if (!std::isfinite(d)) fail(key, "'" + key + "' must be finite");
  return d;
}

std::string PerceptParams::text(const std::string& key, const std::string& fallback) const {
  const nlohmann::json* v = find(key);
  if (!v) return fallback;
  if (!v->is_string()) fail(key, "'" + key + "' must be a string, not " + v->dump());
  return v->get<std::string>();
}

bool PerceptParams::flag(const std::string& key, bool fallback) const {
  const nlohmann::json* v = find(key);
  if (!v) return fallback;
  if (!v->is_boolean()) fail(key, "'" + key + "' must be true or false, not " + v->dump());
  return v->get<bool>();
}

std::pair<double, double> PerceptParams::interval(const std::string& key, std::pair<double, double> fallback) const {
  const nlohmann::json* v = find(key);
  if (!v) return fallback;
  if (!v->is_array() || v->size() != 2 || !(*v)[0].is_number() || !(*v)[1].is_number()) {
    fail(key, "'" + key + "' must be two numbers [lo, hi], not " + v->dump());
  }
  return {(*v)[0].get<double>(), (*v)[1].get<double>()};
}

Eigen::Vector3d PerceptParams::vec3(const std::string& key, const Eigen::Vector3d& fallback) const {
  const nlohmann::json* v = find(key);
  if (!v) return fallback;
  if (!v->is_array() || v->size() != 3 || !(*v)[0].is_number() || !(*v)[1].is_number() || !(*v)[2].is_number()) {
    fail(key, "'" + key + "' must be three numbers [x, y, z], not " + v->dump());
  }
  return {(*v)[0].get<double>(), (*v)[1].get<double>(), (*v)[2].get<double>()};
}

void PerceptParams::check_all_used() const {
  std::vector<std::string> known(used_.begin(), used_.end());
  for (const auto& [key, value] : values_.items()) {
    if (used_.count(key)) continue;
    std::string message = "unknown parameter '" + key + "'";
    if (auto near = nearest_name(key, known))
      message += "; did you mean '" + *near + "'?";
    else if (!known.empty()) {
      message += "; this kind takes ";
      for (std::size_t i = 0; i < known.size(); ++i) message += (i ? ", " : "") + known[i];
    } else {
      message += "; this kind takes no parameters";
    }
    fail(key, message);
  }
}

}  // namespace selfsim::perception_system
