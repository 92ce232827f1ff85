#include "selfsim/scheduler/scheduler.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "selfsim/log.hpp"

namespace selfsim {

using SteadyClock = std::chrono::steady_clock;

namespace {
double seconds_between(SteadyClock::time_point a, SteadyClock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
}  // namespace

Scheduler::Scheduler(SchedulerConfig config, Bus& bus, EventSink& events)
    : config_(config), bus_(bus), events_(events), dt_(1.0 / config.rate_hz) {
  if (!(config.rate_hz > 0.0) || !std::isfinite(config.rate_hz)) {
    throw Error("the scheduler's rate must be a positive number of ticks per second, not " +
                std::to_string(config.rate_hz));
  }
}

Scheduler::~Scheduler() { stop_all(); }

double Scheduler::now() const { return static_cast<double>(ticks()) * dt_; }

void Scheduler::add(ScheduledComponent component) {
  auto pos = std::upper_bound(components_.begin(), components_.end(), component.stage,
                              [](Stage s, const ScheduledComponent& c) { return s < c.stage; });
  components_.insert(pos, std::move(component));
}

void Scheduler::hand_over(ScheduledComponent component) {
  if (running_.load(std::memory_order_acquire) && !component.started) {
    try {
      component.component->start();
      component.started = true;
    } catch (const std::exception& e) {
      component.start_error = e.what();
    } catch (...) {
      component.start_error = "a non-standard exception";
    }
  }
  std::lock_guard lock(hand_over_mutex_);
  if (closed_) {
    // The run stopped while this one was starting: it never joins, so it stops here.
    if (component.started) {
      try {
        component.component->stop();
      } catch (const std::exception& e) {
        log().error("component '{}' failed while stopping: {}", component.name, e.what());
      } catch (...) {
        log().error("component '{}' failed while stopping", component.name);
      }
    }
    return;
  }
  handed_over_.push_back(std::move(component));
  has_handed_over_.store(true, std::memory_order_release);
}

void Scheduler::hold_before(std::uint64_t tick) {
  if (config_.clock != ClockKind::Sim) return;
  std::lock_guard lock(hold_mutex_);
  holds_.insert(tick);
  has_holds_.store(true, std::memory_order_release);
}

void Scheduler::release(std::uint64_t tick) {
  {
    std::lock_guard lock(hold_mutex_);
    if (auto it = holds_.find(tick); it != holds_.end()) holds_.erase(it);
    has_holds_.store(!holds_.empty(), std::memory_order_release);
  }
  hold_released_.notify_all();
}

void Scheduler::release_all() {
  {
    std::lock_guard lock(hold_mutex_);
    holds_.clear();
    has_holds_.store(false, std::memory_order_release);
  }
  hold_released_.notify_all();
}

void Scheduler::wait_for_holds() {
  if (!has_holds_.load(std::memory_order_acquire)) return;
  const std::uint64_t next = ticks();
  std::unique_lock lock(hold_mutex_);
  // Short waits: a stop request (a signal handler sets it) does not notify.
  while (!stop_requested() && !holds_.empty() && *holds_.begin() <= next) {
    hold_released_.wait_for(lock, std::chrono::milliseconds(50));
  }
}

void Scheduler::emit(const std::string& type, nlohmann::json payload) {
  events_.publish(Event{now(), type, "scheduler", std::move(payload)});
}

void Scheduler::start_component(ScheduledComponent& c) {
  if (c.started || c.failed) return;
  try {
    c.component->start();
    c.started = true;
    c.start_seq = next_start_seq_++;
  } catch (const std::exception& e) {
    fail(c, "start", e.what());
  } catch (...) {
    fail(c, "start", "a non-standard exception");
  }
}

void Scheduler::admit_handed_over() {
  if (!has_handed_over_.load(std::memory_order_acquire)) return;
  std::vector<ScheduledComponent> arrived;
  {
    std::lock_guard lock(hand_over_mutex_);
    arrived.swap(handed_over_);
    has_handed_over_.store(false, std::memory_order_release);
  }
  for (auto& c : arrived) {
    const std::string name = c.name;
    const std::string type = c.type;
    const Stage stage = c.stage;
    const std::string start_error = c.start_error;
    add(std::move(c));
    auto it = std::find_if(components_.begin(), components_.end(),
                           [&](const ScheduledComponent& x) { return x.name == name; });
    if (it->started) {
      it->start_seq = next_start_seq_++;
    } else if (!start_error.empty()) {
      fail(*it, "start", start_error);
    } else if (started_) {
      start_component(*it);
    }
    emit("component_joined", {{"component", name}, {"type", type}, {"stage", to_string(stage)}});
  }
}

void Scheduler::fail(ScheduledComponent& c, const std::string& phase, const std::string& what) {
  c.failed = true;
  c.failure = what;
  log().error("component '{}' ({}) failed in {}: {}; it is isolated and the run goes on", c.name, c.type, phase, what);
  emit("component_failed",
       {{"component", c.name}, {"type", c.type}, {"stage", to_string(c.stage)}, {"phase", phase}, {"error", what}});
  if (is_motor_path(c.stage)) hold_motor_path("component '" + c.name + "' failed: " + what);
}

void Scheduler::hold_motor_path(const std::string& reason) {
  nlohmann::json held = nlohmann::json::array();
  for (auto& c : components_) {
    if (!is_motor_path(c.stage)) continue;
    try {
      c.component->hold_last_safe_pose();
      held.push_back(c.name);
    } catch (const std::exception& e) {
      log().error("component '{}' could not hold its last safe pose: {}", c.name, e.what());
    } catch (...) {
      log().error("component '{}' could not hold its last safe pose", c.name);
    }
  }
  log().warn("holding the last safe pose: {}", reason);
  emit("motor_hold", {{"reason", reason}, {"components", held}});
}

void Scheduler::run_tick() {
  admit_handed_over();
  const std::uint64_t index = ticks();
  const double t = static_cast<double>(index) * dt_;
  const auto tick_start = SteadyClock::now();
  bus_.begin_tick(index);
  for (auto& c : components_) {
    if (c.failed) continue;
    TickContext context(t, dt_, index, events_, c.name, &stop_requested_);
    const auto begin = SteadyClock::now();
    try {
      c.component->tick(context);
    } catch (const std::exception& e) {
      fail(c, "tick", e.what());
    } catch (...) {
      fail(c, "tick", "a non-standard exception");
    }
    c.timing.add(seconds_between(begin, SteadyClock::now()));
  }
  clock_stats_.tick_time.add(seconds_between(tick_start, SteadyClock::now()));
  clock_stats_.ticks++;
  tick_.store(index + 1, std::memory_order_relaxed);
}

void Scheduler::tick_once() {
  if (!started_) {
    started_ = true;
    running_.store(true, std::memory_order_release);
    admit_handed_over();
    for (auto& c : components_) start_component(c);
  }
  run_tick();
}

std::uint64_t Scheduler::run() {
  if (!started_) {
    started_ = true;
    running_.store(true, std::memory_order_release);
    admit_handed_over();
    for (auto& c : components_) start_component(c);
  }
  const std::uint64_t limit =
      config_.duration_s > 0.0 ? static_cast<std::uint64_t>(std::llround(config_.duration_s * config_.rate_hz)) : 0;
  const auto period = std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(dt_));
  auto deadline = SteadyClock::now();
  while (!stop_requested() && (limit == 0 || ticks() < limit)) {
    if (config_.clock == ClockKind::Real) {
      std::this_thread::sleep_until(deadline);
      const auto woke = SteadyClock::now();
      clock_stats_.jitter.add(std::max(0.0, seconds_between(deadline, woke)));
    } else {
      wait_for_holds();
      if (stop_requested()) break;
    }
    run_tick();
    if (config_.clock == ClockKind::Real) {
      deadline += period;
      const auto finished = SteadyClock::now();
      if (finished > deadline) {
        clock_stats_.overruns++;
        deadline = finished;  // no burst of catch-up ticks after an overrun
      }
    }
  }
  const std::uint64_t ran = ticks();
  stop_all();
  return ran;
}

void Scheduler::stop_all() {
  if (stopped_ || !started_) return;
  // A component handed over after the last tick still joins, so that it is stopped with the rest:
  // an accepted hot add is never dropped without a trace because a stop came first. One handed
  // over from now on stops itself (hand_over).
  {
    std::lock_guard lock(hand_over_mutex_);
    closed_ = true;
    running_.store(false, std::memory_order_release);
  }
  admit_handed_over();
  stopped_ = true;
  std::vector<ScheduledComponent*> order;
  for (auto& c : components_) {
    if (c.started) order.push_back(&c);
  }
  std::sort(order.begin(), order.end(), [](auto* a, auto* b) { return a->start_seq > b->start_seq; });
  for (auto* c : order) {
    try {
      c->component->stop();
    } catch (const std::exception& e) {
      log().error("component '{}' failed while stopping: {}", c->name, e.what());
    } catch (...) {
      log().error("component '{}' failed while stopping", c->name);
    }
  }
}

std::string Scheduler::stats_table() const {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-22s %-28s %-9s %9s %10s %10s %10s  %s\n", "component", "type", "stage", "ticks",
                "mean us", "p99 us", "max us", "status");
  out += line;
  for (const auto& c : components_) {
    std::snprintf(line, sizeof line, "%-22s %-28s %-9s %9llu %10.2f %10.2f %10.2f  %s\n", c.name.c_str(),
                  c.type.c_str(), to_string(c.stage), static_cast<unsigned long long>(c.timing.count()),
                  c.timing.mean_s() * 1e6, c.timing.quantile_s(0.99) * 1e6, c.timing.max_s() * 1e6,
                  c.failed ? "failed" : "ok");
    out += line;
  }
  std::snprintf(line, sizeof line, "ticks %llu at %.1f Hz (%s clock): tick mean %.2f us, p99 %.2f us, max %.2f us",
                static_cast<unsigned long long>(clock_stats_.ticks), config_.rate_hz,
                config_.clock == ClockKind::Real ? "real" : "sim", clock_stats_.tick_time.mean_s() * 1e6,
                clock_stats_.tick_time.quantile_s(0.99) * 1e6, clock_stats_.tick_time.max_s() * 1e6);
  out += line;
  if (config_.clock == ClockKind::Real) {
    std::snprintf(line, sizeof line, "; overruns %llu; jitter mean %.1f us, p99 %.1f us, max %.1f us",
                  static_cast<unsigned long long>(clock_stats_.overruns), clock_stats_.jitter.mean_s() * 1e6,
                  clock_stats_.jitter.quantile_s(0.99) * 1e6, clock_stats_.jitter.max_s() * 1e6);
    out += line;
  }
  out += "\n";
  return out;
}

}  // namespace selfsim
