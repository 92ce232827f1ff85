// The cost of recognising a person's motion (the matching issue's targets): the pause
// segmenter per sample of the person's end effectors (at most 1 us), and each matcher per
// observation (one sample of the ongoing chunk added, one observe()) against repertoires of
// 10, 100 and 1,000 movements (at most 50 us at 1,000), and on Leo's own repertoire.
//
//   BM_PauseSegmenter          PauseSegmenter::add on a 100 Hz stream of the three effectors:
//                              minimum-jerk reaches and returns separated by 1 s pauses, 1 mm
//                              noise. Time per iteration: one sample.
//   BM_MovementAxisMatcher/N   a synthetic repertoire of N movements (one model each, each its
//   BM_DtwMatcher/N            own vote key: seeded minimum-jerk reaches of the right hand,
//                              some moving the left hand or the head too), observing chunks
//                              the segmenter cuts from performances of its movements
//                              (time-warped, shifted a few cm, 1 mm noise), so that the DTW's
//                              beam prunes as in use. Time per iteration: one observation.
//   BM_DtwMatcherNoBeam/N      the same with the beam off (no model ever dropped): what the
//                              beam saves.
//   BM_LeoMovementAxis         Leo's repertoire (OwnMovements::build from Leo's model and pose
//   BM_LeoDtw                  graph), observing the chunks of performances of Leo's push.
//
// Starting a chunk (begin(), finish()) is kept out of the timed region. Counters: models
// (parts of the repertoire), alive (movements still scored per observation, on average: the
// DTW's beam drops the rest), obs_per_chunk, decided_share (chunks decided early).
//   bench_matching [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "selfsim/mapping/other_body.hpp"
#include "selfsim/matching/matcher.hpp"
#include "selfsim/matching/own_movements.hpp"
#include "selfsim/motor_system/movement_player.hpp"
#include "selfsim/motor_system/pose_graph.hpp"
#include "selfsim/robot/robot_model.hpp"
#include "selfsim/segmentation/pause_segmenter.hpp"

namespace {

namespace fs = std::filesystem;
namespace matching = selfsim::matching;
namespace segmentation = selfsim::segmentation;
namespace motor_system = selfsim::motor_system;
using segmentation::EffectorSample;
using segmentation::kEffectorCount;

constexpr double kRate = 100.0;
constexpr double kTick = 1.0 / kRate;
const fs::path kSource = SELFSIM_SOURCE_DIR;

// Where the synthetic effectors rest (m): right hand, left hand, head.
const std::array<Eigen::Vector3d, kEffectorCount> kRest{
    Eigen::Vector3d(0.25, -0.2, 0.05), Eigen::Vector3d(0.25, 0.2, 0.05), Eigen::Vector3d(0.0, 0.0, 0.5)};

double minimum_jerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

// A point uniformly within a ball of `radius`, at least `least` from its centre.
Eigen::Vector3d in_ball(std::mt19937_64& random, double least, double radius) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::Vector3d v(normal(random), normal(random), normal(random));
  const double r = least + (radius - least) * std::cbrt(unit(random));
  return v.normalized() * r;
}

// One effector's motion: a minimum-jerk move from rest by `to`, bowed sideways by `bow`
// (peak displacement, m) on the way.
struct Move {
  Eigen::Vector3d to = Eigen::Vector3d::Zero();
  Eigen::Vector3d bow = Eigen::Vector3d::Zero();
  [[nodiscard]] Eigen::Vector3d at(double s) const {
    return minimum_jerk(s) * to + std::sin(std::numbers::pi * std::clamp(s, 0.0, 1.0)) * bow;
  }
};

// A synthetic movement: each effector's move over `duration` (a zero move keeps it still).
struct Movement {
  double duration = 1.0;
  std::array<Move, kEffectorCount> moves;

  [[nodiscard]] EffectorSample sample(double time, double s) const {
    EffectorSample out;
    out.time = time;
    for (std::size_t e = 0; e < kEffectorCount; ++e) out.points[e] = kRest[e] + moves[e].at(s);
    return out;
  }
};

Movement random_movement(std::mt19937_64& random) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Movement m;
  m.duration = 0.6 + 1.4 * unit(random);
  const auto bowed = [&](double least, double radius, double bow) {
    Move move;
    move.to = in_ball(random, least, radius);
    // Sideways: the component of a random vector across the move.
    Eigen::Vector3d side = in_ball(random, 0.0, 1.0);
    side -= side.dot(move.to.normalized()) * move.to.normalized();
    if (side.norm() > 0.0) move.bow = side.normalized() * bow * unit(random);
    return move;
  };
  m.moves[0] = bowed(0.1, 0.4, 0.06);
  const double also = unit(random);
  if (also < 0.25) {
    m.moves[1] = bowed(0.05, 0.3, 0.04);
  } else if (also < 0.45) {
    m.moves[2] = bowed(0.02, 0.06, 0.01);
  }
  return m;
}

// N distinct movements, seeded by N.
std::vector<Movement> synthetic_movements(std::size_t n) {
  std::mt19937_64 random(20260000 + n);
  std::vector<Movement> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(random_movement(random));
  return out;
}

// The repertoire of `movements`, one part each, named apart.
std::shared_ptr<const matching::OwnMovements> repertoire(const std::vector<Movement>& movements) {
  std::vector<matching::OwnMovementPart> parts;
  for (std::size_t i = 0; i < movements.size(); ++i) {
    const Movement& m = movements[i];
    matching::OwnMovementPart part;
    part.movement = "movement_" + std::to_string(i);
    part.movement_index = i;
    part.start = 0.0;
    part.end = m.duration;
    part.duration_total = m.duration;
    const auto ticks = static_cast<std::size_t>(std::ceil(m.duration * kRate));
    for (std::size_t k = 0; k <= ticks; ++k) {
      const double t = std::min(m.duration, static_cast<double>(k) * kTick);
      part.samples.push_back(m.sample(t, t / m.duration));
    }
    parts.push_back(std::move(part));
  }
  return std::make_shared<const matching::OwnMovements>(std::move(parts));
}

// A person's 100 Hz performance of `m` appended to `stream`, `still_s` at rest before and
// after: time-warped (slower or faster, and unevenly), 1 mm noise, shifted by `offset`.
// `back`: and back to rest after the pause, at the same pace.
void perform(const Movement& m, std::mt19937_64& random, double still_s, const Eigen::Vector3d& offset, bool back,
             std::vector<EffectorSample>& stream) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.001);
  const double duration = m.duration * (1.0 + 0.15 * unit(random));
  const double bend = 0.3 * unit(random);  // s + bend * s * (1 - s): monotonic for |bend| < 1
  double t = stream.empty() ? 0.0 : stream.back().time + kTick;
  const auto add = [&](double s) {
    EffectorSample sample = m.sample(t, s + bend * s * (1.0 - s));
    for (auto& p : sample.points) p += offset + Eigen::Vector3d(noise(random), noise(random), noise(random));
    stream.push_back(sample);
    t += kTick;
  };
  const auto move = [&](bool forth) {
    const double start = t;
    while (t - start < duration) add(forth ? (t - start) / duration : 1.0 - (t - start) / duration);
  };
  for (double s = 0.0; s < still_s; s += kTick) add(0.0);
  move(true);
  for (double s = 0.0; s < still_s; s += kTick) add(1.0);
  if (!back) return;
  move(false);
  for (double s = 0.0; s < still_s; s += kTick) add(0.0);
}

// The chunks a PauseSegmenter (the person's options) cuts from `stream`.
std::vector<std::vector<EffectorSample>> chunks_of(const std::vector<EffectorSample>& stream) {
  segmentation::PauseSegmenter segmenter;
  std::vector<std::vector<EffectorSample>> out;
  const auto take = [&](segmentation::SegmentStep step) {
    if (step != segmentation::SegmentStep::Paused) return;
    const auto view = segmenter.chunk().view();
    out.emplace_back(view.begin(), view.end());
  };
  for (const auto& s : stream) take(segmenter.add(s));
  take(segmenter.flush());
  return out;
}

struct Synthetic {
  std::shared_ptr<const matching::OwnMovements> movements;
  std::vector<std::vector<EffectorSample>> chunks;  // performances of some of them
};

// Cached: the benchmark runs each function several times.
const Synthetic& synthetic(std::size_t n) {
  static std::map<std::size_t, Synthetic> cache;
  auto found = cache.find(n);
  if (found != cache.end()) return found->second;
  const auto movements = synthetic_movements(n);
  Synthetic s;
  s.movements = repertoire(movements);
  std::mt19937_64 random(7 + n);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 16; ++i) {
    std::vector<EffectorSample> stream;
    const Eigen::Vector3d offset(0.03 * unit(random), 0.03 * unit(random), 0.03 * unit(random));
    perform(movements[pick(random)], random, 0.5, offset, false, stream);
    for (auto& chunk : chunks_of(stream)) s.chunks.push_back(std::move(chunk));
  }
  return cache.emplace(n, std::move(s)).first->second;
}

// Leo's model, pose graph and repertoire, and chunks of performances of his push.
struct Leo {
  std::shared_ptr<const selfsim::robot::RobotModel> model;
  std::shared_ptr<const motor_system::PoseGraph> graph;
  std::shared_ptr<const matching::OwnMovements> movements;
  std::vector<std::vector<EffectorSample>> chunks;
};

// Leo's `name` at `parameters` performed at `speed` (Leo's own: 0.8), shifted, 1 mm noise,
// with `still_s` at rest before and after, appended to `stream`.
void perform_leo(const Leo& leo, const std::string& name, const motor_system::PoseParameters& parameters, double speed,
                 const Eigen::Vector3d& offset, std::mt19937_64& random, std::vector<EffectorSample>& stream) {
  selfsim::mapping::OtherBody body(leo.model, selfsim::mapping::EffectorLinks{});
  std::normal_distribution<double> noise(0.0, 0.001);
  const Eigen::VectorXd& rest = leo.graph->poses()[leo.graph->rest()].configuration;
  motor_system::MovementPlayer player(*leo.graph, *leo.model, *leo.graph->find_movement(name), rest, parameters, speed);
  Eigen::VectorXd q = rest;
  selfsim::mapping::OtherJointState joints;
  selfsim::mapping::OtherEffectors e;
  double t = stream.empty() ? 0.0 : stream.back().time + kTick;
  const auto sample = [&] {
    joints.positions = q;
    body.follow(joints, e);
    EffectorSample s;
    s.time = t;
    s.points = {e.right_hand, e.left_hand, e.head};
    for (auto& p : s.points) p += offset + Eigen::Vector3d(noise(random), noise(random), noise(random));
    stream.push_back(s);
    t += kTick;
  };
  for (double s = 0.0; s < 1.0; s += kTick) sample();
  while (player.advance(kTick, q)) sample();
  for (double s = 0.0; s < 1.0; s += kTick) sample();
}

const Leo& leo() {
  static const Leo leo = [] {
    const fs::path dir = kSource / "configs/robots/leo";
    Leo l;
    l.model = std::make_shared<const selfsim::robot::RobotModel>(selfsim::robot::RobotModel::load(dir / "leo.urdf"));
    l.graph = std::make_shared<const motor_system::PoseGraph>(
        motor_system::PoseGraph::load(dir / "posegraph.yaml", *l.model));
    l.movements = std::make_shared<const matching::OwnMovements>(
        matching::OwnMovements::build(*l.graph, l.model, matching::OwnMovementOptions{}));
    std::mt19937_64 random(11);
    std::vector<EffectorSample> stream;
    perform_leo(l, "push", {{"x", 0.30}, {"y", -0.17}}, 0.7, Eigen::Vector3d(0.01, -0.01, 0.005), random, stream);
    perform_leo(l, "push", {{"x", 0.25}, {"y", -0.10}}, 0.85, Eigen::Vector3d(-0.01, 0.02, 0.0), random, stream);
    perform_leo(l, "push", {{"x", 0.35}, {"y", -0.28}}, 0.65, Eigen::Vector3d(0.02, 0.0, -0.01), random, stream);
    l.chunks = chunks_of(stream);
    return l;
  }();
  return leo;
}

// The mean number of movements the matcher still scores (finite scores()) per observation
// over all the chunks: the DTW's beam drops the others (scores() stand still once a chunk is
// decided).
double mean_alive(matching::Matcher& matcher, const std::vector<std::vector<EffectorSample>>& chunks) {
  double alive = 0.0;
  std::size_t observations = 0;
  for (const auto& chunk : chunks) {
    matcher.begin(chunk.front().time);
    for (const auto& sample : chunk) {
      matcher.add(sample);
      (void)matcher.observe(sample.time);
      const auto scores = matcher.scores();
      alive += static_cast<double>(
          std::count_if(scores.begin(), scores.end() - 1, [](const auto& k) { return std::isfinite(k.second); }));
      ++observations;
    }
    (void)matcher.finish(chunk.back().time);
  }
  return observations == 0 ? 0.0 : alive / static_cast<double>(observations);
}

// One observation per iteration: the next sample of the ongoing chunk added, observe().
// A chunk that runs out is finished and the next begun (untimed).
void observe(benchmark::State& state, matching::Matcher& matcher,
             const std::vector<std::vector<EffectorSample>>& chunks) {
  if (chunks.empty()) {
    state.SkipWithError("no chunks");
    return;
  }
  std::size_t observations = 0;
  for (const auto& chunk : chunks) observations += chunk.size();
  const double alive = mean_alive(matcher, chunks);
  std::size_t c = 0, i = 0, decided = 0, begun = 1;
  matcher.begin(chunks[0].front().time);
  for (auto _ : state) {
    if (i == chunks[c].size()) {
      state.PauseTiming();
      benchmark::DoNotOptimize(matcher.finish(chunks[c][i - 1].time));
      c = (c + 1) % chunks.size();
      i = 0;
      matcher.begin(chunks[c].front().time);
      ++begun;
      state.ResumeTiming();
    }
    const EffectorSample& sample = chunks[c][i++];
    matcher.add(sample);
    const matching::MatchState s = matcher.observe(sample.time);
    if (s.decided_now) ++decided;
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["models"] = static_cast<double>(matcher.repertoire().parts().size());
  state.counters["alive"] = alive;
  state.counters["obs_per_chunk"] = static_cast<double>(observations) / static_cast<double>(chunks.size());
  state.counters["decided_share"] = static_cast<double>(decided) / static_cast<double>(begun);
}

void synthetic_matcher(benchmark::State& state, const std::string& kind, const matching::MatcherOptions& options = {}) {
  const Synthetic& s = synthetic(static_cast<std::size_t>(state.range(0)));
  auto matcher = matching::make_matcher(kind, s.movements, options);
  observe(state, *matcher, s.chunks);
}

void BM_MovementAxisMatcher(benchmark::State& state) { synthetic_matcher(state, "movement_axis"); }
void BM_DtwMatcher(benchmark::State& state) { synthetic_matcher(state, "dtw"); }
void BM_DtwMatcherNoBeam(benchmark::State& state) {
  matching::MatcherOptions options;
  options.beam = std::numeric_limits<double>::infinity();
  synthetic_matcher(state, "dtw", options);
}
BENCHMARK(BM_MovementAxisMatcher)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DtwMatcher)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DtwMatcherNoBeam)->Arg(1000)->Unit(benchmark::kMicrosecond);

void leo_matcher(benchmark::State& state, const std::string& kind) {
  const Leo& l = leo();
  auto matcher = matching::make_matcher(kind, l.movements, matching::MatcherOptions{});
  observe(state, *matcher, l.chunks);
}
void BM_LeoMovementAxis(benchmark::State& state) { leo_matcher(state, "movement_axis"); }
void BM_LeoDtw(benchmark::State& state) { leo_matcher(state, "dtw"); }
BENCHMARK(BM_LeoMovementAxis)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LeoDtw)->Unit(benchmark::kMicrosecond);

// One sample per iteration; the stream replays later in time when it runs out.
void BM_PauseSegmenter(benchmark::State& state) {
  static const std::vector<EffectorSample> stream = [] {
    const auto movements = synthetic_movements(20);
    std::mt19937_64 random(3);
    std::vector<EffectorSample> out;
    for (const auto& m : movements) perform(m, random, 1.0, Eigen::Vector3d::Zero(), true, out);
    return out;
  }();
  const double span = stream.back().time - stream.front().time + kTick;
  segmentation::PauseSegmenter segmenter;
  std::size_t i = 0, chunks = 0;
  double shift = 0.0;
  for (auto _ : state) {
    if (i == stream.size()) {
      i = 0;
      shift += span;
    }
    EffectorSample sample = stream[i++];
    sample.time += shift;
    if (segmenter.add(sample) == segmentation::SegmentStep::Paused) ++chunks;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["chunks_per_pass"] = benchmark::Counter(
      static_cast<double>(chunks) * static_cast<double>(stream.size()) / static_cast<double>(state.iterations()));
}
BENCHMARK(BM_PauseSegmenter)->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
