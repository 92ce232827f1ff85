// OwnMovements: the robot's own movements as the matchers know them. Each movement of the
// pose graph is played from the rest pose by the Motor System's MovementPlayer (so with the
// timing the robot really uses), its effectors found by forward kinematics on the robot's
// model each tick, and the trajectory cut into parts by the PauseSegmenter that cuts the
// person's stream, so that a model covers the same part of a movement as a person's chunk
// (the reach to the button, then the return; not the hold on it). People pause where the
// robot barely stops, and glide where it pauses: the robot's trajectory is cut with a
// shorter pause (cut_pause_s: wherever it comes to rest between two poses) and at every
// pose it reaches, and every run of consecutive parts (the stops between them included) is
// a model too, so that however a person's motion is cut, some run covers the same stretch. A
// blended movement (push at x, y) is sampled on a grid over its parameters' ranges; each
// sample gives models with its parameters. Computed once, when a matcher is configured.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "selfsim/mapping/other_body.hpp"
#include "selfsim/motor_system/pose_graph.hpp"
#include "selfsim/segmentation/pause_segmenter.hpp"

namespace selfsim::matching {

struct OwnMovementOptions {
  double rate_hz = 100.0;              // samples per second of the played trajectories
  double speed = 0.8;                  // the Motor System's fraction of the velocity limits
  std::size_t blend_samples = 5;       // grid points per blend parameter (>= 2)
  std::size_t max_run = 10;            // longest run of consecutive parts made a model (>= 1)
  double cut_pause_s = 0.05;           // the robot's own trajectories are cut at stops this long
  std::vector<std::string> movements;  // the movements to know ([]: all but `exclude`)
  // Names left out; a trailing * matches a prefix. `open` (slide a door) begins as `push`
  // does, reach and come down, and the matchers decide on prefixes, so a push would be
  // taken for an open: it is left out until a matcher tells a whole part from its prefix.
  std::vector<std::string> exclude{"wiggle_*", "open"};
  segmentation::PauseOptions segmenter;  // as the person's stream is cut
  mapping::EffectorLinks links;          // the robot's links for the hands and head
};

// One chunk of one of the robot's movements at one blend of its parameters.
struct OwnMovementPart {
  std::string movement;
  std::size_t movement_index = 0;                     // in the pose graph
  motor_system::PoseParameters parameters;            // empty for a fixed movement
  std::size_t part = 0, last_part = 0, parts = 1;     // the chunks part..last_part of the movement's `parts`
  double start = 0.0, end = 0.0;                      // s from the movement's start
  double duration_total = 0.0;                        // the whole movement's duration (s)
  std::vector<segmentation::EffectorSample> samples;  // times from the movement's start
};

class OwnMovements {
 public:
  // Throws selfsim::Error naming the movement for a movement `movements` names that the
  // graph lacks, or a link the model lacks; a movement whose effectors never move (a face
  // expression) gets no part and is listed in still().
  [[nodiscard]] static OwnMovements build(const motor_system::PoseGraph& graph,
                                          std::shared_ptr<const robot::RobotModel> model,
                                          const OwnMovementOptions& options);
  // From parts made elsewhere (tests, benchmarks with synthetic repertoires).
  explicit OwnMovements(std::vector<OwnMovementPart> parts, std::vector<std::string> still = {});

  [[nodiscard]] const std::vector<OwnMovementPart>& parts() const noexcept { return parts_; }
  [[nodiscard]] const std::vector<std::string>& still() const noexcept { return still_; }
  // The movements that have parts, in graph order.
  [[nodiscard]] std::vector<std::string> movement_names() const;

 private:
  std::vector<OwnMovementPart> parts_;
  std::vector<std::string> still_;
};

}  // namespace selfsim::matching
