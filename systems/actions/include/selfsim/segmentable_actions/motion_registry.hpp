// The motion registry (thesis 5.1): every Action Segment that performs a motion is
// registered under that motion, so that when the human is seen performing a motion the
// segments that could be what they are doing are found by a lookup. Not thread-safe by
// itself; the Repertoire guards it.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "selfsim/segmentable_actions/action_segment.hpp"

namespace selfsim::segmentable_actions {

class MotionRegistry {
 public:
  // Registers `segment` under each of its motions (in registration order).
  void add(const std::shared_ptr<const ActionSegment>& segment);
  // Unregisters the segment of that name everywhere; returns whether it was registered.
  bool remove(const std::string& segment_name);

  [[nodiscard]] std::vector<std::shared_ptr<const ActionSegment>> performing(const std::string& motion) const;
  [[nodiscard]] std::vector<std::string> motions() const;  // sorted
  [[nodiscard]] std::size_t size() const;                  // registrations

 private:
  std::map<std::string, std::vector<std::shared_ptr<const ActionSegment>>, std::less<>> by_motion_;
};

}  // namespace selfsim::segmentable_actions
