// The run's shared Action System: one executive tick per scheduler tick whoever asks,
// and the finished activations of a tick for every consumer, not only the first caller.
#include <gtest/gtest.h>

#include "mini_domain.hpp"
#include "selfsim/segmentable_actions/service.hpp"
#include "selfsim/segmentable_actions/testing/test_world.hpp"

namespace selfsim::segmentable_actions {
namespace {

using TestWorld = segmentable_actions::testing::TestWorld;

struct Fixture {
  Fixture() {
    system.repertoire().add(mini::library());
    world->add_button("blue", {0.3, 0.0, 0.0});
    world->add_lock("red_lock", "blue", {0.3, 0.1, 0.0}, false);  // off: blue is unlocked
    system.bind(world, world);
  }
  std::shared_ptr<TestWorld> world = std::make_shared<TestWorld>();
  ActionSystemService system;
};

TEST(ActionSystemService, EveryCallerOfATickGetsItsFinishedReports) {
  Fixture f;
  const ActivationId id =
      f.system.executive()->activate("button_on", f.system.robot_context(), {{"target", Value{ObjectRef{"blue"}}}});
  std::uint64_t index = 1;
  std::vector<ActivationReport> first, second;
  for (; index < 50 && first.empty(); ++index) {
    bool ticked_first = false, ticked_second = true;
    first = f.system.tick(index, &ticked_first);    // the library component that runs first
    second = f.system.tick(index, &ticked_second);  // another consumer, later in the tick
    EXPECT_TRUE(ticked_first);
    EXPECT_FALSE(ticked_second);  // the executive ticked once
    EXPECT_EQ(first.size(), second.size());
    f.world->tick();
  }
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(first[0].id, id);
  EXPECT_EQ(second[0].id, id);  // the second consumer sees its report too
  EXPECT_EQ(second[0].state, ActivationState::Succeeded);
  EXPECT_EQ(f.system.tick(index - 1).size(), 1u);  // a third, still
  EXPECT_TRUE(f.system.tick(index).empty());       // the next tick finished nothing
}

TEST(ActionSystemService, FinishedSinceACursorHandsOutEachReportOnce) {
  Fixture f;
  EXPECT_TRUE(f.system.finished_since(0).reports.empty());
  const ActivationId id =
      f.system.executive()->activate("button_on", f.system.robot_context(), {{"target", Value{ObjectRef{"blue"}}}});
  for (std::uint64_t index = 1; index < 50; ++index) {
    (void)f.system.tick(index);
    f.world->tick();
  }
  const auto found = f.system.finished_since(0);
  ASSERT_EQ(found.reports.size(), 1u);
  EXPECT_EQ(found.reports[0].id, id);
  EXPECT_EQ(found.cursor, 1u);
  EXPECT_EQ(found.missed, 0u);
  EXPECT_TRUE(f.system.finished_since(found.cursor).reports.empty());
}

}  // namespace
}  // namespace selfsim::segmentable_actions
