// The PauseSegmenter's options as component parameters, for segmenter.pause (which cuts the
// person's stream with them) and the matchers (which cut the robot's own trajectories the
// same way; they read the options the segmenter they follow shares, so these are only the
// segmenter's).
#pragma once

#include <vector>

#include "selfsim/params/params.hpp"
#include "selfsim/segmentation/pause_segmenter.hpp"

namespace selfsim::segmentation_plugin {

inline std::vector<ParamSpec> pause_params() {
  const segmentation::PauseOptions d;
  return {
      ParamSpec::Double("noise_sigmas", d.noise_sigmas,
                        "Threshold: the still model's mean plus this many standard deviations")
          .range(0.0, 100.0),
      ParamSpec::Double("min_speed", d.min_speed, "m/s: the threshold never drops below this").range(1e-6, 10.0),
      ParamSpec::Double("start_s", d.start_s, "Above the threshold this long (s): a motion started").range(0.0, 10.0),
      ParamSpec::Double("min_extent", d.min_extent, "... if the effector moved this far meanwhile (m)")
          .range(0.0, 10.0),
      ParamSpec::Double("pause_s", d.pause_s, "Below the threshold this long (s): a pause").range(1e-3, 10.0),
      ParamSpec::Double("window_s", d.window_s, "The displacement is averaged over this long (s)").range(0.0, 5.0),
      ParamSpec::Double("warmup_s", d.warmup_s, "The stream's first stretch (s), taken as still to learn the noise")
          .range(0.0, 60.0),
      ParamSpec::Double("noise_time_s", d.noise_time_s, "Time constant of the model of still displacement (s)")
          .range(1e-3, 3600.0),
      ParamSpec::Double("max_gap_s", d.max_gap_s, "A longer gap between samples (s) ends a motion").range(1e-3, 3600.0),
      ParamSpec::Double("max_chunk_s", d.max_chunk_s, "A longer motion (s) is cut into chunks").range(0.01, 3600.0)};
}

inline segmentation::PauseOptions pause_options(const Params& p) {
  segmentation::PauseOptions o;
  o.noise_sigmas = p.get_double("noise_sigmas");
  o.min_speed = p.get_double("min_speed");
  o.start_s = p.get_double("start_s");
  o.min_extent = p.get_double("min_extent");
  o.pause_s = p.get_double("pause_s");
  o.window_s = p.get_double("window_s");
  o.warmup_s = p.get_double("warmup_s");
  o.noise_time_s = p.get_double("noise_time_s");
  o.max_gap_s = p.get_double("max_gap_s");
  o.max_chunk_s = p.get_double("max_chunk_s");
  return o;
}

}  // namespace selfsim::segmentation_plugin
