// Test support: the events of one type from what a run published.
#pragma once

#include <string>
#include <vector>

#include "selfsim/events/event.hpp"

namespace selfsim::test_support {

// The events of `type`, in the order they were published.
inline std::vector<Event> of_type(const std::vector<Event>& events, const std::string& type) {
  std::vector<Event> out;
  for (const auto& e : events) {
    if (e.type == type) out.push_back(e);
  }
  return out;
}

}  // namespace selfsim::test_support
