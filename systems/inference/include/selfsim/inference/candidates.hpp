// From a recognised motion to candidate actions (thesis 5.1): the Action Segments the
// motion registry lists for the motion, kept when their context generator module finds a
// valid context from the person's perspective, in the world as it was when the motion
// ended (the button's state and position when the hand arrived, not now). Survivors are
// ranked by how well their context fits: the nearest object to the person's hand first,
// ties by segment name, so a press on red is unlock_button(red) before push_button(blue).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "selfsim/segmentable_actions/repertoire.hpp"
#include "selfsim/segmentable_actions/world_view.hpp"

namespace selfsim::inference {

struct Candidate {
  std::shared_ptr<const segmentable_actions::ActionSegment> segment;
  segmentable_actions::FoundContext context;
};

// A segment of the motion whose context did not fit, and why.
struct Rejected {
  std::string segment;
  std::string reason;  // "no lock within 0.15 m of the human's hand"
};

struct CandidateSearch {
  std::string motion;
  std::vector<Candidate> candidates;  // best fit first
  std::vector<Rejected> rejected;     // in registry order
  [[nodiscard]] bool empty() const noexcept { return candidates.empty(); }
};

// Every segment performing `motion`, judged from `agent`'s perspective in `world`.
[[nodiscard]] CandidateSearch find_candidates(const segmentable_actions::Repertoire& repertoire,
                                              const std::string& motion, const segmentable_actions::WorldView& world,
                                              segmentable_actions::Agent agent = segmentable_actions::Agent::Human);

}  // namespace selfsim::inference
