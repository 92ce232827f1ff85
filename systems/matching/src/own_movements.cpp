#include "selfsim/matching/own_movements.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "selfsim/motor_system/movement_player.hpp"
#include "selfsim/util/error.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim::matching {

namespace ms = motor_system;
using segmentation::EffectorSample;
using segmentation::SegmentStep;

namespace {

bool matches(const std::string& name, const std::string& pattern) {
  if (!pattern.empty() && pattern.back() == '*') return name.starts_with(pattern.substr(0, pattern.size() - 1));
  return name == pattern;
}

// The blend parameters' ranges of a movement: for each, the range every blended pose of the
// movement that takes it accepts.
std::vector<ms::ParameterRange> parameter_ranges(const ms::PoseGraph& graph, const ms::Movement& movement) {
  std::vector<ms::ParameterRange> ranges;
  for (const auto& name : movement.parameters) {
    std::optional<ms::ParameterRange> range;
    for (const auto& step : movement.steps) {
      const auto& pose = graph.poses()[step.pose];
      if (!pose.blended()) continue;
      for (const auto& r : pose.blend->ranges()) {
        if (r.name != name) continue;
        if (!range) {
          range = r;
        } else {
          range->lower = std::max(range->lower, r.lower);
          range->upper = std::min(range->upper, r.upper);
        }
      }
    }
    if (range && range->lower <= range->upper) ranges.push_back(*range);
  }
  return ranges;
}

// Every grid point over the ranges, `n` per parameter (the whole range, ends included),
// with each blended pose's own ranges respected.
std::vector<ms::PoseParameters> parameter_grid(const std::vector<ms::ParameterRange>& ranges, std::size_t n) {
  std::vector<ms::PoseParameters> grid{ms::PoseParameters{}};
  for (const auto& r : ranges) {
    std::vector<ms::PoseParameters> next;
    for (const auto& g : grid) {
      for (std::size_t i = 0; i < n; ++i) {
        auto p = g;
        p[r.name] =
            i + 1 == n ? r.upper : r.lower + (r.upper - r.lower) * static_cast<double>(i) / static_cast<double>(n - 1);
        next.push_back(std::move(p));
      }
    }
    grid = std::move(next);
  }
  return grid;
}

// Each part cut again where the movement reached one of its poses inside it (a person may
// pause there although the robot does not), keeping pieces of at least 0.1 s.
std::vector<OwnMovementPart> split_at(const std::vector<OwnMovementPart>& parts, const std::vector<double>& boundaries,
                                      const std::vector<EffectorSample>& trajectory) {
  constexpr double kShortest = 0.1;
  std::vector<OwnMovementPart> out;
  for (const auto& part : parts) {
    std::vector<double> cuts{part.start};
    for (const double b : boundaries) {
      if (b > cuts.back() + kShortest && b < part.end - kShortest) cuts.push_back(b);
    }
    cuts.push_back(part.end);
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      OwnMovementPart piece = part;
      piece.start = cuts[k];
      piece.end = cuts[k + 1];
      piece.samples.clear();
      for (const auto& s : trajectory) {
        if (s.time >= piece.start && s.time <= piece.end) piece.samples.push_back(s);
      }
      out.push_back(std::move(piece));
    }
  }
  return out;
}

}  // namespace

OwnMovements::OwnMovements(std::vector<OwnMovementPart> parts, std::vector<std::string> still)
    : parts_(std::move(parts)), still_(std::move(still)) {}

std::vector<std::string> OwnMovements::movement_names() const {
  std::vector<std::string> names;
  for (const auto& p : parts_) {
    if (std::find(names.begin(), names.end(), p.movement) == names.end()) names.push_back(p.movement);
  }
  return names;
}

OwnMovements OwnMovements::build(const ms::PoseGraph& graph, std::shared_ptr<const robot::RobotModel> model,
                                 const OwnMovementOptions& options) {
  if (!(options.rate_hz > 0.0)) throw Error("own movements: rate_hz must be > 0");
  if (options.blend_samples < 2) throw Error("own movements: blend_samples must be at least 2");
  if (options.max_run < 1) throw Error("own movements: max_run must be at least 1");
  for (const auto& name : options.movements) {
    if (!graph.find_movement(name)) {
      std::string sentence = "own movements: the pose graph has no movement '" + name + "'";
      if (auto near = nearest_name(name, graph.movement_names())) sentence += " (did you mean '" + *near + "'?)";
      throw Error(sentence);
    }
  }
  mapping::OtherBody body(model, options.links);
  segmentation::PauseOptions cut = options.segmenter;
  cut.pause_s = options.cut_pause_s;
  if (auto problem = cut.check(); !problem.empty()) throw Error("own movements: cut_pause_s: " + problem);
  const Eigen::VectorXd& rest = graph.poses()[graph.rest()].configuration;
  const double dt = 1.0 / options.rate_hz;
  std::vector<OwnMovementPart> parts;
  std::vector<std::string> still;
  for (std::size_t m = 0; m < graph.movements().size(); ++m) {
    const auto& movement = graph.movements()[m];
    const bool wanted =
        options.movements.empty()
            ? std::none_of(options.exclude.begin(), options.exclude.end(),
                           [&](const std::string& p) { return matches(movement.name, p); })
            : std::find(options.movements.begin(), options.movements.end(), movement.name) != options.movements.end();
    if (!wanted) continue;
    bool moved = false;
    for (const auto& parameters : parameter_grid(parameter_ranges(graph, movement), options.blend_samples)) {
      ms::MovementPlayer player(graph, *model, m, rest, parameters, options.speed);
      segmentation::PauseSegmenter segmenter(cut);
      Eigen::VectorXd q = rest;
      mapping::OtherJointState joints;
      joints.positions = rest;
      mapping::OtherEffectors effectors;
      std::vector<OwnMovementPart> found;
      std::vector<EffectorSample> trajectory;
      const auto take = [&](SegmentStep step) {
        if (step != SegmentStep::Paused) return;
        const auto& chunk = segmenter.chunk();
        OwnMovementPart part;
        part.movement = movement.name;
        part.movement_index = m;
        part.parameters = parameters;
        part.start = chunk.start;
        part.end = chunk.end;
        part.samples.assign(chunk.view().begin(), chunk.view().end());
        found.push_back(std::move(part));
      };
      double t = 0.0;
      // Still at rest first, so the segmenter knows stillness; then the movement; then still.
      const std::size_t settle = static_cast<std::size_t>(std::ceil(0.5 * options.rate_hz));
      const auto sample_at = [&](double time) {
        joints.positions = q;
        body.follow(joints, effectors);
        EffectorSample s;
        s.time = time;
        s.points = {effectors.right_hand, effectors.left_hand, effectors.head};
        trajectory.push_back(s);
        return s;
      };
      for (std::size_t i = 0; i < settle; ++i, t += dt) take(segmenter.add(sample_at(t - 0.5)));
      t = 0.0;
      bool playing = true;
      std::vector<double> boundaries;  // when the movement reached each of its poses
      std::size_t step = player.position().step;
      while (playing) {
        playing = player.advance(dt, q);
        t += dt;
        if (player.position().step != step) {
          step = player.position().step;
          boundaries.push_back(t);
        }
        take(segmenter.add(sample_at(t)));
      }
      for (std::size_t i = 0; i < settle; ++i) {
        t += dt;
        take(segmenter.add(sample_at(t)));
      }
      take(segmenter.flush());
      found = split_at(found, boundaries, trajectory);
      for (std::size_t i = 0; i < found.size(); ++i) {
        for (std::size_t j = i; j < found.size() && j < i + options.max_run; ++j) {
          OwnMovementPart run = found[i];
          run.part = i;
          run.last_part = j;
          run.parts = found.size();
          run.end = found[j].end;
          run.duration_total = player.total_duration();
          if (j > i) {
            run.samples.clear();
            for (const auto& s : trajectory) {
              if (s.time >= run.start && s.time <= run.end) run.samples.push_back(s);
            }
          }
          parts.push_back(std::move(run));
        }
      }
      moved = moved || !found.empty();
    }
    if (!moved) still.push_back(movement.name);
  }
  return OwnMovements(std::move(parts), std::move(still));
}

}  // namespace selfsim::matching
