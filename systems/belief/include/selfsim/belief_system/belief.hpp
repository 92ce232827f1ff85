// Belief: one object in the world as the robot believes it (thesis 1.4.2): its current
// state, a bounded history of the percept collections merged into it (counted in
// collections), and the merged state after each of them over the last state_history_s
// seconds (counted in time), so one can ask "what was this button's state 0.8 s ago,
// when the hand arrived?" and get what the belief itself said then, however many partial
// readings came since.
#pragma once

#include <Eigen/Core>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "selfsim/belief_system/ring_buffer.hpp"
#include "selfsim/perception_system/percept_datum.hpp"

namespace selfsim::belief_system {

using perception_system::PerceptCollection;

class Belief {
 public:
  // A new belief made from its first collection. Throws selfsim::Error for a negative or
  // non-finite state_history_s.
  Belief(std::string id, const PerceptCollection& first, std::size_t history_capacity, double state_history_s = 30.0);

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
  // The belief's merged state at time t: as it was after the newest collection at or
  // before t. Unknown (nullopt) before the belief existed and before the oldest state kept
  // (state_history_s before the newest); lit_at(now) is lit().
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
  // The merged state after each collection, oldest first, spanning state_history_s_.
  struct State {
    double t = 0.0;
    std::optional<Eigen::Vector3d> position;
    std::optional<bool> lit;
  };
  [[nodiscard]] const State* state_at(double t) const;
  double state_history_s_;
  std::deque<State> states_;
};

}  // namespace selfsim::belief_system
