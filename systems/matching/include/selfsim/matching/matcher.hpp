// Matcher: says, while a person's motion chunk grows, which of the robot's own movements
// (OwnMovements' parts) it is, or that it is none of them. Fed by the segmenter: begin() at
// a motion's start, add() for each sample of the chunk, observe() once per tick while the
// person moves (one observation: one vote, one posterior update), finish() at the pause.
// A decision (the match declared, the robot's answer to "what is the person doing?"), once
// taken within a chunk, stands until the chunk ends; finish() also gives the verdict on
// the whole chunk, which may differ from an early decision.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "selfsim/matching/own_movements.hpp"

namespace selfsim::matching {

using segmentation::EffectorSample;

// The state after an observation, or the chunk's verdict.
struct MatchState {
  std::optional<std::size_t> candidate;  // the part leading now (index into parts()), none: "not one of mine";
                                         // after finish(): the verdict on the whole chunk
  std::optional<std::size_t> decision;   // the part declared (once decided; none: "not one of mine")
  std::size_t observations = 0;          // of this chunk so far
  std::size_t votes = 0;                 // for the leader (the Movement Axis matcher's votes;
                                         // other matchers: observations it led)
  double margin = 0.0;                   // the leader's lead: vote share over the runner-up's,
                                         // or posterior over the runner-up's
  double score = 0.0;                    // the leader's distance (m) or posterior
  bool decided = false;                  // a match (or "not one of mine") has been declared
  bool decided_now = false;              // ... by this observation
  std::optional<double> decided_at;      // the chunk's time when it was

  // At the chunk's end, with `candidate` the verdict: the decision, if none was declared.
  void conclude(double time) {
    if (!decided) {
      decided = true;
      decided_at = time;
      decision = candidate;
    }
    decided_now = false;
  }
};

class Matcher {
 public:
  virtual ~Matcher() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual const OwnMovements& repertoire() const = 0;
  virtual void begin(double time) = 0;
  virtual void add(const EffectorSample& sample) = 0;
  virtual MatchState observe(double time) = 0;
  // The chunk's verdict: its decision if one was taken, else the matcher's final word.
  virtual MatchState finish(double time) = 0;
  // Why: each movement's score after the latest observation (the Movement Axis distance of
  // its closest model, or the DTW mean cost of its best one; m, lower is closer), and
  // "none" with the score that stands for "not one of mine".
  [[nodiscard]] virtual std::vector<std::pair<std::string, double>> scores() const = 0;
};

// `kind`: movement_axis or dtw. Throws selfsim::Error naming the kinds for another.
struct MatcherOptions {
  // Movement Axis (thesis): votes needed, and the majority that declares a match.
  std::size_t min_observations = 20;
  double majority = 2.0 / 3.0;
  double max_distance = 1.0;  // m: a chunk farther than this from every model votes "none"
  // DTW: template points, the confidence that decides early, the cost scale (m) of the
  // posterior, the mean cost (m) beyond which a chunk is "not one of mine", the beam, and
  // the cost's place term and effector weights (dtw_matcher.hpp).
  std::size_t template_points = 24;
  double confidence = 0.9;
  double cost_scale = 0.015;
  double unknown_cost = 0.35;
  std::size_t min_dtw_observations = 8;
  double beam = 0.1;
  double place_tolerance = 0.12;  // m
  double place_weight = 1.0;
  double idle_weight = 1.0;
};
[[nodiscard]] std::unique_ptr<Matcher> make_matcher(const std::string& kind,
                                                    std::shared_ptr<const OwnMovements> movements,
                                                    const MatcherOptions& options);
[[nodiscard]] const std::vector<std::string>& matcher_kinds();

}  // namespace selfsim::matching
