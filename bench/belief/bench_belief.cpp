// The Perception and Belief Systems per tick: N objects seen by one camera, each datum
// pushed through the demo's percept tree, the collections merged into N beliefs (with
// culling and the snapshot), as belief.system does each tick. Objects jitter about
// their places by a seeded millimetre noise; the scene is a grid 0.3 m apart so every reading finds its
// belief. Target: under 100 microseconds per tick at 100 objects.
#include <benchmark/benchmark.h>

#include <random>

#include "selfsim/belief_system/belief_system.hpp"
#include "selfsim/perception_system/percept_tree.hpp"

namespace {

namespace ps = selfsim::perception_system;
namespace bs = selfsim::belief_system;

const char* kTree = R"(percepts:
  - kind: visual
    children:
      - {kind: position}
      - {kind: object_class, name: button}
      - {kind: object_class, name: lock}
      - {kind: object_class, name: block}
      - {kind: colour, name: red, h: [340, 20], s: [0.4, 1], v: [0.3, 1], softness: 10}
      - {kind: colour, name: blue, h: [200, 260], s: [0.4, 1], v: [0.3, 1], softness: 10}
      - {kind: lit, name: lit}
  - kind: mocap
    children: [{kind: hand, agent: human}]
)";

std::vector<ps::PerceptDatum> scene(int n) {
  static const char* classes[] = {"button", "lock", "block"};
  std::vector<ps::PerceptDatum> out;
  const int side = static_cast<int>(std::ceil(std::cbrt(n)));
  for (int i = 0; i < n; ++i) {
    ps::PerceptDatum d;
    d.sensor = "camera";
    d.object_class = classes[i % 3];
    d.position = Eigen::Vector3d(0.3 * (i % side), 0.3 * ((i / side) % side), 0.3 * (i / (side * side)));
    d.colour = ps::Hsv{i % 2 ? 5.0 : 230.0, 0.8, 0.7};
    d.lit = i % 4 == 0;
    out.push_back(d);
  }
  return out;
}

void PerceptTreeAndBeliefUpdate(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto tree = ps::parse_percept_tree(kTree, "bench.yaml", ps::PerceptFactory::with_standard_kinds());
  bs::BeliefSystem system;
  std::vector<ps::PerceptDatum> data = scene(n);
  const std::vector<ps::PerceptDatum> base = scene(n);
  std::vector<ps::PerceptCollection> collections(data.size());
  std::vector<bs::BeliefEvent> events;
  bs::BeliefSnapshot snapshot;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> jitter(0.0, 0.001);
  double t = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    t += 0.01;
    for (std::size_t i = 0; i < data.size(); ++i) {
      data[i].t = t;
      for (int k = 0; k < 3; ++k) (*data[i].position)[k] = (*base[i].position)[k] + jitter(rng);
    }
    events.clear();
    state.ResumeTiming();
    for (std::size_t i = 0; i < data.size(); ++i) tree.evaluate(data[i], collections[i]);
    system.update(collections, t, events);
    system.snapshot(t, snapshot);
    benchmark::DoNotOptimize(snapshot.beliefs.data());
  }
  if (system.size() != static_cast<std::size_t>(n)) state.SkipWithError("beliefs were not merged one to one");
  state.counters["objects"] = n;
}
BENCHMARK(PerceptTreeAndBeliefUpdate)->Arg(20)->Arg(100)->Arg(500)->Unit(benchmark::kMicrosecond);

// The percept tree alone, per datum.
void PerceptTreeOneDatum(benchmark::State& state) {
  const auto tree = ps::parse_percept_tree(kTree, "bench.yaml", ps::PerceptFactory::with_standard_kinds());
  const auto data = scene(1);
  ps::PerceptCollection c;
  for (auto _ : state) {
    tree.evaluate(data[0], c);
    benchmark::DoNotOptimize(c.evaluations.data());
  }
}
BENCHMARK(PerceptTreeOneDatum)->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
