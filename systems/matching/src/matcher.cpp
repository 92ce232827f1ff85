#include "selfsim/matching/matcher.hpp"

#include "selfsim/matching/dtw_matcher.hpp"
#include "selfsim/matching/movement_axis_matcher.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim::matching {

const std::vector<std::string>& matcher_kinds() {
  static const std::vector<std::string> kinds{"movement_axis", "dtw"};
  return kinds;
}

std::unique_ptr<Matcher> make_matcher(const std::string& kind, std::shared_ptr<const OwnMovements> movements,
                                      const MatcherOptions& options) {
  if (!movements) throw Error("a matcher needs the robot's own movements");
  if (kind == "movement_axis") return std::make_unique<MovementAxisMatcher>(std::move(movements), options);
  if (kind == "dtw") return std::make_unique<DtwMatcher>(std::move(movements), options);
  throw Error("no matcher kind '" + kind + "' (kinds: movement_axis, dtw)");
}

}  // namespace selfsim::matching
