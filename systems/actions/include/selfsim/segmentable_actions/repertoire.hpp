// The Repertoire: every Condition and Action Segment the loaded action libraries
// provide, and the motion registry built from them. Each action library (a plugin's
// component, or a YAML file) adds one ActionLibrary; adding is all or nothing, and a name
// another library already uses is refused. A library may add segments for another
// library's conditions. Thread-safe: libraries are added off the tick thread while the
// Executive reads on it; what it returns are shared, immutable definitions.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <shared_mutex>
#include <string>
#include <vector>

#include "selfsim/segmentable_actions/action_segment.hpp"
#include "selfsim/segmentable_actions/condition.hpp"
#include "selfsim/segmentable_actions/motion_registry.hpp"

namespace selfsim::segmentable_actions {

struct ActionLibrary {
  std::string name;  // "buttons"
  std::vector<std::shared_ptr<const Condition>> conditions;
  std::vector<std::shared_ptr<const ActionSegment>> segments;
};

class Repertoire {
 public:
  Repertoire() = default;
  Repertoire(const Repertoire&) = delete;
  Repertoire& operator=(const Repertoire&) = delete;

  // Adds a library. Throws SegmentableActionsError (nothing added) on an empty or
  // repeated library name, a null entry, or a condition or segment name already in use,
  // naming the library that has it.
  void add(ActionLibrary library);
  // Removes a library's conditions and segments (and their motions). Returns whether it was there.
  bool remove(const std::string& library);

  [[nodiscard]] std::shared_ptr<const Condition> condition(const std::string& name) const;
  [[nodiscard]] std::shared_ptr<const ActionSegment> segment(const std::string& name) const;
  // The segments a Condition tries, in order: its own list, then every segment whose goal
  // it is, in the order they were added. Unknown names in its list are skipped.
  [[nodiscard]] std::vector<std::shared_ptr<const ActionSegment>> segments_for(const Condition& condition) const;
  // The motion registry's answer: every segment that performs `motion`.
  [[nodiscard]] std::vector<std::shared_ptr<const ActionSegment>> segments_performing(const std::string& motion) const;
  [[nodiscard]] std::vector<std::string> motions() const;

  [[nodiscard]] std::vector<std::string> library_names() const;    // in the order added
  [[nodiscard]] std::vector<std::string> condition_names() const;  // sorted
  [[nodiscard]] std::vector<std::string> segment_names() const;    // sorted
  // Increases with every change, so a reader can tell that something was added.
  [[nodiscard]] std::uint64_t version() const;

  // Names that point nowhere (a goal, precondition or listed segment that no loaded
  // library defines), one sentence each. They may be provided by a library loaded later.
  [[nodiscard]] std::vector<std::string> dangling_names() const;

 private:
  struct Entry {
    std::string library;
    std::uint64_t order = 0;
  };

  mutable std::shared_mutex mutex_;
  std::vector<std::string> libraries_;
  std::map<std::string, std::pair<std::shared_ptr<const Condition>, Entry>, std::less<>> conditions_;
  std::map<std::string, std::pair<std::shared_ptr<const ActionSegment>, Entry>, std::less<>> segments_;
  std::map<std::string, std::vector<std::shared_ptr<const ActionSegment>>, std::less<>> by_goal_;
  MotionRegistry motions_;
  std::uint64_t next_order_ = 0;
  std::uint64_t version_ = 0;
};

}  // namespace selfsim::segmentable_actions
