// The scheduler: stage order, isolation of a throwing component, holding the pose on
// the motor path, real-clock pacing, stopping in reverse order, hand-over at a boundary.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "selfsim/events/event_log.hpp"
#include "selfsim/scheduler/scheduler.hpp"

using namespace selfsim;

namespace {

// Records what happens to it in a shared journal.
class Probe final : public Component {
 public:
  Probe(std::string name, std::vector<std::string>& journal, int throw_at_tick = -1)
      : name_(std::move(name)), journal_(journal), throw_at_tick_(throw_at_tick) {}
  void start() override { journal_.push_back("start " + name_); }
  void tick(TickContext& tick) override {
    if (static_cast<int>(tick.index()) == throw_at_tick_) throw std::runtime_error("encoder read failed");
    journal_.push_back("tick " + name_ + " " + std::to_string(tick.index()));
  }
  void stop() override { journal_.push_back("stop " + name_); }
  void hold_last_safe_pose() override { journal_.push_back("hold " + name_); }

 private:
  std::string name_;
  std::vector<std::string>& journal_;
  int throw_at_tick_;
};

// A driver whose device is not there: start() throws; it must never tick.
class BadStart final : public Component {
 public:
  void start() override { throw std::runtime_error("no such device /dev/ttyUSB9"); }
  void tick(TickContext&) override { ADD_FAILURE() << "ticked after failing to start"; }
};

ScheduledComponent slot(const std::string& name, Stage stage, std::shared_ptr<Component> c) {
  ScheduledComponent s;
  s.name = name;
  s.type = "test.probe";
  s.stage = stage;
  s.component = std::move(c);
  return s;
}

SchedulerConfig sim(double rate, double duration) {
  SchedulerConfig c;
  c.rate_hz = rate;
  c.duration_s = duration;
  c.clock = ClockKind::Sim;
  return c;
}

std::vector<std::string> types_of(const EventLog& log) {
  std::vector<std::string> types;
  for (const auto& e : log.events()) types.push_back(e.type);
  return types;
}

}  // namespace

TEST(Scheduler, RunsStagesInOrderWhateverTheOrderOfAdding) {
  Bus bus;
  EventLog log;
  std::vector<std::string> journal;
  Scheduler scheduler(sim(10, 0.1), bus, log);
  scheduler.add(slot("actuator", Stage::Actuate, std::make_shared<Probe>("actuator", journal)));
  scheduler.add(slot("sensor", Stage::Sense, std::make_shared<Probe>("sensor", journal)));
  scheduler.add(slot("percept", Stage::Perceive, std::make_shared<Probe>("percept", journal)));
  scheduler.add(slot("sensor2", Stage::Sense, std::make_shared<Probe>("sensor2", journal)));
  EXPECT_EQ(scheduler.run(), 1u);
  EXPECT_THAT(journal, ::testing::ElementsAre("start sensor", "start sensor2", "start percept", "start actuator",
                                              "tick sensor 0", "tick sensor2 0", "tick percept 0", "tick actuator 0",
                                              "stop actuator", "stop percept", "stop sensor2", "stop sensor"));
}

TEST(Scheduler, SimClockRunsTheWholeDurationAtTheRate) {
  Bus bus;
  EventLog log;
  std::vector<std::string> journal;
  Scheduler scheduler(sim(100, 2.0), bus, log);
  scheduler.add(slot("p", Stage::Sense, std::make_shared<Probe>("p", journal)));
  EXPECT_EQ(scheduler.run(), 200u);
  EXPECT_DOUBLE_EQ(scheduler.now(), 2.0);
}

TEST(Scheduler, ThrowingComponentIsIsolatedAndTheRunGoesOn) {
  Bus bus;
  EventLog log;
  log.keep_in_memory();
  std::vector<std::string> journal;
  Scheduler scheduler(sim(10, 0.5), bus, log);
  scheduler.add(slot("flaky", Stage::Perceive, std::make_shared<Probe>("flaky", journal, 2)));
  scheduler.add(slot("steady", Stage::Believe, std::make_shared<Probe>("steady", journal)));
  scheduler.add(slot("arm", Stage::Actuate, std::make_shared<Probe>("arm", journal)));
  EXPECT_EQ(scheduler.run(), 5u);
  EXPECT_EQ(std::count(journal.begin(), journal.end(), "tick steady 4"), 1);
  EXPECT_EQ(std::count(journal.begin(), journal.end(), "tick flaky 3"), 0);  // not ticked after failing
  EXPECT_EQ(std::count(journal.begin(), journal.end(), "hold arm"), 0);      // not on the motor path
  auto events = log.events();
  auto failed = std::find_if(events.begin(), events.end(), [](const Event& e) { return e.type == "component_failed"; });
  ASSERT_NE(failed, events.end());
  EXPECT_EQ(failed->payload["component"], "flaky");
  EXPECT_EQ(failed->payload["error"], "encoder read failed");
  EXPECT_DOUBLE_EQ(failed->t, 0.2);
  EXPECT_TRUE(scheduler.components()[0].failed);
}

TEST(Scheduler, MotorPathFailureMakesTheRobotHoldItsLastSafePose) {
  Bus bus;
  EventLog log;
  log.keep_in_memory();
  std::vector<std::string> journal;
  Scheduler scheduler(sim(10, 0.3), bus, log);
  scheduler.add(slot("motor", Stage::Motor, std::make_shared<Probe>("motor", journal, 1)));
  scheduler.add(slot("arm", Stage::Actuate, std::make_shared<Probe>("arm", journal)));
  scheduler.add(slot("sensor", Stage::Sense, std::make_shared<Probe>("sensor", journal)));
  scheduler.run();
  EXPECT_EQ(std::count(journal.begin(), journal.end(), "hold arm"), 1);
  EXPECT_EQ(std::count(journal.begin(), journal.end(), "hold sensor"), 0);
  EXPECT_THAT(types_of(log), ::testing::ElementsAre("component_failed", "motor_hold"));
  EXPECT_THAT(log.events()[1].payload["reason"].get<std::string>(), ::testing::HasSubstr("'motor' failed"));
}

TEST(Scheduler, ComponentThatFailsToStartIsIsolated) {
  Bus bus;
  EventLog log;
  log.keep_in_memory();
  Scheduler scheduler(sim(10, 0.2), bus, log);
  scheduler.add(slot("serial", Stage::Sense, std::make_shared<BadStart>()));
  EXPECT_EQ(scheduler.run(), 2u);
  ASSERT_EQ(log.events().size(), 1u);
  EXPECT_EQ(log.events()[0].payload["phase"], "start");
}

TEST(Scheduler, RealClockPacesTicksAndCountsOverruns) {
  class Slow final : public Component {
   public:
    void tick(TickContext& tick) override {
      if (tick.index() == 3) std::this_thread::sleep_for(std::chrono::milliseconds(40));
    }
  };
  Bus bus;
  EventLog log;
  SchedulerConfig config;
  config.rate_hz = 100;
  config.duration_s = 0.2;
  config.clock = ClockKind::Real;
  Scheduler scheduler(config, bus, log);
  scheduler.add(slot("slow", Stage::Sense, std::make_shared<Slow>()));
  const auto begin = std::chrono::steady_clock::now();
  EXPECT_EQ(scheduler.run(), 20u);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  EXPECT_GE(elapsed, 0.19);  // it sleeps to each deadline instead of running flat out
  EXPECT_GE(scheduler.clock_stats().overruns, 1u);
  EXPECT_EQ(scheduler.clock_stats().jitter.count(), 20u);
}

TEST(Scheduler, HandedOverComponentJoinsAtATickBoundary) {
  Bus bus;
  EventLog log;
  log.keep_in_memory();
  std::vector<std::string> journal;
  Scheduler scheduler(sim(10, 0), bus, log);
  scheduler.add(slot("a", Stage::Sense, std::make_shared<Probe>("a", journal)));
  scheduler.tick_once();
  scheduler.hand_over(slot("b", Stage::Act, std::make_shared<Probe>("b", journal)));
  EXPECT_EQ(scheduler.components().size(), 1u);  // not before the boundary
  scheduler.tick_once();
  EXPECT_THAT(journal, ::testing::ElementsAre("start a", "tick a 0", "start b", "tick a 1", "tick b 1"));
  EXPECT_EQ(log.events().at(0).type, "component_joined");
  scheduler.stop_all();
  EXPECT_EQ(journal.back(), "stop a");  // b started last, so it stopped first
}

TEST(Scheduler, AComponentHandedOverJustBeforeAStopStillJoinsAndIsStopped) {
  Bus bus;
  EventLog log;
  log.keep_in_memory();
  std::vector<std::string> journal;
  Scheduler scheduler(sim(10, 0), bus, log);
  scheduler.add(slot("a", Stage::Sense, std::make_shared<Probe>("a", journal)));
  scheduler.tick_once();
  scheduler.hand_over(slot("late", Stage::Act, std::make_shared<Probe>("late", journal)));
  scheduler.request_stop();
  EXPECT_EQ(scheduler.run(), 1u);  // no tick after the stop
  EXPECT_THAT(journal, ::testing::ElementsAre("start a", "tick a 0", "start late", "stop late", "stop a"));
  ASSERT_FALSE(log.events().empty());
  EXPECT_EQ(log.events().back().type, "component_joined");
}

TEST(Scheduler, AHandedOverComponentStartsOnTheCallersThreadAndNoTickWaitsForIt) {
  // A driver's start() can block (a connect timeout); at 200 Hz ~60 ticks fit in its 300 ms.
  class SlowStart final : public Component {
   public:
    explicit SlowStart(std::thread::id& started_on) : started_on_(started_on) {}
    void start() override {
      started_on_ = std::this_thread::get_id();
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    }
    void tick(TickContext&) override {}

   private:
    std::thread::id& started_on_;
  };
  Bus bus;
  EventLog log;
  SchedulerConfig real;
  real.rate_hz = 200;
  real.clock = ClockKind::Real;
  Scheduler scheduler(real, bus, log);
  std::vector<std::string> journal;
  scheduler.add(slot("a", Stage::Sense, std::make_shared<Probe>("a", journal)));
  std::thread ticking([&] { scheduler.run(); });
  while (scheduler.ticks() < 2) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::thread::id started_on;
  const std::uint64_t before = scheduler.ticks();
  scheduler.hand_over(slot("driver", Stage::Actuate, std::make_shared<SlowStart>(started_on)));
  const std::uint64_t during = scheduler.ticks() - before;
  scheduler.request_stop();
  ticking.join();
  EXPECT_EQ(started_on, std::this_thread::get_id());
  EXPECT_GE(during, 30u) << "the tick thread waited for a hot-added component's start()";
}

TEST(Scheduler, AHandedOverComponentWhoseStartThrowsIsIsolatedWhenItJoins) {
  Bus bus;
  EventLog log;
  log.keep_in_memory();
  std::vector<std::string> journal;
  Scheduler scheduler(sim(10, 0), bus, log);
  scheduler.add(slot("a", Stage::Sense, std::make_shared<Probe>("a", journal)));
  scheduler.tick_once();
  scheduler.hand_over(slot("bad", Stage::Actuate, std::make_shared<BadStart>()));
  scheduler.tick_once();
  scheduler.tick_once();
  const auto types = types_of(log);
  EXPECT_THAT(types, ::testing::Contains("component_failed"));
  EXPECT_THAT(types, ::testing::Contains("motor_hold"));  // it was on the motor path
}

TEST(Scheduler, AComponentStillStartingWhenTheRunStopsIsStoppedAndNeverTicks) {
  // Its start() is under way on the hot-add thread when the run stops.
  class Gated final : public Component {
   public:
    Gated(std::vector<std::string>& journal, std::mutex& m, std::atomic<bool>& entered, std::atomic<bool>& gate)
        : journal_(journal), m_(m), entered_(entered), gate_(gate) {}
    void start() override {
      entered_ = true;
      while (!gate_) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      std::lock_guard lock(m_);
      journal_.push_back("start gated");
    }
    void tick(TickContext&) override {
      std::lock_guard lock(m_);
      journal_.push_back("tick gated");
    }
    void stop() override {
      std::lock_guard lock(m_);
      journal_.push_back("stop gated");
    }

   private:
    std::vector<std::string>& journal_;
    std::mutex& m_;
    std::atomic<bool>& entered_;
    std::atomic<bool>& gate_;
  };
  Bus bus;
  EventLog log;
  std::vector<std::string> journal, unused;
  std::mutex m;
  std::atomic<bool> entered{false}, gate{false};
  Scheduler scheduler(sim(10, 0), bus, log);
  scheduler.add(slot("a", Stage::Sense, std::make_shared<Probe>("a", unused)));
  scheduler.tick_once();
  std::thread hot(
      [&] { scheduler.hand_over(slot("gated", Stage::Act, std::make_shared<Gated>(journal, m, entered, gate))); });
  while (!entered) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  scheduler.stop_all();
  gate = true;
  hot.join();
  std::lock_guard lock(m);
  EXPECT_THAT(journal, ::testing::ElementsAre("start gated", "stop gated"));
}

TEST(Scheduler, SimClockWaitsAtAHeldTickUntilItIsReleased) {
  Bus bus;
  EventLog log;
  std::vector<std::string> journal;
  std::mutex journal_mutex;
  class Counting final : public Component {
   public:
    Counting(std::vector<std::string>& j, std::mutex& m) : j_(j), m_(m) {}
    void tick(TickContext& tick) override {
      std::lock_guard lock(m_);
      j_.push_back("tick late " + std::to_string(tick.index()));
    }

   private:
    std::vector<std::string>& j_;
    std::mutex& m_;
  };
  Scheduler scheduler(sim(100, 1.0), bus, log);
  scheduler.hold_before(30);
  std::thread ticking([&] { scheduler.run(); });
  while (scheduler.ticks() < 30) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(scheduler.ticks(), 30u) << "a held tick ran before it was released";
  scheduler.hand_over(slot("late", Stage::Act, std::make_shared<Counting>(journal, journal_mutex)));
  scheduler.release(30);
  ticking.join();
  EXPECT_EQ(scheduler.ticks(), 100u);
  ASSERT_FALSE(journal.empty());
  EXPECT_EQ(journal.front(), "tick late 30");
  EXPECT_EQ(journal.size(), 70u);
}

TEST(Scheduler, StopRequestEndsTheRunAfterTheCurrentTick) {
  class Stopper final : public Component {
   public:
    explicit Stopper(Scheduler*& s) : s_(s) {}
    void tick(TickContext& tick) override {
      if (tick.index() == 4) s_->request_stop();
    }

   private:
    Scheduler*& s_;
  };
  Bus bus;
  EventLog log;
  Scheduler* self = nullptr;
  Scheduler scheduler(sim(10, 0), bus, log);
  self = &scheduler;
  scheduler.add(slot("stopper", Stage::Sense, std::make_shared<Stopper>(self)));
  EXPECT_EQ(scheduler.run(), 5u);
}

TEST(TickStats, QuantilesAreOrderedAndBounded) {
  TickStats stats;
  for (int i = 1; i <= 1000; ++i) stats.add(i * 1e-6);
  EXPECT_EQ(stats.count(), 1000u);
  EXPECT_NEAR(stats.mean_s(), 500.5e-6, 1e-9);
  EXPECT_NEAR(stats.quantile_s(0.5), 500e-6, 30e-6);
  EXPECT_NEAR(stats.quantile_s(0.99), 990e-6, 60e-6);
  EXPECT_LE(stats.quantile_s(1.0), stats.max_s());
}
