// DtwMatcher (`dtw`): open-end dynamic time warping of the growing chunk against every one
// of the robot's own trajectories, with a posterior over movements every observation.
//
// Why it beats the Movement Axis Model: the axis model forgets the order of the samples
// and sees only a summary of the whole chunk, so early in a motion every movement that
// starts the same way looks alike and the votes cast then are noise; a reach and its
// return have the same axis. Warping compares the chunk sample by sample with the prefix of
// each trajectory it best aligns with, so a third of a push already looks like the first
// third of a push (and not like a point), and the posterior says how sure that is.
//
// Each trajectory is resampled to template_points points. Every observation adds one
// column: D(i, j) = c(i, j) + min(D(i-1, j), D(i-1, j-1), D(i-1, j-2)), so D(i, j) / i is
// the mean cost along the best alignment of the chunk's i samples with the template's
// first j + 1 points. The cost of a sample against a template point sums, per effector:
//   shape  the distance between their displacements since the start of the chunk and of
//          the template: a person seen through a body map stands a little off the robot's
//          own pose everywhere, and reaches from there;
//   place  place_weight times how far their positions are apart beyond place_tolerance:
//          where a motion goes counts, but not the few centimetres a body map puts a
//          person's hand off the robot's;
// each weighted by how much the template moves that effector relative to the one it moves
// most, never below idle_weight (1 by default: every effector counts fully; lower, a
// person who leans while pressing is forgiven the head, and a nod the hands).
//
// A movement's score is its best model's mean cost; the posterior is a softmax of
// -score / cost_scale over the movements and "none" (scored unknown_cost). A match is
// declared early when a movement's posterior reaches `confidence` after
// min_dtw_observations; at the pause, the chunk must have reached its template's last
// fifth, and the best of the movements and "none" is the verdict. Models worse than the
// best by more than `beam` are dropped for the rest of the chunk.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

#include "selfsim/matching/matcher.hpp"
#include "selfsim/matching/movement_axis_matcher.hpp"

namespace selfsim::matching {

class DtwMatcher final : public Matcher {
 public:
  DtwMatcher(std::shared_ptr<const OwnMovements> movements, const MatcherOptions& options);

  [[nodiscard]] std::string name() const override { return "dtw"; }
  [[nodiscard]] const OwnMovements& repertoire() const override { return *movements_; }
  void begin(double time) override;
  void add(const EffectorSample& sample) override;
  MatchState observe(double time) override;
  MatchState finish(double time) override;
  [[nodiscard]] std::vector<std::pair<std::string, double>> scores() const override;

 private:
  // Scores every key (and none, last) from each alive part's best column entry from
  // `first` on, and the posterior; `state` gets the leader (`count`: an observation it led).
  void score(std::size_t first, MatchState& state, bool count);

  // Part p's next column from its last one (`first`: at the chunk's first sample), with the
  // latest sample's cost against each template point (`moved`: the chunk's displacements);
  // returns its minimum.
  double advance(std::size_t p, bool first, const std::array<float, 3 * kEffectorCount>& moved);

  std::shared_ptr<const OwnMovements> movements_;
  MatcherOptions options_;
  PartKeys keys_;
  std::size_t points_;
  std::size_t stride_;  // points_ rounded up to a multiple of 4
  // Per part, 9 rows (x, y, z of each effector) of stride_ displacements from the first
  // point (single precision, a row per coordinate, so that the cost runs over the points).
  std::vector<float> templates_;
  std::vector<Eigen::Vector3d> starts_;  // per part and effector: the first point
  std::vector<float> weights_;           // per part and effector
  std::vector<char> still_;              // per part and effector: the template does not move it
  EffectorSample origin_;
  bool have_origin_ = false;
  // Per part, 2 + stride_ entries: two always infinite (what j - 1 and j - 2 reach before
  // the template's start), then D(i, j), infinite beyond the template's points.
  // (Single precision: a chunk's summed cost keeps a millionth of its mean.)
  std::vector<float> column_, previous_;
  std::vector<double> minimum_;  // per part: its column's minimum
  std::vector<float> initial_;   // stride_ entries: what the first sample reaches (only j = 0)
  std::vector<float> padding_;   // stride_ entries: 0 at the template's points, infinite beyond
  std::vector<char> alive_;
  std::vector<std::size_t> best_part_;  // per key
  std::vector<double> key_score_, posterior_;
  std::vector<std::size_t> led_;  // per key (none last): observations it led
  std::size_t leader_part_ = 0;   // the part with the best mean at the latest observation
  EffectorSample latest_;
  bool fresh_ = false;
  MatchState state_;
};

}  // namespace selfsim::matching
