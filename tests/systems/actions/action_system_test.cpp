// The c5m Action System: Action Tuples in simple and probabilistic Action Groups, and
// tuples that embed groups (hierarchy).
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "selfsim/action_system/action_group.hpp"
#include "selfsim/action_system/probabilistic_action_group.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim::action_system {
namespace {

// Counts the ticks each named action ran.
struct Counter {
  std::map<std::string, int> runs;
  std::vector<std::string> order;  // the action run on each tick (probabilistic groups)
  std::unique_ptr<Action> action(const std::string& name) {
    return std::make_unique<FunctionAction>([this, name](const ActionTick&) {
      ++runs[name];
      order.push_back(name);
    });
  }
};

Signal value_of(const double& v) {
  return [&v](const ActionTick&) { return v; };
}

TEST(SimpleActionGroup, RunsTuplesWhoseTriggerHoldsUntilTheirDoUntilSaysDone) {
  Counter counter;
  double trigger_a = 0.0, done_a = 0.0, trigger_b = 1.0;
  SimpleActionGroup group("g");
  group.add("a", value_of(trigger_a), value_of(done_a), counter.action("a"));
  group.add("b", value_of(trigger_b), never(), counter.action("b"));
  ActionTick tick;
  group.update(tick);
  EXPECT_EQ(group.active_names(), std::vector<std::string>{"b"});
  trigger_a = 1.0;
  group.update(tick);
  EXPECT_EQ(group.active_names(), (std::vector<std::string>{"a", "b"}));  // several at once
  trigger_a = 0.0;                                                        // the trigger starts, do-until ends
  group.update(tick);
  EXPECT_EQ(counter.runs["a"], 2);
  done_a = 1.0;
  group.update(tick);
  EXPECT_EQ(group.active_names(), std::vector<std::string>{"b"});
  EXPECT_EQ(counter.runs["a"], 2);
  EXPECT_EQ(counter.runs["b"], 4);
  EXPECT_EQ(group.find("a")->times_activated(), 1u);
}

TEST(SimpleActionGroup, RefusesTwoTuplesOfOneName) {
  SimpleActionGroup group("g");
  group.add("a", always(1), never(), nullptr);
  EXPECT_THROW(group.add("a", always(1), never(), nullptr), Error);
}

TEST(GroupAction, ATupleEmbeddingAGroupRunsItOnlyWhileActive) {
  Counter counter;
  double outer_trigger = 1.0, outer_done = 0.0;
  auto inner = std::make_unique<SimpleActionGroup>("inner");
  inner->add("leaf", always(1), never(), counter.action("leaf"));
  ActionGroup* inner_group = inner.get();
  SimpleActionGroup outer("outer");
  outer.add("compound", value_of(outer_trigger), value_of(outer_done), std::make_unique<GroupAction>(std::move(inner)));
  ActionTick tick;
  outer.update(tick);
  outer.update(tick);
  EXPECT_EQ(counter.runs["leaf"], 2);
  EXPECT_EQ(inner_group->active_names(), std::vector<std::string>{"leaf"});
  outer_done = 1.0;
  outer.update(tick);
  EXPECT_EQ(counter.runs["leaf"], 2);
  EXPECT_TRUE(inner_group->active_names().empty());  // stopping the tuple stopped its group
}

TEST(ProbabilisticActionGroup, RunsExactlyOneTupleAtATime) {
  Counter counter;
  ProbabilisticActionGroup group("p", {.seed = 3});
  for (const char* name : {"a", "b", "c"}) group.add(name, always(0.8), never(), counter.action(name));
  ActionTick tick;
  for (int i = 0; i < 500; ++i) {
    group.update(tick);
    EXPECT_LE(group.active_names().size(), 1u);
  }
  EXPECT_EQ(counter.order.size(), 500u);
}

TEST(ProbabilisticActionGroup, TheSameSeedGivesTheSameChoices) {
  auto run = [](std::uint64_t seed) {
    Counter counter;
    ProbabilisticActionGroup group("p", {.seed = seed, .fatigue_ticks = 20});
    for (const char* name : {"a", "b", "c"}) group.add(name, always(0.7), never(), counter.action(name));
    ActionTick tick;
    for (int i = 0; i < 300; ++i) group.update(tick);
    return counter.order;
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

TEST(ProbabilisticActionGroup, ALongRunningTupleTiresAndYieldsToAnEqualCompetitor) {
  Counter counter;
  ProbabilisticActionGroup group("p", {.seed = 1, .persistence = 1.0, .fatigue_ticks = 50});
  group.add("a", always(0.6), never(), counter.action("a"));
  group.add("b", always(0.6), never(), counter.action("b"));
  ActionTick tick;
  for (int i = 0; i < 400; ++i) group.update(tick);
  EXPECT_GT(counter.runs["a"], 50);
  EXPECT_GT(counter.runs["b"], 50);
  // ...but not every tick: the running tuple keeps the floor for a while (persistence).
  int switches = 0;
  for (std::size_t i = 1; i < counter.order.size(); ++i) switches += counter.order[i] != counter.order[i - 1];
  EXPECT_LT(switches, 40);
}

TEST(ProbabilisticActionGroup, KeepsARunningTupleAgainstAnEqualCompetitorUntilItTires) {
  // Re-drawing every tick would hand the floor over every few dozen ticks; the running
  // tuple keeps it until its persistence bonus has worn off past the challenge margin.
  Counter counter;
  ProbabilisticActionGroup group("p", {.seed = 1, .persistence = 1.0, .fatigue_ticks = 200});
  group.add("a", always(0.6), never(), counter.action("a"));
  group.add("b", always(0.6), never(), counter.action("b"));
  ActionTick tick;
  for (int i = 0; i < 210; ++i) group.update(tick);
  ASSERT_EQ(counter.order.size(), 210u);
  for (const auto& name : counter.order) EXPECT_EQ(name, counter.order.front());
  EXPECT_EQ(group.find(counter.order.front())->times_activated(), 1u);
  // Tired (score 0.6 - 0.05 per 10 ticks past 200, the competitor 0.6), it yields soon after.
  for (int i = 0; i < 60; ++i) group.update(tick);
  EXPECT_NE(counter.order.back(), counter.order.front());
}

TEST(ProbabilisticActionGroup, ATupleWhoseTriggerFallsStopsAtOnce) {
  Counter counter;
  double trigger_a = 0.9;
  ProbabilisticActionGroup group("p", {.seed = 4});
  group.add("a", value_of(trigger_a), never(), counter.action("a"));
  ActionTick tick;
  for (int i = 0; i < 5; ++i) group.update(tick);
  EXPECT_EQ(group.active_names(), std::vector<std::string>{"a"});
  trigger_a = 0.0;
  group.update(tick);
  EXPECT_TRUE(group.active_names().empty());
  EXPECT_EQ(counter.runs["a"], 5);
}

TEST(ProbabilisticActionGroup, RefusesANegativeChallengeMargin) {
  EXPECT_THROW(ProbabilisticActionGroup("p", {.challenge_margin = -0.1}), Error);
}

TEST(ProbabilisticActionGroup, ARisingTriggerTakesOverAndADoneTupleStops) {
  Counter counter;
  double trigger_b = 0.0, done_a = 0.0;
  ProbabilisticActionGroup group("p", {.seed = 2, .persistence = 0.3, .fatigue_ticks = 1000, .sharpness = 8.0});
  group.add("a", always(0.5), value_of(done_a), counter.action("a"));
  group.add("b", value_of(trigger_b), never(), counter.action("b"));
  ActionTick tick;
  for (int i = 0; i < 20; ++i) group.update(tick);
  EXPECT_EQ(group.active_names(), std::vector<std::string>{"a"});
  for (int i = 0; i < 10; ++i) {
    trigger_b = std::min(1.0, trigger_b + 0.2);
    group.update(tick);
  }
  for (int i = 0; i < 10; ++i) group.update(tick);
  EXPECT_EQ(group.active_names(), std::vector<std::string>{"b"});
  trigger_b = 0.0;
  done_a = 1.0;
  for (int i = 0; i < 5; ++i) group.update(tick);
  EXPECT_TRUE(group.active_names().empty());  // a is done, b no longer triggered
}

}  // namespace
}  // namespace selfsim::action_system
