// Merge metrics: how the Belief System decides which belief a new collection refers to
// (thesis 1.4.2). Each metric gives a cost of merging a collection into a belief: 0 is a
// perfect fit, larger is worse, infinity forbids the merge. The system adds the costs of
// its metrics and merges each collection into the cheapest allowed belief.
//
//   DistanceMetric        distance / max_distance; infinity beyond max_distance, or when
//                         only one of the two has a position
//   TypeCompatibilityMetric  infinity when both have a class and the classes are not
//                         compatible (equal, or paired in the table); two readings close
//                         together but of different classes stay two beliefs
//   IdHintMetric          infinity when both carry sensor track ids and they differ
#pragma once

#include <limits>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "selfsim/belief_system/belief.hpp"

namespace selfsim::belief_system {

inline constexpr double kNoMerge = std::numeric_limits<double>::infinity();

class MergeMetric {
 public:
  MergeMetric() = default;
  MergeMetric(const MergeMetric&) = delete;
  MergeMetric& operator=(const MergeMetric&) = delete;
  virtual ~MergeMetric();

  [[nodiscard]] virtual std::string name() const = 0;
  // The cost of merging `collection` into `belief`, >= 0, or kNoMerge.
  [[nodiscard]] virtual double cost(const Belief& belief, const PerceptCollection& collection) const = 0;
  // A distance beyond which this metric never allows a merge of two positioned things
  // (lets the system skip far pairs without asking); infinity when it has none.
  [[nodiscard]] virtual double gate_radius() const { return std::numeric_limits<double>::infinity(); }
};

class DistanceMetric final : public MergeMetric {
 public:
  explicit DistanceMetric(double max_distance);
  [[nodiscard]] std::string name() const override { return "distance"; }
  [[nodiscard]] double cost(const Belief& belief, const PerceptCollection& collection) const override;
  [[nodiscard]] double gate_radius() const override { return max_distance_; }

 private:
  double max_distance_;
};

class TypeCompatibilityMetric final : public MergeMetric {
 public:
  // `compatible`: unordered pairs of distinct classes that may still merge.
  explicit TypeCompatibilityMetric(std::vector<std::pair<std::string, std::string>> compatible = {});
  [[nodiscard]] std::string name() const override { return "type"; }
  [[nodiscard]] double cost(const Belief& belief, const PerceptCollection& collection) const override;
  [[nodiscard]] bool compatible(const std::string& a, const std::string& b) const;

 private:
  std::set<std::pair<std::string, std::string>> pairs_;
};

class IdHintMetric final : public MergeMetric {
 public:
  [[nodiscard]] std::string name() const override { return "id_hint"; }
  [[nodiscard]] double cost(const Belief& belief, const PerceptCollection& collection) const override;
};

}  // namespace selfsim::belief_system
