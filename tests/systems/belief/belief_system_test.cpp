// The Belief System: the ring buffer, a belief's history (value at t, over [t0, t1]),
// the merge metrics, merging vs creating, culling, change events and determinism.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "seen.hpp"
#include "selfsim/belief_system/belief_system.hpp"

using namespace selfsim;
using namespace selfsim::belief_system;
using selfsim::perception_system::PerceptCollection;

namespace {

using selfsim::belief_system::testing::seen;

std::vector<std::string> kinds(const std::vector<BeliefEvent>& events) {
  std::vector<std::string> out;
  for (const auto& e : events) out.push_back(std::string(to_string(e.kind)) + ":" + e.id);
  return out;
}

}  // namespace

TEST(RingBuffer, KeepsTheNewestAndReusesSlots) {
  RingBuffer<int> r(3);
  EXPECT_TRUE(r.empty());
  for (int i = 1; i <= 5; ++i) r.push(i);
  EXPECT_EQ(r.size(), 3u);
  EXPECT_EQ(r.oldest(), 3);
  EXPECT_EQ(r.newest(), 5);
  EXPECT_EQ(r[1], 4);
  EXPECT_THROW((void)r.at(3), Error);
  EXPECT_THROW(RingBuffer<int>(0), Error);
}

TEST(Belief, AnswersTheValueAtATimeAndOverAnInterval) {
  PerceptCollection c = seen(0.0, "button", {0.3, 0.1, 0});
  c.lit = false;
  Belief b("button_1", c, 8);
  for (int i = 1; i <= 10; ++i) {
    PerceptCollection next = seen(0.1 * i, "button", {0.3 + 0.01 * i, 0.1, 0});
    if (i == 5) next.lit = true;  // lights at 0.5 s; later readings carry no lit state
    EXPECT_TRUE(b.update(next));
  }
  EXPECT_EQ(b.history().size(), 8u);  // bounded
  EXPECT_EQ(b.lit(), std::optional<bool>(true));
  EXPECT_EQ(b.lit_at(0.75), std::optional<bool>(true));
  // The unlit reading at 0 has left the ring, but the belief's state then is kept.
  EXPECT_EQ(b.lit_at(0.45), std::optional<bool>(false));
  EXPECT_EQ(b.lit_at(-0.1), std::nullopt);  // before the belief existed
  ASSERT_TRUE(b.at(0.55));
  EXPECT_DOUBLE_EQ(b.at(0.55)->t, 0.5);
  EXPECT_EQ(b.at(0.25), nullptr);  // before the oldest kept
  EXPECT_NEAR(b.position_at(0.65)->x(), 0.36, 1e-12);
  const auto window = b.between(0.35, 0.75);
  ASSERT_EQ(window.size(), 4u);
  EXPECT_NEAR(window.front()->t, 0.4, 1e-12);
  EXPECT_NEAR(window.back()->t, 0.7, 1e-12);
  EXPECT_FALSE(b.update(seen(0.2, "button", {0, 0, 0})));  // out of order: refused
  EXPECT_EQ(b.updates(), 11u);
  EXPECT_DOUBLE_EQ(b.created_t(), 0.0);
  EXPECT_DOUBLE_EQ(b.updated_t(), 1.0);
}

TEST(Belief, KeepsItsMergedStateForItsStateHistoryHoweverManyPartialReadingsCome) {
  // A lit button, then 200 readings (20 s at 10 Hz) that carry only a position, as a
  // camera that cannot judge the cap under a hand's shadow gives: what the belief said
  // 2 s ago and now is what it knew, not "unknown" because the readings were partial.
  PerceptCollection first = seen(0.0, "button", {0.3, 0.1, 0});
  first.lit = true;
  Belief b("button_1", first, 4, 3.0);
  for (int i = 1; i <= 200; ++i) ASSERT_TRUE(b.update(seen(0.1 * i, "button", {0.3, 0.1, 0})));
  EXPECT_EQ(b.lit(), std::optional<bool>(true));
  EXPECT_EQ(b.lit_at(20.0), b.lit());
  EXPECT_EQ(b.lit_at(18.0), std::optional<bool>(true));
  EXPECT_EQ(b.lit_at(16.0), std::nullopt);  // older than its 3 s: not kept
  // The state history is counted in time: a burst of readings does not shorten it.
  Belief burst("button_2", first, 4, 3.0);
  for (int i = 1; i <= 1000; ++i) {
    PerceptCollection c = seen(0.001 * i, "button", {0.3, 0.1, 0});
    c.lit = i < 500;
    ASSERT_TRUE(burst.update(c));
  }
  EXPECT_EQ(burst.lit_at(0.25), std::optional<bool>(true));
  EXPECT_EQ(burst.lit_at(0.75), std::optional<bool>(false));
  EXPECT_THROW(Belief("button_3", first, 4, -1.0), Error);
}

TEST(MergeMetric, DistanceTypeAndIdHint) {
  Belief b("button_1", seen(0, "button", {0, 0, 0}), 4);
  DistanceMetric d(0.1);
  EXPECT_NEAR(d.cost(b, seen(0, "button", {0.05, 0, 0})), 0.5, 1e-12);
  EXPECT_EQ(d.cost(b, seen(0, "button", {0.2, 0, 0})), kNoMerge);
  PerceptCollection unplaced = seen(0, "button", {0, 0, 0});
  unplaced.position.reset();
  EXPECT_EQ(d.cost(b, unplaced), kNoMerge);
  EXPECT_THROW(DistanceMetric(0.0), Error);

  TypeCompatibilityMetric t(std::vector<std::pair<std::string, std::string>>{{"button", "lock"}});
  EXPECT_EQ(t.cost(b, seen(0, "lock", {0, 0, 0})), 0.0);
  EXPECT_EQ(TypeCompatibilityMetric().cost(b, seen(0, "lock", {0, 0, 0})), kNoMerge);
  EXPECT_EQ(TypeCompatibilityMetric().cost(b, seen(0, "", {0, 0, 0})), 0.0);

  PerceptCollection hinted = seen(0, "button", {0, 0, 0});
  hinted.id_hint = "b2";
  Belief hb(
      "b1",
      [] {
        PerceptCollection c = seen(0, "button", {0, 0, 0});
        c.id_hint = "b1";
        return c;
      }(),
      4);
  EXPECT_EQ(IdHintMetric().cost(hb, hinted), kNoMerge);
  EXPECT_EQ(IdHintMetric().cost(b, hinted), 0.0);
}

TEST(BeliefSystem, MergesNearbyReadingsAndCreatesBeliefsForTheRest) {
  BeliefSystem system;
  std::vector<BeliefEvent> events;
  std::vector<PerceptCollection> tick1 = {seen(0, "button", {0.3, 0.1, 0}), seen(0, "block", {0, 0.4, 0})};
  system.update(tick1, 0.0, events);
  EXPECT_THAT(kinds(events), ::testing::ElementsAre("created:button_1", "created:block_1"));
  events.clear();
  std::vector<PerceptCollection> tick2 = {seen(0.1, "block", {0.01, 0.4, 0}), seen(0.1, "button", {0.31, 0.1, 0})};
  system.update(tick2, 0.1, events);
  EXPECT_TRUE(events.empty());  // moved 1 cm: below the move threshold
  EXPECT_EQ(system.size(), 2u);
  EXPECT_EQ(system.find("button_1")->updates(), 2u);
  EXPECT_NEAR(system.find("block_1")->position()->x(), 0.01, 1e-12);
}

TEST(BeliefSystem, CloseReadingsOfDifferentClassesStayTwoBeliefs) {
  BeliefSystem system;
  std::vector<BeliefEvent> events;
  std::vector<PerceptCollection> c = {seen(0, "button", {0.30, 0.1, 0}), seen(0, "lock", {0.32, 0.1, 0})};
  for (int i = 0; i < 5; ++i) {
    for (auto& x : c) x.t = 0.1 * i;
    system.update(c, 0.1 * i, events);
  }
  EXPECT_EQ(system.size(), 2u);
  EXPECT_EQ(system.find("button_1")->updates(), 5u);
  EXPECT_EQ(system.find("lock_1")->updates(), 5u);
}

TEST(BeliefSystem, TwoSensorsUpdateOneBeliefButOneSensorCannotTwice) {
  BeliefSystem system;
  std::vector<BeliefEvent> events;
  std::vector<PerceptCollection> c = {seen(0, "hand", {0.5, 0, 0}, "camera"), seen(0, "hand", {0.51, 0, 0}, "mocap")};
  system.update(c, 0.0, events);
  EXPECT_EQ(system.size(), 1u);
  EXPECT_EQ(system.find("hand_1")->sensors(), (std::vector<std::string>{"camera", "mocap"}));
  std::vector<PerceptCollection> two = {seen(0.1, "hand", {0.5, 0, 0}), seen(0.1, "hand", {0.52, 0, 0})};
  system.update(two, 0.1, events);
  EXPECT_EQ(system.size(), 2u);  // one camera saw two hands
}

TEST(BeliefSystem, CullsBeliefsNotUpdatedForAWhile) {
  BeliefSystemOptions options;
  options.cull_after_s = 0.5;
  BeliefSystem system(options);
  std::vector<BeliefEvent> events;
  std::vector<PerceptCollection> both = {seen(0, "button", {0, 0, 0}), seen(0, "block", {1, 0, 0})};
  system.update(both, 0.0, events);
  for (int i = 1; i <= 10; ++i) {
    std::vector<PerceptCollection> one = {seen(0.1 * i, "button", {0, 0, 0})};
    events.clear();
    system.update(one, 0.1 * i, events);
    if (i == 6) {
      EXPECT_THAT(kinds(events), ::testing::ElementsAre("culled:block_1"));
      EXPECT_EQ(events[0].state.object_class, "block");
    } else {
      EXPECT_TRUE(events.empty()) << i;
    }
  }
  EXPECT_EQ(system.snapshot(1.0).culled, 1u);
  events.clear();
  system.cull(2.0, events);
  EXPECT_THAT(kinds(events), ::testing::ElementsAre("culled:button_1"));
}

TEST(BeliefSystem, ReportsStateChanges) {
  BeliefSystem system;
  std::vector<BeliefEvent> events;
  PerceptCollection c = seen(0, "button", {0.3, 0.1, 0});
  c.lit = false;
  c.colour_name = "red";
  system.update(std::span(&c, 1), 0.0, events);
  events.clear();
  c.t = 0.1;
  c.lit = true;
  c.position = Eigen::Vector3d(0.37, 0.1, 0);
  system.update(std::span(&c, 1), 0.1, events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, BeliefEvent::Kind::Changed);
  EXPECT_THAT(events[0].changed, ::testing::ElementsAre("lit", "position"));
  EXPECT_EQ(events[0].state.lit, std::optional<bool>(true));
}

TEST(BeliefSystem, UsesIdHintsAndNumbersTheRest) {
  BeliefSystem system;
  std::vector<BeliefEvent> events;
  PerceptCollection a = seen(0, "button", {0, 0, 0});
  a.id_hint = "red_button";
  PerceptCollection b = seen(0, "button", {1, 0, 0});
  PerceptCollection c = seen(0, "", {2, 0, 0});
  std::vector<PerceptCollection> all = {a, b, c};
  system.update(all, 0.0, events);
  EXPECT_THAT(kinds(events), ::testing::ElementsAre("created:red_button", "created:button_1", "created:object_1"));
  const BeliefSnapshot snap = system.snapshot(0.0);
  ASSERT_EQ(snap.beliefs.size(), 3u);
  EXPECT_EQ(snap.beliefs[0].id, "button_1");  // ascending id
  EXPECT_NE(snap.find("red_button"), nullptr);
  EXPECT_EQ(snap.find("nope"), nullptr);
}

TEST(BeliefSystem, IgnoresWeakAndNonFiniteCollections) {
  BeliefSystem system;
  std::vector<BeliefEvent> events;
  PerceptCollection weak = seen(0, "button", {0, 0, 0});
  weak.evaluations = {{"visual", 0.2}};
  PerceptCollection bad = seen(0, "button", {std::numeric_limits<double>::quiet_NaN(), 0, 0});
  std::vector<PerceptCollection> all = {weak, bad};
  system.update(all, 0.0, events);
  EXPECT_EQ(system.size(), 0u);
  EXPECT_EQ(system.snapshot(0.0).ignored, 2u);
}

TEST(BeliefSystem, IsDeterministic) {
  auto run = [] {
    BeliefSystem system;
    std::vector<BeliefEvent> events;
    for (int tick = 0; tick < 20; ++tick) {
      std::vector<PerceptCollection> c;
      for (int k = 0; k < 10; ++k)
        c.push_back(seen(0.05 * tick, k % 2 ? "button" : "block", {0.05 * k, 0.001 * tick, 0}));
      system.update(c, 0.05 * tick, events);
    }
    return kinds(events);
  };
  EXPECT_EQ(run(), run());
}

TEST(BeliefSystem, RefusesBadOptions) {
  BeliefSystemOptions o;
  o.cull_after_s = 0;
  EXPECT_THROW(BeliefSystem{o}, Error);
  EXPECT_THROW(BeliefSystem(BeliefSystemOptions{}, {}), Error);
}

#include "selfsim/belief_system/belief_world_view.hpp"

TEST(BeliefWorldView, ShowsBeliefsAsWorldObjectsAndHandsAsAgents) {
  BeliefSystem system;
  std::vector<BeliefEvent> events;
  PerceptCollection button = seen(0, "button", {0.3, 0.1, 0});
  button.lit = true;
  button.colour_name = "red";
  PerceptCollection hand = seen(0, "hand", {0.6, 0.3, 0.1}, "mocap");
  hand.agent = "human";
  std::vector<PerceptCollection> all = {button, hand};
  system.update(all, 0.0, events);

  segmentable_actions::AgentState human;
  human.base = Eigen::Vector3d(1, 0, 0);
  BeliefWorldView world(human);
  world.update(system.snapshot(0.0));
  const auto* b = world.find("button_1");
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->object_class, "button");
  EXPECT_TRUE(b->flag("lit"));
  EXPECT_EQ(std::get<std::string>(*b->property("colour")), "red");
  EXPECT_EQ(world.find("hand_1"), nullptr);  // an agent, not an object
  int count = 0;
  world.visit([&](const segmentable_actions::WorldObject&) { ++count; });
  EXPECT_EQ(count, 1);
  auto agent = world.agent(segmentable_actions::Agent::Human);
  ASSERT_TRUE(agent);
  EXPECT_EQ(agent->hand, Eigen::Vector3d(0.6, 0.3, 0.1));
  EXPECT_EQ(agent->base, Eigen::Vector3d(1, 0, 0));
  EXPECT_FALSE(world.agent(segmentable_actions::Agent::Robot));
}
