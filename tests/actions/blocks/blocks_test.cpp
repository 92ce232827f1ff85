// actions.blocks: move_block whose destination is taken is achieved by a nested
// move_block in its own sub-context, and the parent's parameters are intact after it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../harness.hpp"

namespace selfsim::actions_test {
namespace {

using ::testing::ElementsAre;

struct Blocks : ::testing::Test {
  Blocks() {
    h.add("actions_blocks", "actions.blocks");
    h.world->add_block("a", {0.0, 0.0, 0.0});
    h.world->add_block("b", {0.3, 0.0, 0.0});
  }
  LibraryHarness h;
  const Eigen::Vector3d destination{0.3, 0.0, 0.0};
};

TEST_F(Blocks, ConditionsAlone) {
  ContextScope c = h.system().robot_context().begin_context("q");
  c->set("target", ref("a"));
  c->set("destination", destination);
  EXPECT_FALSE(h.executive().query("block_at", *c));
  EXPECT_FALSE(h.executive().query("block_clear", *c));
  c->set("destination", Eigen::Vector3d(0.0, 0.5, 0.0));
  EXPECT_TRUE(h.executive().query("block_clear", *c));
  c->set("destination", Eigen::Vector3d(0.0, 0.0, 0.0));
  EXPECT_TRUE(h.executive().query("block_at", *c));
  EXPECT_TRUE(h.executive().query("block_clear", *c));  // only the block itself is there
}

TEST_F(Blocks, AMoveToAFreePlaceIsOneMotion) {
  const auto& report = h.run("block_at", {{"target", ref("a")}, {"destination", Value{Eigen::Vector3d(0, 0.5, 0)}}});
  ASSERT_EQ(report.state, sa::ActivationState::Succeeded) << report.message;
  EXPECT_THAT(h.world->motion_log(), ElementsAre("move_block a"));
}

TEST_F(Blocks, TheBlockInTheWayIsMovedInItsOwnSubContextAndTheParentsParametersStayIntact) {
  ContextScope task = h.system().robot_context().begin_context("task");
  task->set("target", ref("a"));
  task->set("destination", destination);
  sa::Executive& e = h.executive();
  const auto id = e.activate("block_at", *task);
  const auto& report = e.run_until_done(id, 200, [&] { h.world->tick(); });
  ASSERT_EQ(report.state, sa::ActivationState::Succeeded) << report.message;
  ASSERT_THAT(h.world->motion_log(), ElementsAre("move_block b", "move_block a"));
  // The nested move took b to a free place beside the destination...
  EXPECT_TRUE(h.world->requests()[0].position->isApprox(Eigen::Vector3d(0.3, 0.1, 0.0)));
  // ...and the outer move, made after it, still read a and the original destination.
  EXPECT_EQ(h.world->requests()[1].target, ref("a"));
  EXPECT_TRUE(h.world->requests()[1].position->isApprox(destination));
  EXPECT_TRUE(h.world->object("a").position.isApprox(destination));
  EXPECT_TRUE(h.world->object("b").position.isApprox(Eigen::Vector3d(0.3, 0.1, 0.0)));
  EXPECT_EQ(task->get<ObjectRef>("target"), ref("a"));
  EXPECT_TRUE(task->get<Eigen::Vector3d>("destination").isApprox(destination));
  EXPECT_THAT(task->local_keys(), ElementsAre("destination", "target"));
}

TEST_F(Blocks, TwoBlocksInARowAreClearedRecursively) {
  h.world->add_block("c", {0.3, 0.1, 0.0});  // where b would go first
  const auto& report = h.run("block_at", {{"target", ref("a")}, {"destination", Value{destination}}});
  ASSERT_EQ(report.state, sa::ActivationState::Succeeded) << report.message;
  EXPECT_THAT(h.world->motion_log(), ElementsAre("move_block b", "move_block a"));  // b went to -y instead
  EXPECT_TRUE(h.world->object("b").position.isApprox(Eigen::Vector3d(0.3, -0.1, 0.0)));
}

}  // namespace
}  // namespace selfsim::actions_test
