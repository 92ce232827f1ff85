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
// column: D(i, j) = c(i, j) + min(D(i-1, j), D(i-1, j-1), D(i-1, j-2)), c the summed
// distance of the three effectors' displacements since the start of the chunk and of the
// template (m), so D(i, j) / i is the mean distance along the best alignment of the
// chunk's i samples with the template's first j + 1 points. Displacements, because a
// person seen through a body map stands a little off the robot's own pose everywhere;
// where the chunk started counts too, as start_weight times the summed distance of the
// effectors' start positions. A part's score is its best such mean plus that start term;
// a movement's, its best part's; the posterior is a softmax of -score / cost_scale
// over the movements and "none" (scored unknown_cost). A match is declared early when a
// movement's posterior reaches `confidence` after min_dtw_observations; at the pause, the
// chunk must have reached its template's last fifth, and the best of the movements and
// "none" is the verdict. Templates worse than the best by more than `beam` are dropped.
#pragma once

#include <Eigen/Core>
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

 private:
  // Scores every key (and none, last) from each alive part's best column entry from
  // `first` on; returns the posterior's leader.
  void score(std::size_t first, MatchState& state);

  std::shared_ptr<const OwnMovements> movements_;
  MatcherOptions options_;
  PartKeys keys_;
  std::size_t points_;
  std::vector<Eigen::Matrix<double, 9, Eigen::Dynamic>> templates_;  // displacements from the first point
  std::vector<Eigen::Matrix<double, 9, 1>> starts_;                  // the first points
  std::vector<double> start_cost_;                                   // per part, this chunk's start term
  EffectorSample origin_;
  bool have_origin_ = false;
  std::vector<Eigen::VectorXd> column_, previous_;
  std::vector<char> alive_;
  std::vector<std::size_t> best_part_;  // per key
  std::vector<double> key_score_, posterior_;
  std::vector<std::size_t> led_;  // per key (none last): observations it led
  EffectorSample latest_;
  bool fresh_ = false;
  MatchState state_;
};

}  // namespace selfsim::matching
