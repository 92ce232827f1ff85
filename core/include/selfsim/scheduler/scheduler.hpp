// The scheduler: runs components at a fixed rate in the ordered stages of stage.hpp
// (sense ... actuate), on a simulated clock (as fast as possible,
// deterministic) or the real clock (sleeps to each deadline, counts overruns and
// jitter). A component that throws is isolated and reported; if it is on the motor
// path, every motor-path component is told to hold its last safe pose. Components
// handed over from another thread (hot-add) are started on that thread and join at the
// next tick boundary, so a slow start() never delays a tick.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "selfsim/bus/bus.hpp"
#include "selfsim/component/component.hpp"
#include "selfsim/config/config.hpp"
#include "selfsim/events/event.hpp"
#include "selfsim/scheduler/tick_stats.hpp"

namespace selfsim {

// One component as the scheduler runs it.
struct ScheduledComponent {
  std::string name;
  std::string type;
  Stage stage = Stage::Act;
  std::shared_ptr<Component> component;
  bool started = false;
  bool failed = false;
  std::string start_error;      // a hand-over's start() threw this (reported when it joins)
  std::uint64_t start_seq = 0;  // order of starting; stop runs in reverse
  std::string failure;
  TickStats timing;
};

struct ClockStats {
  std::uint64_t ticks = 0;
  std::uint64_t overruns = 0;  // real clock: ticks that ended after the next deadline
  TickStats jitter;            // real clock: how late each tick started
  TickStats tick_time;         // wall time of whole ticks
};

class Scheduler {
 public:
  Scheduler(SchedulerConfig config, Bus& bus, EventSink& events);
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;
  ~Scheduler();

  // Before run(): adds a component (already configured). Order within a stage is the order of adding.
  void add(ScheduledComponent component);
  // From any thread but the tick thread: the component is started here (once the run has
  // started; before that, with the rest) and joins at the next tick boundary. A start that
  // throws is reported as the component's failure when it joins.
  void hand_over(ScheduledComponent component);

  // Simulated clock only: run() waits before running tick `tick` until release(tick), so
  // that what another thread hands over for that tick joins at exactly that tick (a
  // config's timeline). With the real clock ticks never wait and holds are ignored.
  void hold_before(std::uint64_t tick);
  void release(std::uint64_t tick);
  // Releases every hold (the run ends, or their producer gave up).
  void release_all();

  // Starts the components, ticks until the duration is reached or stop is requested, then
  // stops the components in reverse order. Returns the number of ticks run.
  std::uint64_t run();
  // Runs exactly one tick (starting the components first if needed). For tests and tools.
  void tick_once();
  // Stops the components in reverse order of starting (once); components handed over since the
  // last tick join first, so they are started and stopped like the rest.
  void stop_all();

  // Thread- and signal-safe: the current tick finishes, then run() returns.
  void request_stop() { stop_requested_.store(true, std::memory_order_relaxed); }
  [[nodiscard]] bool stop_requested() const { return stop_requested_.load(std::memory_order_relaxed); }

  [[nodiscard]] std::uint64_t ticks() const { return tick_.load(std::memory_order_relaxed); }
  [[nodiscard]] double dt() const { return dt_; }
  [[nodiscard]] double now() const;  // run time of the current tick
  [[nodiscard]] const std::vector<ScheduledComponent>& components() const { return components_; }
  [[nodiscard]] const ClockStats& clock_stats() const { return clock_stats_; }
  [[nodiscard]] const SchedulerConfig& config() const { return config_; }

  // The per-component timing table `selfsim run --stats` prints.
  [[nodiscard]] std::string stats_table() const;

 private:
  void start_component(ScheduledComponent& c);
  void admit_handed_over();
  void wait_for_holds();
  void run_tick();
  void fail(ScheduledComponent& c, const std::string& phase, const std::string& what);
  void hold_motor_path(const std::string& reason);
  void emit(const std::string& type, nlohmann::json payload);

  SchedulerConfig config_;
  Bus& bus_;
  EventSink& events_;
  double dt_;
  std::vector<ScheduledComponent> components_;  // sorted by stage, stable
  std::uint64_t next_start_seq_ = 1;
  std::mutex hand_over_mutex_;
  std::vector<ScheduledComponent> handed_over_;
  bool closed_ = false;  // stop_all began: hand-overs stop themselves (under hand_over_mutex_)
  std::atomic<bool> has_handed_over_{false};
  std::atomic<bool> running_{false};  // started_, readable from hand_over's thread
  std::mutex hold_mutex_;
  std::condition_variable hold_released_;
  std::multiset<std::uint64_t> holds_;
  std::atomic<bool> has_holds_{false};
  std::atomic<bool> stop_requested_{false};
  std::atomic<std::uint64_t> tick_{0};
  bool started_ = false;
  bool stopped_ = false;
  ClockStats clock_stats_;
};

}  // namespace selfsim
