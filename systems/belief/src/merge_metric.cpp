#include "selfsim/belief_system/merge_metric.hpp"

#include <cmath>

namespace selfsim::belief_system {

MergeMetric::~MergeMetric() = default;

DistanceMetric::DistanceMetric(double max_distance) : max_distance_(max_distance) {
  if (!(max_distance > 0.0) || !std::isfinite(max_distance)) {
    throw Error("the distance merge metric needs a positive, finite max_distance");
  }
}

double DistanceMetric::cost(const Belief& belief, const PerceptCollection& collection) const {
  const auto& p = belief.position();
  if (!p && !collection.position) return 0.0;  // neither is placed: distance says nothing
  if (!p || !collection.position) return kNoMerge;
  const double d = (*p - *collection.position).norm();
  return d > max_distance_ ? kNoMerge : d / max_distance_;
}

TypeCompatibilityMetric::TypeCompatibilityMetric(std::vector<std::pair<std::string, std::string>> compatible) {
  for (auto& [a, b] : compatible) {
    pairs_.insert({a, b});
    pairs_.insert({b, a});
  }
}

bool TypeCompatibilityMetric::compatible(const std::string& a, const std::string& b) const {
  return a.empty() || b.empty() || a == b || pairs_.count({a, b}) != 0;
}

double TypeCompatibilityMetric::cost(const Belief& belief, const PerceptCollection& collection) const {
  return compatible(belief.object_class(), collection.object_class) ? 0.0 : kNoMerge;
}

double IdHintMetric::cost(const Belief& belief, const PerceptCollection& collection) const {
  if (belief.id_hint().empty() || collection.id_hint.empty()) return 0.0;
  return belief.id_hint() == collection.id_hint ? 0.0 : kNoMerge;
}

}  // namespace selfsim::belief_system
