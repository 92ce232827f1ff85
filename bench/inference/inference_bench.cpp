// The cost of inference and help (the inference issue's speed target: a full tick of the
// demo pipeline, median and 99th percentile, and its scaling to 1,000 Action Segments and
// 200 beliefs: median at most 1 ms).
//
//   BM_FindCandidates/S/M   inference::find_candidates for the motion "push" with S Action
//                           Segments performing push (MotionSegments, each with a
//                           NearestToHand generator over one of four classes: button, lock
//                           (through Related, as the buttons library does), switch and lever,
//                           the last two in no world, so always rejected after a full scan)
//                           in a WorldSnapshot of M objects (buttons and their locks at seeded
//                           random positions on a table, the human's hand over one button).
//                           Time per iteration: one search.
//   BM_InferenceTick/S/M    Inference::tick in the same world, seen through a view whose at()
//                           answers from a WorldHistory of 10 s at 100 Hz of it (recorded
//                           first), driven through repeating 4 s trials of a push: recognised
//                           while the person still moves, the motion ends (the tick that judges
//                           the candidates in the world of then), settling (settle_s), the goal
//                           evaluated (met: the robot nods, a 1 s motion), then idle. Time per
//                           iteration: one tick (manual time: only Inference::tick). Counters:
//                           the median and p99 of all ticks, and per phase (judge and evaluate:
//                           the one tick each per trial; the others their median).
//   BM_WorldHistoryRecord/M recording the M-object world in a WorldHistory (what a view that
//                           keeps history, the virtual world's or the Belief System's, does every
//                           tick), and BM_WorldHistoryAt/M one at() lookup in 10 s of it.
//   BM_DemoTick             configs/button_demo.yaml through the core Runtime (the virtual world
//                           and human, body map, segmenter, DTW matcher, inference, buttons
//                           library, motor, guard, virtual robot; plugins from the build tree),
//                           the whole run per iteration (manual time: run() only, not loading).
//                           Counters from the Scheduler's TickStats (histogram bins 5% wide):
//                           median and p99 of the whole tick, and per-component medians and
//                           p99s of inference, matcher and guard.
//   BM_DemoTick1000Segments the same run with a synthetic action library added to the run's
//                           repertoire before it starts, so that 1,000 segments perform push
//                           (its segments never fit better than the buttons library's, so the
//                           run does what the demo does). The demo world has a few buttons, not
//                           200 beliefs: BM_InferenceTick/1000/200 stands for that scaling.
//
// A summary against the 1 ms target is printed at the end.
//   bench_inference [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "selfsim/config/config.hpp"
#include "selfsim/events/event_log.hpp"
#include "selfsim/inference/candidates.hpp"
#include "selfsim/inference/inference.hpp"
#include "selfsim/runtime/runtime.hpp"
#include "selfsim/segmentable_actions/repertoire.hpp"
#include "selfsim/segmentable_actions/service.hpp"

namespace {

namespace sa = selfsim::segmentable_actions;
namespace inference = selfsim::inference;
using Clock = std::chrono::steady_clock;

constexpr double kRate = 100.0;
constexpr double kTick = 1.0 / kRate;
const std::string kSource = SELFSIM_SOURCE_DIR;

// --- The synthetic domain ---------------------------------------------------------------

bool flag_of(const selfsim::Context& context, const sa::WorldView& world, const char* key, const char* flag) {
  auto ref = context.try_get<selfsim::ObjectRef>(key);
  const sa::WorldObject* object = ref ? world.find(ref->id) : nullptr;
  return object != nullptr && object->flag(flag);
}

// button_on and button_unlocked, as tests/systems/actions/mini_domain.hpp builds them.
std::vector<std::shared_ptr<const sa::Condition>> button_conditions() {
  auto on = std::make_shared<sa::PredicateCondition>(
      sa::Condition::Spec{"button_on", {"target"}, {}, {}},
      [](const selfsim::Context& c, const sa::WorldView& w) { return flag_of(c, w, "target", "lit"); });
  auto unlocked = std::make_shared<sa::PredicateCondition>(
      sa::Condition::Spec{"button_unlocked",
                          {"target"},
                          {},
                          {sa::Binding::copy("button", "target"), sa::Binding::related("target", "target", "lock_of")}},
      [](const selfsim::Context& c, const sa::WorldView& w) { return !flag_of(c, w, "target", "locked"); });
  return {on, unlocked};
}

const std::vector<std::string> kClasses{"button", "lock", "switch", "lever"};

// Segment i of a synthetic library: push on an object of class kClasses[i % 4] near the
// hand, its radius between 0.10 and 0.20 m. `goal` empty: the class's own (button_on for a
// button, button_unlocked for a lock, else a condition of its own).
std::shared_ptr<const sa::ActionSegment> synthetic_segment(std::size_t i, const std::string& prefix, double radius,
                                                           const std::string& goal = "") {
  const std::string& object_class = kClasses[i % kClasses.size()];
  std::shared_ptr<const sa::ContextGenerator> generator = std::make_shared<sa::NearestToHand>(object_class, radius);
  std::string own_goal = "synthetic_" + object_class + "_done";
  std::vector<sa::Precondition> preconditions;
  if (object_class == "button") {
    own_goal = "button_on";
    preconditions = {"button_unlocked"};
  } else if (object_class == "lock") {
    own_goal = "button_unlocked";
    generator = std::make_shared<sa::Related>(generator, "locks");
  }
  char name[64];
  std::snprintf(name, sizeof name, "%s%s_%04zu", prefix.c_str(), object_class.c_str(), i);
  return std::make_shared<sa::MotionSegment>(
      sa::ActionSegment::Spec{name, goal.empty() ? own_goal : goal, std::move(preconditions), {}, generator},
      sa::MotionSpec{.motion = "push", .target_key = "target", .target_class = object_class});
}

std::vector<std::shared_ptr<const sa::Condition>> synthetic_conditions() {
  std::vector<std::shared_ptr<const sa::Condition>> out;
  for (std::size_t c = 2; c < kClasses.size(); ++c) {
    out.push_back(std::make_shared<sa::PredicateCondition>(
        sa::Condition::Spec{"synthetic_" + kClasses[c] + "_done", {"target"}, {}, {}},
        [](const selfsim::Context&, const sa::WorldView&) { return false; }));
  }
  return out;
}

std::shared_ptr<sa::Repertoire> synthetic_repertoire(std::size_t segments) {
  sa::ActionLibrary library{"synthetic", button_conditions(), {}};
  for (auto& c : synthetic_conditions()) library.conditions.push_back(std::move(c));
  for (std::size_t i = 0; i < segments; ++i) {
    library.segments.push_back(synthetic_segment(i, "push_", 0.10 + 0.10 * static_cast<double>(i % 7) / 6.0));
  }
  auto repertoire = std::make_shared<sa::Repertoire>();
  repertoire->add(std::move(library));
  return repertoire;
}

// M objects on a 1.2 m by 0.8 m table: buttons and their locks in pairs (every other
// button locked), at seeded random positions; the human's hand 3 cm above one lit,
// unlocked button, so that the goal of a push on it is met.
struct Table {
  sa::WorldSnapshot world;
  std::string target;
};

void build_table(std::size_t objects, sa::WorldSnapshot& world, std::string& target) {
  std::mt19937_64 random(1000 + objects);
  std::uniform_real_distribution<double> x(0.1, 0.9), y(-0.6, 0.6);
  const std::size_t pairs = std::max<std::size_t>(1, objects / 2);
  char button[32], lock[32];
  for (std::size_t i = 0; i < pairs; ++i) {
    std::snprintf(button, sizeof button, "button_%03zu", i);
    std::snprintf(lock, sizeof lock, "lock_%03zu", i);
    const bool locked = i % 2 == 1;
    sa::WorldObject b{button, "button", Eigen::Vector3d(x(random), y(random), 0.02), {}};
    b.properties = {{"lit", i == 0}, {"locked", locked}, {"lock_of", selfsim::ObjectRef{lock}}};
    sa::WorldObject l{lock, "lock", Eigen::Vector3d(x(random), y(random), 0.02), {}};
    l.properties = {{"lit", locked}, {"locks", selfsim::ObjectRef{button}}};
    world.objects.push_back(std::move(b));
    world.objects.push_back(std::move(l));
  }
  std::sort(world.objects.begin(), world.objects.end(),
            [](const sa::WorldObject& a, const sa::WorldObject& b) { return a.id < b.id; });
  target = "button_000";
  const sa::WorldObject* t = world.find(target);
  world.human =
      sa::AgentState{Eigen::Vector3d(1.2, 0.0, 0.3), t->position + Eigen::Vector3d(0.0, 0.0, 0.03), std::nullopt, 0.8};
  world.robot = sa::AgentState{Eigen::Vector3d::Zero(), Eigen::Vector3d(0.2, -0.2, 0.1), std::nullopt, 0.75};
}

const sa::WorldSnapshot& table(std::size_t objects) {
  static std::map<std::size_t, std::unique_ptr<Table>> cache;
  auto& slot = cache[objects];
  if (!slot) {
    slot = std::make_unique<Table>();
    build_table(objects, slot->world, slot->target);
  }
  return slot->world;
}

const std::shared_ptr<sa::Repertoire>& repertoire(std::size_t segments) {
  static std::map<std::size_t, std::shared_ptr<sa::Repertoire>> cache;
  auto& slot = cache[segments];
  if (!slot) slot = synthetic_repertoire(segments);
  return slot;
}

// --- BM_FindCandidates ------------------------------------------------------------------

void BM_FindCandidates(benchmark::State& state) {
  const auto& rep = *repertoire(static_cast<std::size_t>(state.range(0)));
  const auto& world = table(static_cast<std::size_t>(state.range(1)));
  std::size_t candidates = 0, rejected = 0;
  for (auto _ : state) {
    inference::CandidateSearch search = inference::find_candidates(rep, "push", world);
    candidates = search.candidates.size();
    rejected = search.rejected.size();
    benchmark::DoNotOptimize(search);
  }
  state.counters["candidates"] = static_cast<double>(candidates);
  state.counters["rejected"] = static_cast<double>(rejected);
}
BENCHMARK(BM_FindCandidates)
    ->ArgNames({"segments", "objects"})
    ->ArgsProduct({{10, 100, 1000}, {10, 200}})
    ->Unit(benchmark::kMicrosecond);

// --- BM_InferenceTick -------------------------------------------------------------------

// The table now, with 10 s of its past at 100 Hz: at() answers from the history.
class HistoryWorld final : public sa::WorldView {
 public:
  explicit HistoryWorld(const sa::WorldSnapshot& now) : now_(now, now.t) {
    for (int k = 0; k < 1000; ++k) history_.record(now_, static_cast<double>(k) * kTick);
  }
  [[nodiscard]] const sa::WorldObject* find(std::string_view id) const override { return now_.find(id); }
  void visit(const std::function<void(const sa::WorldObject&)>& visit) const override { now_.visit(visit); }
  [[nodiscard]] std::optional<sa::AgentState> agent(sa::Agent agent) const override { return now_.agent(agent); }
  [[nodiscard]] std::unique_ptr<const sa::WorldView> at(double t) const override { return history_.at(t); }
  [[nodiscard]] bool keeps_history() const override { return true; }
  [[nodiscard]] std::size_t kept() const { return history_.size(); }

 private:
  sa::WorldSnapshot now_;
  sa::WorldHistory history_{10.0};
};

// Motions that succeed `ticks` ticks after they are requested (the nod).
class TimedMotions final : public sa::MotionPort {
 public:
  explicit TimedMotions(std::uint64_t ticks) : ticks_(ticks) {}
  void tick() { ++now_; }
  [[nodiscard]] sa::MotionId request(const sa::MotionRequest& /*request*/) override {
    ends_[next_] = now_ + ticks_;
    return next_++;
  }
  [[nodiscard]] sa::MotionStatus status(sa::MotionId id) const override {
    auto it = ends_.find(id);
    if (it == ends_.end()) return {sa::MotionState::Failed, "cancelled"};
    return {now_ < it->second ? sa::MotionState::Running : sa::MotionState::Succeeded, ""};
  }
  void cancel(sa::MotionId id) override { ends_.erase(id); }

 private:
  std::uint64_t ticks_, now_ = 0;
  sa::MotionId next_ = 1;
  std::map<sa::MotionId, std::uint64_t> ends_;
};

double percentile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

// What the summary prints: the last figures of each benchmark, by name.
std::map<std::string, std::map<std::string, double>>& figures() {
  static std::map<std::string, std::map<std::string, double>> f;
  return f;
}

// The phases of a 400-tick (4 s) trial cycle, by tick within it.
enum Phase { Idle, Moving, Recognized, Judge, Settling, Evaluate, Helping, kPhases };
const char* const kPhaseNames[kPhases] = {"idle", "moving", "recognised", "judge", "settling", "evaluate", "helping"};
// The trial's schedule in ticks: recognised at kRecognizedAt, the motion ends at kEndedAt,
// settles for InferenceOptions::settle_s, the nod takes kNodTicks, then idle until kCycle.
constexpr int kRecognizedAt = 50, kEndedAt = 80, kNodTicks = 100, kCycle = 400;
int evaluate_at() {
  static const int at = kEndedAt + static_cast<int>(std::lround(inference::InferenceOptions{}.settle_s * kRate));
  return at;
}

void BM_InferenceTick(benchmark::State& state) {
  const auto segments = static_cast<std::size_t>(state.range(0));
  const auto objects = static_cast<std::size_t>(state.range(1));
  if (evaluate_at() + kNodTicks >= kCycle) {
    state.SkipWithError("the settle time does not fit the trial cycle");
    return;
  }
  auto world = std::make_shared<HistoryWorld>(table(objects));
  auto motions = std::make_shared<TimedMotions>(kNodTicks);
  const auto& rep = repertoire(segments);
  selfsim::ContextTree tree;
  sa::Executive executive(rep, world, motions);
  inference::Inference inf(rep, tree);

  std::vector<double> all, by_phase[kPhases];
  std::uint64_t tick = 0, chunk = 0, events = 0;
  for (auto _ : state) {
    const int k = static_cast<int>(tick % kCycle);
    const double t = 10.0 + static_cast<double>(tick) * kTick;
    Phase phase = Idle;
    if (k == 0) {
      ++chunk;
      inf.motion_started(chunk, t);
    }
    if (k < kRecognizedAt) phase = Moving;
    if (k == kRecognizedAt) inf.motion_recognized(chunk, "push", t);
    if (k >= kRecognizedAt && k < kEndedAt) phase = Recognized;
    if (k == kEndedAt) {
      inf.motion_ended(chunk, t);
      phase = Judge;
    }
    if (k > kEndedAt && k < evaluate_at()) phase = Settling;
    if (k == evaluate_at()) phase = Evaluate;
    if (k > evaluate_at() && k <= evaluate_at() + kNodTicks) phase = Helping;

    const auto begin = Clock::now();
    std::vector<inference::InferenceEvent> out = inf.tick(t, *world, executive, *motions);
    const auto end = Clock::now();
    benchmark::DoNotOptimize(out.data());
    const double s = std::chrono::duration<double>(end - begin).count();
    state.SetIterationTime(s);
    all.push_back(s * 1e6);
    by_phase[phase].push_back(s * 1e6);
    events += out.size();
    if ((phase == Judge || phase == Evaluate) && out.empty()) {
      state.SkipWithError(phase == Judge ? "nothing happened on the judging tick"
                                         : "nothing happened on the evaluating tick");
      break;
    }
    motions->tick();
    ++tick;
  }
  if (state.error_occurred()) return;
  auto& f = figures()["BM_InferenceTick/segments:" + std::to_string(segments) + "/objects:" + std::to_string(objects)];
  f["tick_median_us"] = state.counters["tick_median_us"] = percentile(all, 0.5);
  f["tick_p99_us"] = state.counters["tick_p99_us"] = percentile(all, 0.99);
  f["judge_us"] = state.counters["judge_us"] = mean(by_phase[Judge]);
  f["evaluate_us"] = state.counters["evaluate_us"] = mean(by_phase[Evaluate]);
  for (int p : {Idle, Recognized, Settling, Helping}) {
    state.counters[std::string(kPhaseNames[p]) + "_us"] = percentile(by_phase[p], 0.5);
  }
  state.counters["trials"] = static_cast<double>(inf.trials_started());
  state.counters["events_per_trial"] =
      static_cast<double>(events) / static_cast<double>(std::max<std::uint64_t>(1, inf.trials_started()));
  state.counters["history"] = static_cast<double>(world->kept());
}
BENCHMARK(BM_InferenceTick)
    ->ArgNames({"segments", "objects"})
    ->ArgsProduct({{10, 100, 1000}, {10, 200}})
    ->Iterations(50 * kCycle)  // 50 trials
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

// --- The history ------------------------------------------------------------------------

void BM_WorldHistoryRecord(benchmark::State& state) {
  const auto& world = table(static_cast<std::size_t>(state.range(0)));
  sa::WorldHistory history(10.0);
  double t = 0.0;
  for (auto _ : state) {
    history.record(world, t);
    t += kTick;
  }
  state.counters["kept"] = static_cast<double>(history.size());
}
BENCHMARK(BM_WorldHistoryRecord)->ArgName("objects")->Arg(10)->Arg(200)->Unit(benchmark::kMicrosecond);

void BM_WorldHistoryAt(benchmark::State& state) {
  const HistoryWorld world(table(static_cast<std::size_t>(state.range(0))));
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> when(0.0, 10.0);
  for (auto _ : state) {
    auto then = world.at(when(random));
    benchmark::DoNotOptimize(then.get());
  }
}
BENCHMARK(BM_WorldHistoryAt)->ArgName("objects")->Arg(10)->Arg(200)->Unit(benchmark::kNanosecond);

// --- BM_DemoTick ------------------------------------------------------------------------

// Adds push segments to the run's repertoire until `segments` perform push. They have
// radii under the buttons library's and goals of their own, so that they never rank before
// its segments (equal distance, later names) and the Executive never tries them.
void add_synthetic_library(selfsim::Runtime& runtime, std::size_t segments) {
  auto system = runtime.services().get<sa::ActionSystemService>();
  sa::Repertoire& rep = system->repertoire();
  const std::size_t have = rep.segments_performing("push").size();
  sa::ActionLibrary library{"synthetic_push", synthetic_conditions(), {}};
  library.conditions.push_back(
      std::make_shared<sa::PredicateCondition>(sa::Condition::Spec{"synthetic_done", {"target"}, {}, {}},
                                               [](const selfsim::Context&, const sa::WorldView&) { return false; }));
  for (std::size_t i = have; i < segments; ++i) {
    library.segments.push_back(synthetic_segment(i, "zz_synthetic_", 0.04, "synthetic_done"));
  }
  rep.add(std::move(library));
}

struct DemoRun {
  double tick_median_us = 0.0, tick_p99_us = 0.0, tick_max_us = 0.0;
  struct Timing {
    double median_us = 0.0, p99_us = 0.0, max_us = 0.0;
  };
  std::map<std::string, Timing> components;
  std::size_t ticks = 0, push_segments = 0, trials = 0;
  std::map<std::string, int> strategies;  // help_decided
  std::string table;                      // Scheduler::stats_table()
};

// The last run's stats table of each demo benchmark, for the summary.
std::map<std::string, std::string>& demo_tables() {
  static std::map<std::string, std::string> t;
  return t;
}

void demo(benchmark::State& state, const std::string& name, std::size_t segments) {
  std::vector<DemoRun> runs;
  for (auto _ : state) {
    selfsim::Config config = selfsim::load_config(kSource + "/configs/button_demo.yaml");
    for (auto& c : config.components) {
      if (c.type == "infer.help") selfsim::override_param(c, "transcript", false);
    }
    selfsim::EventLog log;
    log.keep_in_memory();
    selfsim::RuntimeOptions options;
    options.extra_plugin_paths = {SELFSIM_PLUGIN_DIR};
    selfsim::Runtime runtime(std::move(config), log, options);
    runtime.prepare();
    if (segments > 0) add_synthetic_library(runtime, segments);
    const auto begin = Clock::now();
    runtime.run();
    state.SetIterationTime(std::chrono::duration<double>(Clock::now() - begin).count());

    DemoRun run;
    const auto& stats = runtime.scheduler().clock_stats();
    run.ticks = stats.ticks;
    run.tick_median_us = stats.tick_time.quantile_s(0.5) * 1e6;
    run.tick_p99_us = stats.tick_time.quantile_s(0.99) * 1e6;
    run.tick_max_us = stats.tick_time.max_s() * 1e6;
    for (const auto& c : runtime.scheduler().components()) {
      run.components[c.name] = {c.timing.quantile_s(0.5) * 1e6, c.timing.quantile_s(0.99) * 1e6,
                                c.timing.max_s() * 1e6};
    }
    run.table = runtime.scheduler().stats_table();
    run.push_segments =
        runtime.services().get<sa::ActionSystemService>()->repertoire().segments_performing("push").size();
    for (const auto& e : log.events()) {
      if (e.type == "action_inferred") ++run.trials;
      if (e.type == "help_decided") ++run.strategies[e.payload.value("strategy", "")];
    }
    runs.push_back(std::move(run));
  }
  if (runs.empty()) return;
  // Medians over the runs (each run's figures are the Scheduler's).
  const auto over_runs = [&](auto figure) {
    std::vector<double> v;
    for (const auto& r : runs) v.push_back(figure(r));
    return percentile(v, 0.5);
  };
  auto& f = figures()[name];
  f["tick_median_us"] = state.counters["tick_median_us"] = over_runs([](const DemoRun& r) { return r.tick_median_us; });
  f["tick_p99_us"] = state.counters["tick_p99_us"] = over_runs([](const DemoRun& r) { return r.tick_p99_us; });
  f["tick_max_us"] = state.counters["tick_max_us"] = over_runs([](const DemoRun& r) { return r.tick_max_us; });
  for (const std::string component : {"inference", "matcher", "guard", "vision", "beliefs"}) {
    if (runs.back().components.count(component) == 0) continue;
    f[component + "_median_us"] = state.counters[component + "_median_us"] =
        over_runs([&](const DemoRun& r) { return r.components.at(component).median_us; });
    f[component + "_p99_us"] = state.counters[component + "_p99_us"] =
        over_runs([&](const DemoRun& r) { return r.components.at(component).p99_us; });
    f[component + "_max_us"] = state.counters[component + "_max_us"] =
        over_runs([&](const DemoRun& r) { return r.components.at(component).max_us; });
  }
  const DemoRun& last = runs.back();
  demo_tables()[name] = last.table;
  state.counters["ticks"] = static_cast<double>(last.ticks);
  state.counters["push_segments"] = static_cast<double>(last.push_segments);
  state.counters["trials"] = static_cast<double>(last.trials);
  std::string helps;
  for (const auto& [strategy, n] : last.strategies)
    helps += (helps.empty() ? "" : " ") + strategy + "=" + std::to_string(n);
  state.SetLabel("help_decided: " + helps);
}

void BM_DemoTick(benchmark::State& state) { demo(state, "BM_DemoTick", 0); }
void BM_DemoTick1000Segments(benchmark::State& state) { demo(state, "BM_DemoTick1000Segments", 1000); }
BENCHMARK(BM_DemoTick)->Iterations(5)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DemoTick1000Segments)->Iterations(5)->UseManualTime()->Unit(benchmark::kMillisecond);

// --- Summary ----------------------------------------------------------------------------

void summary() {
  constexpr double kTargetUs = 1000.0;
  const auto& f = figures();
  if (f.empty()) return;
  std::printf("\nInference speed target: a full tick's median at most %.0f us (1 ms)\n", kTargetUs);
  std::printf("  %-40s %12s %12s  %s\n", "benchmark", "median us", "p99 us", "median vs 1 ms");
  for (const auto& [name, figure] : f) {
    const double median = figure.at("tick_median_us");
    std::printf("  %-40s %12.2f %12.2f  %s (%.1f%%)\n", name.c_str(), median, figure.at("tick_p99_us"),
                median <= kTargetUs ? "within" : "OVER", 100.0 * median / kTargetUs);
    if (figure.count("judge_us") != 0) {
      std::printf("  %-40s the judging tick %.2f us (%s), the evaluating tick %.2f us\n", "", figure.at("judge_us"),
                  figure.at("judge_us") <= kTargetUs ? "within 1 ms" : "over 1 ms", figure.at("evaluate_us"));
    }
    if (figure.count("tick_max_us") != 0) {
      std::printf("  %-40s whole tick max %.2f us; per component median / p99 / max us:\n", "",
                  figure.at("tick_max_us"));
      for (const char* component : {"inference", "matcher", "guard", "vision", "beliefs"}) {
        const std::string c = component;
        if (figure.count(c + "_median_us") == 0) continue;
        std::printf("  %-40s   %-10s %10.2f %10.2f %10.2f\n", "", component, figure.at(c + "_median_us"),
                    figure.at(c + "_p99_us"), figure.at(c + "_max_us"));
      }
    }
  }
  for (const auto& [name, table] : demo_tables()) {
    std::printf("\n  %s, the Scheduler's table of its last run:\n%s", name.c_str(), table.c_str());
  }
  const auto demo = f.find("BM_DemoTick");
  const auto scaled = f.find("BM_InferenceTick/segments:1000/objects:200");
  if (demo != f.end() && scaled != f.end()) {
    const double median = demo->second.at("tick_median_us") + scaled->second.at("tick_median_us");
    // The judging tick is a rare one: beside a median tick of the rest, not its p99 (the camera's frames).
    const double worst = median + scaled->second.at("judge_us");
    std::printf(
        "  At 1,000 segments and 200 beliefs (the demo's tick plus inference's there): median about %.2f us (%s),\n"
        "  the judging tick about %.2f us (%s)\n",
        median, median <= kTargetUs ? "within 1 ms" : "OVER 1 ms", worst,
        worst <= kTargetUs ? "within 1 ms" : "over 1 ms");
  }
  std::printf(
      "  The Scheduler's figures are histogram bins 5%% wide, the lowest 0.1 us (a component under it reads 0.10).\n"
      "  The whole pipeline with 200 beliefs is not available as a config: BM_InferenceTick/segments:1000/objects:200\n"
      "  is inference's part of that tick (beside BM_DemoTick1000Segments, the demo with 1,000 push segments).\n");
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  summary();
  return 0;
}
