// MovementAxisMatcher (`movement_axis`, thesis 3.2.5): every observation, the chunk so far
// is summarised as a Movement Axis Model and the movement whose model (any of its parts or
// runs of parts, at any blend) is closest gets one vote; "none" gets it when even the
// closest is farther than max_distance. A 2/3 majority after at least 20 observations
// declares a match; a chunk that ends without one is "not one of mine".
#pragma once

#include <memory>
#include <vector>

#include "selfsim/matching/matcher.hpp"
#include "selfsim/matching/movement_axis.hpp"

namespace selfsim::matching {

// The key a matcher votes on: one movement, over all its parts, runs and blends.
struct PartKeys {
  explicit PartKeys(const OwnMovements& movements);
  std::vector<std::size_t> key_of_part;  // parts() index -> key
  std::vector<std::size_t> first_part;   // key -> its first part
  [[nodiscard]] std::size_t count() const noexcept { return first_part.size(); }
};

class MovementAxisMatcher final : public Matcher {
 public:
  MovementAxisMatcher(std::shared_ptr<const OwnMovements> movements, const MatcherOptions& options);

  [[nodiscard]] std::string name() const override { return "movement_axis"; }
  [[nodiscard]] const OwnMovements& repertoire() const override { return *movements_; }
  void begin(double time) override;
  void add(const EffectorSample& sample) override;
  MatchState observe(double time) override;
  MatchState finish(double time) override;
  [[nodiscard]] std::vector<std::pair<std::string, double>> scores() const override;

  [[nodiscard]] const std::vector<MovementAxisModel>& models() const noexcept { return models_; }

 private:
  void lead(MatchState& state) const;

  std::shared_ptr<const OwnMovements> movements_;
  MatcherOptions options_;
  PartKeys keys_;
  std::vector<MovementAxisModel> models_;
  MovementAxisBuilder builder_;
  std::vector<std::size_t> votes_;         // per key, and "none" last
  std::vector<std::size_t> nearest_part_;  // per key: its part closest at the latest vote for it
  // The chunk's model at the latest observation (scores() measures each key's closest
  // model from it on demand), if there was one.
  MovementAxisModel observed_;
  bool has_observed_ = false;
  MatchState state_;
};

}  // namespace selfsim::matching
