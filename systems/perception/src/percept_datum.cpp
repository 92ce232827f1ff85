#include "selfsim/perception_system/percept_datum.hpp"

#include <algorithm>

namespace selfsim::perception_system {

const char* to_string(Modality modality) noexcept {
  switch (modality) {
    case Modality::Visual:
      return "visual";
    case Modality::Mocap:
      return "mocap";
    case Modality::Face:
      return "face";
    case Modality::Auditory:
      return "auditory";
    case Modality::Other:
      return "other";
  }
  return "other";
}

std::optional<Modality> modality_from_string(std::string_view name) noexcept {
  for (Modality m : {Modality::Visual, Modality::Mocap, Modality::Face, Modality::Auditory, Modality::Other}) {
    if (name == to_string(m)) return m;
  }
  return std::nullopt;
}

double PerceptCollection::match(std::string_view percept) const noexcept {
  for (const auto& e : evaluations) {
    if (e.percept == percept) return e.match;
  }
  return 0.0;
}

double PerceptCollection::best_match() const noexcept {
  double best = 0.0;
  for (const auto& e : evaluations) best = std::max(best, e.match);
  return best;
}

}  // namespace selfsim::perception_system
