// bench_motor: the Motor System per tick on Leo's full repertoire
// (configs/robots/leo/posegraph.yaml). Target: pose-graph evaluation under 20
// microseconds per tick.
//   MotorStepRepertoire      MotorSystem::step at 100 Hz over a queue holding every
//                            movement of the repertoire (push at seeded points of its
//                            blend range), queued again whenever it runs dry: the mean
//                            cost of a tick, movement starts included
//   MotorStepRepertoireTicks the same, each tick timed alone: median, 99th and 99.99th
//                            percentiles, the worst tick, how many took over 20 us, and
//                            the ticks that start a movement (resolving its poses)
//   BlendedPoseEvaluate      push_press's blend (25 examples, 63 joints) at one point
//   MovementPlayerResolvePush constructing the player of a push from rest: resolving its
//                            blended poses and stretching its steps
//   PoseGraphLoadLeo         reading and checking the whole YAML file against the model
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <random>
#include <vector>

#include "selfsim/motor_system/motor_system.hpp"
#include "selfsim/motor_system/movement_player.hpp"
#include "selfsim/motor_system/pose_graph.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace {

using namespace selfsim;
namespace ms = selfsim::motor_system;
using Clock = std::chrono::steady_clock;

constexpr double kDt = 0.01;  // 100 Hz ticks

const std::filesystem::path kLeo = std::filesystem::path(SELFSIM_SOURCE_DIR) / "configs/robots/leo";

struct Leo {
  std::shared_ptr<const robot::RobotModel> model;
  std::shared_ptr<const ms::PoseGraph> graph;
};

const Leo& leo() {
  static const Leo leo = [] {
    Leo l;
    l.model = std::make_shared<const robot::RobotModel>(robot::RobotModel::load(kLeo / "leo.urdf"));
    l.graph = std::make_shared<const ms::PoseGraph>(ms::PoseGraph::load(kLeo / "posegraph.yaml", *l.model));
    return l;
  }();
  return leo;
}

// Points spread over push's blend range (seeded).
std::vector<ms::PoseParameters> push_points(std::size_t n) {
  const ms::PoseGraph& g = *leo().graph;
  const auto& ranges = g.poses()[*g.find_pose("push_press")].blend->ranges();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> x(ranges[0].lower, ranges[0].upper), y(ranges[1].lower, ranges[1].upper);
  std::vector<ms::PoseParameters> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back({{"x", x(rng)}, {"y", y(rng)}});
  return out;
}

// Queues every movement of the repertoire once; push at the next of `points`.
void queue_repertoire(ms::MotorSystem& motor, const std::vector<ms::PoseParameters>& points, std::size_t& next) {
  for (const ms::Movement& m : leo().graph->movements()) {
    ms::PlayRequest r;
    r.name = m.name;
    if (!m.parameters.empty()) {
      r.parameters = points[next++ % points.size()];
      r.target = "button";
    }
    r.requester = "bench";
    (void)motor.request(std::move(r));
  }
}

void MotorStepRepertoire(benchmark::State& state) {
  ms::MotorSystem motor(leo().graph, leo().model);
  const auto points = push_points(64);
  std::size_t next = 0;
  std::int64_t rounds = 0;
  for (auto _ : state) {
    if (motor.idle()) {
      queue_repertoire(motor, points, next);
      ++rounds;
    }
    const ms::JointTargets& t = motor.step(kDt);
    benchmark::DoNotOptimize(t.positions.data());
    (void)motor.take_events();
  }
  state.counters["movements"] = static_cast<double>(leo().graph->movements().size());
  state.counters["repertoire_rounds"] = static_cast<double>(rounds);
}
BENCHMARK(MotorStepRepertoire)->Unit(benchmark::kNanosecond);

void MotorStepRepertoireTicks(benchmark::State& state) {
  ms::MotorSystem motor(leo().graph, leo().model);
  const auto points = push_points(64);
  std::size_t next = 0;
  std::vector<double> ticks, starts;  // ns; starts: the ticks that started a movement
  for (auto _ : state) {
    const auto start = Clock::now();
    if (motor.idle()) queue_repertoire(motor, points, next);
    const ms::JointTargets& t = motor.step(kDt);
    benchmark::DoNotOptimize(t.positions.data());
    const auto events = motor.take_events();
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    state.SetIterationTime(seconds);
    ticks.push_back(seconds * 1e9);
    if (std::any_of(events.begin(), events.end(),
                    [](const ms::PlayEvent& e) { return e.kind == ms::PlayEvent::Kind::Started; })) {
      starts.push_back(seconds * 1e9);
    }
  }
  const auto quantile = [](std::vector<double>& v, double q) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
  };
  state.counters["p50_ns"] = quantile(ticks, 0.5);
  state.counters["p99_ns"] = quantile(ticks, 0.99);
  state.counters["p99.99_ns"] = quantile(ticks, 0.9999);
  state.counters["max_ns"] = ticks.empty() ? 0.0 : ticks.back();
  state.counters["over_20us"] =
      static_cast<double>(std::count_if(ticks.begin(), ticks.end(), [](double t) { return t > 20000.0; }));
  state.counters["start_p50_ns"] = quantile(starts, 0.5);
  state.counters["start_max_ns"] = starts.empty() ? 0.0 : starts.back();
}
BENCHMARK(MotorStepRepertoireTicks)->UseManualTime()->Iterations(200000)->Unit(benchmark::kNanosecond);

void BlendedPoseEvaluate(benchmark::State& state) {
  const ms::PoseGraph& g = *leo().graph;
  const ms::BlendedPose& blend = *g.poses()[*g.find_pose("push_press")].blend;
  std::vector<Eigen::VectorXd> points;
  for (const auto& p : push_points(256)) {
    Eigen::VectorXd v(2);
    v << p.at("x"), p.at("y");
    points.push_back(v);
  }
  Eigen::VectorXd q(static_cast<Eigen::Index>(g.dof()));
  std::size_t i = 0;
  for (auto _ : state) {
    blend.evaluate(points[i++ & 255], q);
    benchmark::DoNotOptimize(q.data());
  }
  state.counters["examples"] = static_cast<double>(blend.examples().size());
  state.counters["dof"] = static_cast<double>(g.dof());
}
BENCHMARK(BlendedPoseEvaluate)->Unit(benchmark::kNanosecond);

void MovementPlayerResolvePush(benchmark::State& state) {
  const ms::PoseGraph& g = *leo().graph;
  const std::size_t push = *g.find_movement("push");
  const Eigen::VectorXd& rest = g.poses()[g.rest()].configuration;
  const auto points = push_points(256);
  std::size_t i = 0;
  for (auto _ : state) {
    ms::MovementPlayer player(g, *leo().model, push, rest, points[i++ & 255], 0.8);
    benchmark::DoNotOptimize(player.total_duration());
  }
}
BENCHMARK(MovementPlayerResolvePush)->Unit(benchmark::kMicrosecond);

void PoseGraphLoadLeo(benchmark::State& state) {
  const robot::RobotModel& model = *leo().model;
  for (auto _ : state) {
    const ms::PoseGraph g = ms::PoseGraph::load(kLeo / "posegraph.yaml", model);
    benchmark::DoNotOptimize(g.poses().data());
  }
}
BENCHMARK(PoseGraphLoadLeo)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
