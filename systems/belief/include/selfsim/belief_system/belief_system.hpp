// BeliefSystem: the set of beliefs (thesis 1.4.2). update() merges this tick's percept
// collections into the beliefs: each collection goes to the allowed belief with the
// lowest total merge cost (pairs taken cheapest first; a belief takes at most one
// collection per sensor per update), unmatched collections create beliefs, and beliefs
// not updated for `cull_after_s` are culled. What changed is reported as BeliefEvents.
// Occlusion: a belief under a hand is not seen, but is still there. A belief that lies
// within `occlusion_radius` (in x, y) of a hand (a belief of class "hand", or a point
// given by set_occluders()) is covered: it is not culled while covered, and is culled
// `cull_after_s` after it was last covered or last updated, whichever is later.
// Deterministic: the same collections in the same order give the same beliefs and ids.
#pragma once

#include <limits>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "selfsim/belief_system/belief.hpp"
#include "selfsim/belief_system/merge_metric.hpp"

namespace selfsim::belief_system {

struct BeliefSystemOptions {
  double cull_after_s = 1.0;      // a belief not updated for this long is culled
  std::size_t history = 64;       // collections kept per belief
  double state_history_s = 30.0;  // seconds of each belief's merged state kept (lit_at, position_at)
  double move_threshold = 0.05;   // metres a belief must move to report a change
  double min_match = 0.5;         // collections whose best percept match is lower are ignored
  // Metres (in x, y) from a hand within which a belief is covered and not culled; 0: none.
  double occlusion_radius = 0.12;
};

// The current state of one belief, as published on the bus.
struct BeliefState {
  std::string id;
  std::string object_class;
  std::optional<Eigen::Vector3d> position;
  std::string colour_name;
  std::optional<bool> lit;
  std::string agent;
  double confidence = 1.0;
  double created_t = 0.0;
  double updated_t = 0.0;
  std::uint64_t updates = 0;
};

struct BeliefEvent {
  enum class Kind { Created, Changed, Culled };
  Kind kind = Kind::Created;
  std::string id;
  // Changed: which of "class", "colour", "lit", "agent", "position" changed.
  std::vector<std::string> changed;
  BeliefState state;  // created, changed: the new state; culled: the last state
};

[[nodiscard]] const char* to_string(BeliefEvent::Kind kind) noexcept;  // "created", "changed", "culled"

// Every belief at one time, in ascending id order (channel "beliefs").
struct BeliefSnapshot {
  double t = 0.0;
  std::vector<BeliefState> beliefs;
  std::uint64_t created = 0;  // totals since the start
  std::uint64_t culled = 0;
  std::uint64_t ignored = 0;  // collections below min_match or not finite

  [[nodiscard]] const BeliefState* find(std::string_view id) const;
};

// The state of a belief, for events and snapshots.
[[nodiscard]] BeliefState state_of(const Belief& belief);

class BeliefSystem {
 public:
  // Default metrics: distance (0.15 m), type compatibility, id hints.
  explicit BeliefSystem(BeliefSystemOptions options = {});
  BeliefSystem(BeliefSystemOptions options, std::vector<std::unique_ptr<MergeMetric>> metrics);
  BeliefSystem(const BeliefSystem&) = delete;
  BeliefSystem& operator=(const BeliefSystem&) = delete;

  // Merges `collections`, then culls at `now`. Appends what happened to `events`.
  void update(std::span<const PerceptCollection> collections, double now, std::vector<BeliefEvent>& events);
  // Culls beliefs last updated (or last covered by a hand) before now - cull_after_s.
  void cull(double now, std::vector<BeliefEvent>& events);
  // Where hands are by other means than beliefs (the person's mapped effectors, in the
  // frame of the beliefs' positions): each covers what lies within occlusion_radius of it,
  // from the next update() or cull() on, until replaced. Empty: none.
  void set_occluders(std::vector<Eigen::Vector3d> points) { occluders_ = std::move(points); }
  [[nodiscard]] const std::vector<Eigen::Vector3d>& occluders() const noexcept { return occluders_; }
  // Whether the belief `id` was covered by a hand at the last update() or cull().
  [[nodiscard]] bool covered(std::string_view id) const;

  [[nodiscard]] const Belief* find(std::string_view id) const;
  // Ascending id order.
  [[nodiscard]] std::vector<const Belief*> beliefs() const;
  [[nodiscard]] std::size_t size() const noexcept { return beliefs_.size(); }
  // Fills `out` (its capacity reused).
  void snapshot(double now, BeliefSnapshot& out) const;
  [[nodiscard]] BeliefSnapshot snapshot(double now) const;
  [[nodiscard]] const BeliefSystemOptions& options() const noexcept { return options_; }
  [[nodiscard]] const std::vector<std::unique_ptr<MergeMetric>>& metrics() const noexcept { return metrics_; }

 private:
  struct Candidate {
    double cost;
    std::size_t collection;
    std::size_t belief;  // index into beliefs_
  };
  [[nodiscard]] std::string new_id(const PerceptCollection& collection);
  [[nodiscard]] double total_cost(const Belief& belief, const PerceptCollection& collection) const;

  BeliefSystemOptions options_;
  std::vector<std::unique_ptr<MergeMetric>> metrics_;
  double gate_radius_ = std::numeric_limits<double>::infinity();
  struct Entry {
    std::unique_ptr<Belief> belief;
    std::optional<Eigen::Vector3d> reported_position;             // where the last "position" change put it
    double covered_t = -std::numeric_limits<double>::infinity();  // last time a hand covered it
    bool covered = false;                                         // at the last cull()
  };
  void mark_covered(double now);
  std::map<std::string, Entry, std::less<>> beliefs_;  // by id
  std::map<std::string, std::uint64_t> next_number_;   // by id stem
  std::uint64_t created_ = 0;
  std::uint64_t culled_ = 0;
  std::uint64_t ignored_ = 0;
  std::vector<Eigen::Vector3d> occluders_;
  // Scratch, kept to avoid allocating per update.
  std::vector<Belief*> order_;
  std::vector<Candidate> candidates_;
  std::vector<std::pair<double, std::size_t>> by_x_;  // placed beliefs by x (a sweep, for the gate)
  std::vector<std::size_t> unplaced_;
  std::vector<Eigen::Vector3d> hands_;  // this cull's occluders
};

}  // namespace selfsim::belief_system
