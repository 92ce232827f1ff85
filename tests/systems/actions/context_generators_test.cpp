// Context generator modules answer from the robot's or the human's perspective and fill
// a (simulation) context with what they found (thesis 5.1.1, 5.2.1).
#include <gtest/gtest.h>

#include "mini_domain.hpp"
#include "selfsim/context/context_tree.hpp"
#include "selfsim/segmentable_actions/context_generators.hpp"
#include "selfsim/segmentable_actions/error.hpp"
#include "selfsim/segmentable_actions/testing/test_world.hpp"

namespace selfsim::segmentable_actions {
namespace {

using TestWorld = segmentable_actions::testing::TestWorld;

void table(TestWorld& world) {
  world.add_button("blue", {0.3, 0.0, 0.0});
  world.add_button("green", {0.3, 0.4, 0.0});
  world.add_button("yellow", {0.9, 0.0, 0.0});
  world.add_lock("red_lock", "blue", {0.3, 0.1, 0.0});
  world.set_agent(Agent::Robot, AgentState{{0, 0, 0}, {0.3, 0.38, 0.05}, std::nullopt, 0.6});
  world.set_agent(Agent::Human, AgentState{{0.9, 0.5, 0}, {0.31, 0.02, 0.05}, Eigen::Vector3d(1, 0, 0), 0.8});
}

std::string found_target(const ContextGenerator& g, const WorldView& w, Agent a) {
  auto found = g.generate(w, a);
  if (!found) return "none";
  return std::get<ObjectRef>(found->parameters.at(0).second).id;
}

TEST(NearestToHand, AnswersFromEachAgentsPerspective) {
  TestWorld world;
  table(world);
  NearestToHand near_button("button", 0.15);
  EXPECT_EQ(found_target(near_button, world, Agent::Robot), "green");
  EXPECT_EQ(found_target(near_button, world, Agent::Human), "blue");
  EXPECT_EQ(found_target(NearestToHand("button", 0.01), world, Agent::Human), "none");
  EXPECT_EQ(found_target(NearestToHand("lock", 0.15), world, Agent::Human), "red_lock");
  EXPECT_EQ(near_button.generate(world, Agent::Human)->summary, "blue (button) 0.0548 m from the human's hand");
}

TEST(PointedAt, FindsTheObjectOfAClassAlongThePointingDirection) {
  TestWorld world;
  table(world);
  PointedAt pointed("button", 0.2);
  EXPECT_EQ(found_target(pointed, world, Agent::Human), "yellow");
  EXPECT_EQ(found_target(pointed, world, Agent::Robot), "none");  // the robot is not pointing
}

TEST(WithinReach, OnlyObjectsTheAgentCanReach) {
  TestWorld world;
  table(world);
  EXPECT_EQ(found_target(WithinReach("button"), world, Agent::Robot), "green");
  world.object("green").position = {0.0, 0.9, 0.0};  // out of the robot's reach now
  EXPECT_EQ(found_target(WithinReach("button"), world, Agent::Robot), "blue");
}

TEST(Related, MapsTheFoundObjectThroughARelationAndKeepsTheDistance) {
  TestWorld world;
  table(world);
  Related locked(std::make_shared<NearestToHand>("lock", 0.15), "locks");
  const auto found = locked.generate(world, Agent::Human);
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(std::get<ObjectRef>(found->parameters.at(0).second).id, "blue");  // the button red_lock locks
  EXPECT_DOUBLE_EQ(found->distance, NearestToHand("lock", 0.15).generate(world, Agent::Human)->distance);
  EXPECT_EQ(found->summary, "blue, which red_lock (lock) 0.0949 m from the human's hand locks");
  EXPECT_EQ(locked.describe(), "what the nearest lock to the hand within 0.15 m locks");
  EXPECT_EQ(found_target(locked, world, Agent::Robot), "none");  // no lock near the robot's hand
  // A lock that locks nothing, or a relation the object lacks: nothing found.
  world.add(WorldObject{"loose_lock", "lock", {0.31, 0.03, 0.05}, {}});
  EXPECT_EQ(found_target(locked, world, Agent::Human), "none");
  EXPECT_THROW(Related(nullptr, "locks"), SegmentableActionsError);
}

TEST(ContextGenerator, TiesAreBrokenByIdAndAnUnseenAgentFindsNothing) {
  TestWorld world;
  world.add_button("b", {0.1, 0, 0});
  world.add_button("a", {-0.1, 0, 0});
  world.set_agent(Agent::Robot, AgentState{});
  EXPECT_EQ(found_target(NearestToHand("button", 0.5), world, Agent::Robot), "a");
  EXPECT_EQ(found_target(NearestToHand("button", 0.5), world, Agent::Human), "none");
}

TEST(ContextGenerator, FillsASimulationContextInWhichTheGoalIsEvaluated) {
  TestWorld world;
  table(world);
  Repertoire repertoire;
  repertoire.add(mini::library());
  // The human is seen pushing: which segments push, and does their context fit?
  std::vector<std::string> fitting;
  ContextTree tree;
  for (const auto& segment : repertoire.segments_performing("push")) {
    ContextScope sim = tree.begin_root("sim_" + segment->name());
    if (!segment->context_generator()->fill(*sim, world, Agent::Human)) continue;
    fitting.push_back(segment->name() + " on " + sim->get<ObjectRef>("target").id);
    // The goal, evaluated with the human's parameters: the human failed (blue is locked).
    auto goal = repertoire.condition(segment->goal());
    if (segment->name() == "push_button") {
      EXPECT_FALSE(goal->is_met(*sim, world));
    }
    if (segment->name() == "unlock_button") {
      EXPECT_EQ(goal->label(*sim), "button_unlocked(red_lock)");
    }
  }
  EXPECT_EQ(fitting, (std::vector<std::string>{"push_button on blue", "unlock_button on red_lock"}));
  ContextScope untouched = tree.begin_root("untouched");
  EXPECT_FALSE(NearestToHand("door", 0.2).fill(*untouched, world, Agent::Human));
  EXPECT_TRUE(untouched->local_keys().empty());
}

}  // namespace
}  // namespace selfsim::segmentable_actions
