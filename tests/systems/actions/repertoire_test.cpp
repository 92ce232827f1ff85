// The repertoire (libraries added all or nothing, names unique), the motion registry,
// conditions alone (query, label) and parameter bindings.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mini_domain.hpp"
#include "selfsim/context/context_tree.hpp"
#include "selfsim/segmentable_actions/error.hpp"
#include "selfsim/segmentable_actions/testing/test_world.hpp"

namespace selfsim::segmentable_actions {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using TestWorld = segmentable_actions::testing::TestWorld;

TEST(Condition, QueryReadsTheWorldThroughItsParameters) {
  TestWorld world;
  world.add_button("blue", {0, 0, 0}, false);
  world.add_button("green", {0.2, 0, 0}, true);
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  auto condition = mini::button_on();
  robot->set("target", ObjectRef{"blue"});
  EXPECT_FALSE(condition->is_met(*robot, world));
  EXPECT_EQ(condition->label(*robot), "button_on(blue)");
  robot->set("target", ObjectRef{"green"});
  EXPECT_TRUE(condition->is_met(*robot, world));
  robot->erase("target");
  EXPECT_FALSE(condition->is_met(*robot, world));
  EXPECT_EQ(condition->label(*robot), "button_on(?)");
}

TEST(Repertoire, AddsLibrariesAndRegistersTheirMotions) {
  Repertoire repertoire;
  repertoire.add(mini::library());
  EXPECT_THAT(repertoire.condition_names(), ElementsAre("button_on", "button_unlocked"));
  EXPECT_THAT(repertoire.segment_names(), ElementsAre("push_button", "unlock_button"));
  EXPECT_THAT(repertoire.motions(), ElementsAre("push"));
  std::vector<std::string> pushers;
  for (const auto& s : repertoire.segments_performing("push")) pushers.push_back(s->name());
  EXPECT_THAT(pushers, ElementsAre("push_button", "unlock_button"));
  EXPECT_TRUE(repertoire.segments_performing("wave").empty());
  EXPECT_TRUE(repertoire.dangling_names().empty());
}

TEST(Repertoire, RefusesANameAnotherLibraryHasAndKeepsNothingOfIt) {
  Repertoire repertoire;
  repertoire.add(mini::library());
  const auto version = repertoire.version();
  auto wave = std::make_shared<MotionSegment>(ActionSegment::Spec{"wave", "greeted", {}, {}, nullptr},
                                              MotionSpec{.motion = "wave", .target_key = ""});
  try {
    repertoire.add(ActionLibrary{"other", {}, {wave, mini::push_button()}});
    FAIL() << "expected a refusal";
  } catch (const SegmentableActionsError& e) {
    EXPECT_THAT(e.what(), HasSubstr("action library 'other' defines action segment 'push_button', which action "
                                    "library 'mini_buttons' already defines"));
  }
  EXPECT_EQ(repertoire.version(), version);
  EXPECT_EQ(repertoire.segment("wave"), nullptr);
  EXPECT_THAT(repertoire.motions(), ElementsAre("push"));
  EXPECT_THROW(repertoire.add(mini::library()), SegmentableActionsError);  // same library twice
}

TEST(Repertoire, RemovingALibraryRemovesItsMotions) {
  Repertoire repertoire;
  repertoire.add(mini::library());
  auto wave = std::make_shared<MotionSegment>(ActionSegment::Spec{"wave", "greeted", {}, {}, nullptr},
                                              MotionSpec{.motion = "wave", .target_key = ""});
  repertoire.add(ActionLibrary{"greetings", {}, {wave}});
  EXPECT_THAT(repertoire.motions(), ElementsAre("push", "wave"));
  EXPECT_THAT(repertoire.dangling_names(), ElementsAre(HasSubstr("goal 'greeted'")));
  EXPECT_TRUE(repertoire.remove("mini_buttons"));
  EXPECT_FALSE(repertoire.remove("mini_buttons"));
  EXPECT_THAT(repertoire.motions(), ElementsAre("wave"));
  EXPECT_THAT(repertoire.library_names(), ElementsAre("greetings"));
}

TEST(Repertoire, AConditionTriesItsOwnListFirstThenTheSegmentsWhoseGoalItIs) {
  Repertoire repertoire;
  auto c = std::make_shared<PredicateCondition>(Condition::Spec{"c", {}, {"listed"}, {}},
                                                [](const Context&, const WorldView&) { return false; });
  auto seg = [](const char* name, const char* goal) {
    return std::make_shared<MotionSegment>(ActionSegment::Spec{name, goal, {}, {}, nullptr},
                                           MotionSpec{.motion = "m", .target_key = ""});
  };
  repertoire.add(
      ActionLibrary{"lib", {c}, {seg("first", "c"), seg("other", "d"), seg("listed", "d"), seg("second", "c")}});
  std::vector<std::string> names;
  for (const auto& s : repertoire.segments_for(*c)) names.push_back(s->name());
  EXPECT_THAT(names, ElementsAre("listed", "first", "second"));
}

TEST(Binding, ReadsEveryValueFromTheParentBeforeWritingAny) {
  TestWorld world;
  world.add_door("door_1", "key_1", {0, 0, 0});
  world.add_key("key_1", {1, 0, 0});
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("target", ObjectRef{"door_1"});
  const BoundValues bound = resolve_bindings(
      {Binding::copy("door", "target"), Binding::related("target", "target", "key_of"),
       Binding::fixed("speed", Value{0.5}),
       Binding::computed("twice", "twice the speed",
                         [](const Context& parent, const WorldView&, std::string&) -> std::optional<Value> {
                           return Value{parent.get_or<double>("speed", 1.0) * 2};
                         })},
      *robot, world);
  ASSERT_FALSE(bound.error) << *bound.error;
  ASSERT_EQ(bound.values.size(), 4u);
  EXPECT_EQ(bound.values[0].second, Value{ObjectRef{"door_1"}});
  EXPECT_EQ(bound.values[1].second, Value{ObjectRef{"key_1"}});
  EXPECT_EQ(bound.values[3].second, Value{2.0});  // the parent's speed (none), not the new one
}

TEST(Binding, SaysWhyAValueCannotBeBound) {
  TestWorld world;
  world.add_button("blue", {0, 0, 0});
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("target", ObjectRef{"blue"});
  EXPECT_EQ(*resolve_bindings({Binding::related("target", "target", "lock_of")}, *robot, world).error,
            "cannot bind target := lock_of(target): blue has no lock_of");
  EXPECT_EQ(*resolve_bindings({Binding::copy("x", "missing")}, *robot, world).error,
            "cannot bind x := missing: no 'missing' parameter");
  robot->set("target", ObjectRef{"ghost"});
  EXPECT_EQ(*resolve_bindings({Binding::related("t", "target", "lock_of")}, *robot, world).error,
            "cannot bind t := lock_of(target): ghost is not in the world");
}

TEST(MotionSegment, CannotFinishWithoutItsParametersOrTheRightTarget) {
  TestWorld world;
  world.add_button("blue", {0, 0, 0});
  world.add_lock("red_lock", "blue", {0.1, 0, 0});
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  auto push = mini::push_button();
  EXPECT_EQ(*push->cannot_finish(*robot, world), "no 'target' parameter");
  robot->set("target", ObjectRef{"red_lock"});
  EXPECT_EQ(*push->cannot_finish(*robot, world), "red_lock is a lock, not a button");
  robot->set("target", ObjectRef{"nowhere"});
  EXPECT_EQ(*push->cannot_finish(*robot, world), "nowhere is not in the world");
  robot->set("target", "blue");
  EXPECT_EQ(*push->cannot_finish(*robot, world), "'target' is \"blue\" (string), not an object");
  robot->set("target", ObjectRef{"blue"});
  EXPECT_FALSE(push->cannot_finish(*robot, world));
  auto* motion = dynamic_cast<const MotionSegment*>(push.get());
  EXPECT_EQ(motion->make_request(*robot).describe(), "push on blue");
}

}  // namespace
}  // namespace selfsim::segmentable_actions
