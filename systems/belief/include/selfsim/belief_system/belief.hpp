// Belief: one object in the world as the robot believes it (thesis 1.4.2): its current
// state and a bounded time history of the percept collections merged into it, so one can
// ask "what was this button's state 0.8 s ago, when the hand arrived?".
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "selfsim/belief_system/ring_buffer.hpp"
#include "selfsim/perception_system/percept_datum.hpp"

namespace selfsim::belief_system {

using perception_system::PerceptCollection;

class Belief {
 public:
  // A new belief made from its first collection.
  Belief(std::string id, const PerceptCollection& first, std::size_t history_capacity);

  // Merges a collection: appends it to the history and updates the current state (a
  // field the collection leaves empty keeps its value). Collections older than the
  // newest in the history are refused (returns false).
  bool update(const PerceptCollection& collection);

  [[nodiscard]] const std::string& id() const noexcept { return id_; }
  [[nodiscard]] const std::string& object_class() const noexcept { return object_class_; }
  [[nodiscard]] const std::optional<Eigen::Vector3d>& position() const noexcept { return position_; }
  [[nodiscard]] const std::string& colour_name() const noexcept { return colour_name_; }
  [[nodiscard]] const std::optional<bool>& lit() const noexcept { return lit_; }
  [[nodiscard]] const std::string& agent() const noexcept { return agent_; }
  [[nodiscard]] const std::string& id_hint() const noexcept { return id_hint_; }
  [[nodiscard]] double confidence() const noexcept { return confidence_; }
  [[nodiscard]] double created_t() const noexcept { return created_t_; }
  [[nodiscard]] double updated_t() const noexcept { return updated_t_; }
  [[nodiscard]] std::uint64_t updates() const noexcept { return updates_; }
  // The sensors that have updated it, sorted.
  [[nodiscard]] const std::vector<std::string>& sensors() const noexcept { return sensors_; }

  [[nodiscard]] const RingBuffer<PerceptCollection>& history() const noexcept { return history_; }
  // The collection in effect at time t: the newest one with collection.t <= t; nullptr
  // when t precedes the oldest kept collection.
  [[nodiscard]] const PerceptCollection* at(double t) const;
  // Every kept collection with t0 <= collection.t <= t1, oldest first.
  [[nodiscard]] std::vector<const PerceptCollection*> between(double t0, double t1) const;
  // The lit state at time t (the newest collection at or before t that carried one).
  [[nodiscard]] std::optional<bool> lit_at(double t) const;
  [[nodiscard]] std::optional<Eigen::Vector3d> position_at(double t) const;

 private:
  std::string id_;
  std::string object_class_;
  std::optional<Eigen::Vector3d> position_;
  std::string colour_name_;
  std::optional<bool> lit_;
  std::string agent_;
  std::string id_hint_;
  double confidence_ = 1.0;
  double created_t_ = 0.0;
  double updated_t_ = 0.0;
  std::uint64_t updates_ = 0;
  std::vector<std::string> sensors_;
  RingBuffer<PerceptCollection> history_;
};

}  // namespace selfsim::belief_system
