#include "selfsim/inference/candidates.hpp"

#include <algorithm>

namespace selfsim::inference {

namespace sa = segmentable_actions;

CandidateSearch find_candidates(const sa::Repertoire& repertoire, const std::string& motion, const sa::WorldView& world,
                                sa::Agent agent) {
  CandidateSearch search;
  search.motion = motion;
  for (const auto& segment : repertoire.segments_performing(motion)) {
    const auto& generator = segment->context_generator();
    if (!generator) {
      search.rejected.push_back({segment->name(), "it has no context generator, so it is never inferred"});
      continue;
    }
    if (!world.agent(agent)) {
      search.rejected.push_back({segment->name(), std::string("the ") + sa::to_string(agent) + " is not perceived"});
      continue;
    }
    std::optional<sa::FoundContext> found = generator->generate(world, agent);
    if (!found) {
      search.rejected.push_back({segment->name(), "no context (" + generator->describe() + ") from the " +
                                                      sa::to_string(agent) + "'s perspective"});
      continue;
    }
    search.candidates.push_back({segment, std::move(*found)});
  }
  std::stable_sort(search.candidates.begin(), search.candidates.end(), [](const Candidate& a, const Candidate& b) {
    if (a.context.distance != b.context.distance) return a.context.distance < b.context.distance;
    return a.segment->name() < b.segment->name();
  });
  return search;
}

}  // namespace selfsim::inference
