// Parameter remapping for sub-contexts: copies, live aliases, and the thesis's examples
// (open the door -> unlock it with the key for that door; the same goal evaluated in a
// simulation context).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "../../support/thrown.hpp"
#include "selfsim/context/context_tree.hpp"

namespace selfsim {
namespace {

using test_support::thrown_message;
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

TEST(ContextRemap, CopyRemapSetsTheChildKeyFromTheParent) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("target", ObjectRef{"button_1"});
  robot->set("lock_of_target", ObjectRef{"lock_1"});

  ContextScope unlock = robot->begin_context("unlock", {{"target", "lock_of_target"}});
  EXPECT_EQ(unlock->get<ObjectRef>("target"), ObjectRef{"lock_1"});
  EXPECT_TRUE(unlock->contains_local("target"));
  EXPECT_EQ(robot->get<ObjectRef>("target"), ObjectRef{"button_1"});  // the parent is untouched

  // A copy is a snapshot: a later change in the parent is not followed.
  robot->set("lock_of_target", ObjectRef{"lock_9"});
  EXPECT_EQ(unlock->get<ObjectRef>("target"), ObjectRef{"lock_1"});
}

TEST(ContextRemap, RemapReadsThroughTheParentsChain) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("lock_of_target", ObjectRef{"lock_1"});
  ContextScope middle = robot->begin_context("middle");
  ContextScope unlock = middle->begin_context("unlock", {Remap::copy("target", "lock_of_target")});
  EXPECT_EQ(unlock->get<ObjectRef>("target"), ObjectRef{"lock_1"});
}

TEST(ContextRemap, FailedCopyRemapOpensNothing) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("target", ObjectRef{"button_1"});
  const std::string message = thrown_message<ContextError>([&] {
    (void)robot->begin_context("unlock", {{"target", "lock_of_target"}});
  });
  EXPECT_THAT(message, AllOf(HasSubstr("cannot open 'robot/unlock'"), HasSubstr("maps 'target' to 'lock_of_target'"),
                             HasSubstr("not set in 'robot'")));
  EXPECT_THAT(robot->child_names(), IsEmpty());
  EXPECT_THAT(tree.paths(), ElementsAre("robot"));
}

TEST(ContextRemap, SetFromParentCopiesUnderAnotherName) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("key_of_door", ObjectRef{"key_3"});
  ContextScope child = robot->begin_context("get_key");
  child->set_from_parent("target", "key_of_door");
  EXPECT_EQ(child->get<ObjectRef>("target"), ObjectRef{"key_3"});
  EXPECT_FALSE(robot->contains("target"));

  EXPECT_THAT(thrown_message<ContextError>([&] { child->set_from_parent("target", "nothing"); }),
              AllOf(HasSubstr("context 'robot': key 'nothing' is missing")));
  EXPECT_EQ(child->get<ObjectRef>("target"), ObjectRef{"key_3"});  // unchanged by the failure
  EXPECT_THAT(thrown_message<ContextError>([&] { robot->set_from_parent("target", "key_of_door"); }),
              HasSubstr("is a root"));
}

TEST(ContextRemap, AliasFollowsTheParentLive) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("target", ObjectRef{"button_1"});
  robot->set("lock_of_target", ObjectRef{"lock_1"});
  ContextScope unlock = robot->begin_context("unlock", {Remap::alias("target", "lock_of_target")});
  ContextScope grandchild = unlock->begin_context("reach");

  EXPECT_EQ(unlock->get<ObjectRef>("target"), ObjectRef{"lock_1"});
  EXPECT_EQ(grandchild->get<ObjectRef>("target"), ObjectRef{"lock_1"});  // descendants see the alias
  EXPECT_EQ(robot->get<ObjectRef>("target"), ObjectRef{"button_1"});

  robot->set("lock_of_target", ObjectRef{"lock_2"});  // e.g. the belief was updated
  EXPECT_EQ(unlock->get<ObjectRef>("target"), ObjectRef{"lock_2"});
  EXPECT_EQ(grandchild->get<ObjectRef>("target"), ObjectRef{"lock_2"});
  EXPECT_THAT(unlock->local_keys(), ElementsAre("target"));
}

TEST(ContextRemap, AliasToTheSameNameIsAPlainFallBack) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("target", 1);
  ContextScope child = robot->begin_context("child");
  child->alias("target", "target");  // resolves from the parent on: no cycle
  EXPECT_EQ(child->get<std::int64_t>("target"), 1);
}

TEST(ContextRemap, AliasChainsAndOverrides) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("door", ObjectRef{"door_1"});
  ContextScope a = robot->begin_context("a");
  a->alias("thing", "door");
  ContextScope b = a->begin_context("b");
  b->alias("target", "thing");  // target -> a's thing -> robot's door
  EXPECT_EQ(b->get<ObjectRef>("target"), ObjectRef{"door_1"});

  b->set("target", ObjectRef{"other"});  // a local value replaces the alias
  EXPECT_EQ(b->get<ObjectRef>("target"), ObjectRef{"other"});
  EXPECT_TRUE(b->erase("target"));
  EXPECT_FALSE(b->contains("target"));  // nothing left to fall back to
}

TEST(ContextRemap, DanglingAliasIsMissingWithAClearMessage) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  ContextScope child = robot->begin_context("unlock", {Remap::alias("target", "lock_of_target")});
  EXPECT_FALSE(child->contains("target"));
  EXPECT_EQ(child->find("target"), std::nullopt);
  EXPECT_THAT(child->visible_keys(), IsEmpty());
  const std::string message = thrown_message<ContextError>([&] { (void)child->get<ObjectRef>("target"); });
  EXPECT_THAT(message, AllOf(HasSubstr("context 'robot/unlock': key 'target' is missing"),
                             HasSubstr("'target' -> 'lock_of_target' (alias in 'robot/unlock')")));
  robot->set("lock_of_target", ObjectRef{"lock_1"});  // appears later: the alias finds it
  EXPECT_EQ(child->get<ObjectRef>("target"), ObjectRef{"lock_1"});
}

TEST(ContextRemap, WrongTypeThroughAnAliasSaysSo) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("lock_of_target", "lock_1");
  ContextScope child = robot->begin_context("unlock", {Remap::alias("target", "lock_of_target")});
  const std::string message = thrown_message<ContextError>([&] { (void)child->get<ObjectRef>("target"); });
  EXPECT_THAT(message, AllOf(HasSubstr("key 'target' has type string, expected object"), HasSubstr("set in 'robot'"),
                             HasSubstr("via 'target' -> 'lock_of_target'")));
}

TEST(ContextRemap, AliasOnARootIsRefused) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  EXPECT_THAT(thrown_message<ContextError>([&] { robot->alias("target", "other"); }), HasSubstr("is a root"));
  EXPECT_FALSE(robot->contains_local("target"));
}

TEST(ContextRemap, DumpShowsAliases) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("lock_of_target", ObjectRef{"lock_1"});
  ContextScope child =
      robot->begin_context("unlock", {Remap::alias("target", "lock_of_target"), Remap::alias("missing", "nowhere")});
  EXPECT_THAT(child->dump(), AllOf(HasSubstr("    target -> lock_of_target (alias) = @lock_1 (object)\n"),
                                   HasSubstr("    missing -> nowhere (alias) = <missing>\n")));
}

// The thesis's figure 4.4/5.1 in miniature: a Condition "door open" whose precondition
// "door unlocked" opens a sub-context in which the target is the door's key. The same
// code runs in the robot's context and in a simulation context for the human.
bool door_unlocked(Context& context) {
  // The Condition remaps for its children; its own parameters stay intact.
  ContextScope sub = context.begin_context("door_unlocked", {{"target", "key_of_target"}});
  const ObjectRef key = sub->get<ObjectRef>("target");
  const ObjectRef door = context.get<ObjectRef>("target");
  return sub->get_or<std::string>("holding", "") == key.id && door.id.starts_with("door");
}

TEST(ContextRemap, SameConditionInRobotAndSimulationContexts) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("target", ObjectRef{"door_1"});
  robot->set("key_of_target", ObjectRef{"key_1"});
  robot->set("holding", "key_1");

  ContextScope sim = tree.begin_root("sim_h1");  // the human's hypothesis: the other door
  sim->set("target", ObjectRef{"door_2"});
  sim->set("key_of_target", ObjectRef{"key_2"});
  sim->set("holding", "key_1");  // the human holds the wrong key

  EXPECT_TRUE(door_unlocked(robot.context()));
  EXPECT_FALSE(door_unlocked(sim.context()));
  EXPECT_EQ(robot->get<ObjectRef>("target"), ObjectRef{"door_1"});
  EXPECT_EQ(sim->get<ObjectRef>("target"), ObjectRef{"door_2"});
  EXPECT_THAT(tree.paths(), ElementsAre("robot", "sim_h1"));  // the sub-contexts ended
}

}  // namespace
}  // namespace selfsim
