// Scheduler overhead: the cost of one Scheduler::tick_once() over N components whose
// tick() does nothing, on the simulated clock, reported per component-tick.
//
// The components are a no-op Component subclass defined here (declaring no channels),
// added straight to a selfsim::Scheduler as ScheduledComponent (no registry, no
// plugin), spread over the stages. The time is what the scheduler itself adds per tick:
// the stage loop, the TickContext built for each component, the two clock readings and
// the TickStats update per component, the virtual call, Bus::begin_tick and the whole-tick
// statistics. The target is at most 2 us per component-tick
// (counter `per_component_tick`, CPU time, <= 2us). The CPU time is used because the
// wall time of a tick this short is mostly preemption when the machine is busy.
//
// Variants: 1, 50 and 200 components with short instance names (they fit std::string's
// small-string buffer), and 50 with long names (longer than 15 characters), to show that
// a component's name is not copied per tick.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>
#include <string>

#include "selfsim/bus/bus.hpp"
#include "selfsim/component/component.hpp"
#include "selfsim/events/event_log.hpp"
#include "selfsim/scheduler/scheduler.hpp"

namespace {

class NoOpComponent final : public selfsim::Component {
 public:
  void tick(selfsim::TickContext& /*tick*/) override { ++ticks_; }
  [[nodiscard]] std::uint64_t ticks() const { return ticks_; }

 private:
  std::uint64_t ticks_ = 0;
};

std::string instance_name(int i, bool long_name) {
  std::string n = std::to_string(i);
  return long_name ? "perceive.noop_component_" + n : "noop_" + n;
}

void run_ticks(benchmark::State& state, bool long_names) {
  const int count = static_cast<int>(state.range(0));
  selfsim::Bus bus;
  selfsim::EventLog events;  // no outputs: the no-op components emit nothing anyway
  selfsim::SchedulerConfig config;
  config.rate_hz = 100.0;
  config.clock = selfsim::ClockKind::Sim;
  selfsim::Scheduler scheduler(config, bus, events);

  for (int i = 0; i < count; ++i) {
    selfsim::ScheduledComponent c;
    c.name = instance_name(i, long_names);
    c.type = "bench.noop";
    c.stage = selfsim::kAllStages[static_cast<std::size_t>(i) % selfsim::kAllStages.size()];
    // Scheduler::add wants a configured component; NoOpComponent's configure() is the
    // base's no-op (it declares no channels), so there is nothing to call.
    c.component = std::make_shared<NoOpComponent>();
    scheduler.add(std::move(c));
  }
  scheduler.tick_once();  // starts the components; not measured

  for (auto _ : state) scheduler.tick_once();

  if (scheduler.ticks() != static_cast<std::uint64_t>(state.iterations()) + 1) {
    state.SkipWithError("the scheduler did not run one tick per iteration");
    return;
  }
  state.SetItemsProcessed(state.iterations() * count);
  // An inverted rate: CPU seconds / component-ticks, shown with its unit (e.g. "66ns");
  // in JSON output the value is in seconds.
  state.counters["per_component_tick"] = benchmark::Counter(
      static_cast<double>(count), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_SchedulerEmptyTick(benchmark::State& state) { run_ticks(state, false); }
void BM_SchedulerEmptyTickLongNames(benchmark::State& state) { run_ticks(state, true); }

}  // namespace

BENCHMARK(BM_SchedulerEmptyTick)->ArgName("components")->Arg(1)->Arg(50)->Arg(200)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_SchedulerEmptyTickLongNames)->ArgName("components")->Arg(50)->Unit(benchmark::kNanosecond);
