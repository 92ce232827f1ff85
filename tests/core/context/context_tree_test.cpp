// Lookups, shadowing, isolation of roots, typed getters and dumps of the Context Tree.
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
using ::testing::Not;

TEST(ContextTree, EachValueTypeRoundTrips) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("flag", true);
  robot->set("count", std::int64_t{-7});
  robot->set("small", 3);  // an int literal becomes an int
  robot->set("speed", 0.25);
  robot->set("label", "push");
  robot->set("name", std::string("leo"));
  robot->set("where", Eigen::Vector3d(0.1, -0.2, 0.3));
  robot->set("target", ObjectRef{"button_1"});

  EXPECT_EQ(robot->get<bool>("flag"), true);
  EXPECT_EQ(robot->get<std::int64_t>("count"), -7);
  EXPECT_EQ(robot->get<std::int64_t>("small"), 3);
  EXPECT_EQ(robot->get<double>("speed"), 0.25);
  EXPECT_EQ(robot->get<std::string>("label"), "push");
  EXPECT_EQ(robot->get<std::string>("name"), "leo");
  EXPECT_EQ(robot->get<Eigen::Vector3d>("where"), Eigen::Vector3d(0.1, -0.2, 0.3));
  EXPECT_EQ(robot->get<ObjectRef>("target"), ObjectRef{"button_1"});

  // The same through a child (falling back) and through find/try_get.
  ContextScope child = robot->begin_context("child");
  EXPECT_EQ(child->get<Eigen::Vector3d>("where"), Eigen::Vector3d(0.1, -0.2, 0.3));
  EXPECT_EQ(child->try_get<ObjectRef>("target"), ObjectRef{"button_1"});
  EXPECT_EQ(child->find("flag"), Value{true});
  EXPECT_EQ(child->find("speed"), Value{0.25});
}

TEST(ContextTree, SetReplacesTheValueAndItsType) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("x", 1);
  robot->set("x", "now a string");
  EXPECT_EQ(robot->get<std::string>("x"), "now a string");
  EXPECT_THROW((void)robot->get<std::int64_t>("x"), ContextError);
}

TEST(ContextTree, LookupsFallBackThroughTheChain) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("speed", 0.5);
  ContextScope action = robot->begin_context("button_on");
  action->set("target", ObjectRef{"button_1"});
  ContextScope segment = action->begin_context("push_button");

  EXPECT_EQ(segment->get<double>("speed"), 0.5);                        // from the grandparent
  EXPECT_EQ(segment->get<ObjectRef>("target"), ObjectRef{"button_1"});  // from the parent
  EXPECT_TRUE(segment->contains("speed"));
  EXPECT_FALSE(segment->contains_local("speed"));
  EXPECT_FALSE(segment->contains("nothing"));
  EXPECT_EQ(segment->find("nothing"), std::nullopt);
  EXPECT_EQ(segment->try_get<double>("nothing"), std::nullopt);
  EXPECT_EQ(segment->get_or<double>("nothing", 2.0), 2.0);
  EXPECT_EQ(segment->get_or<double>("speed", 2.0), 0.5);

  // A parent's later write is seen by the child (lookups are live, not copies).
  robot->set("speed", 0.75);
  EXPECT_EQ(segment->get<double>("speed"), 0.75);
}

TEST(ContextTree, OverrideShadowsWithoutLeakingToParentOrSibling) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("target", ObjectRef{"door_1"});
  ContextScope first = robot->begin_context("move_block");
  ContextScope second = robot->begin_context("block_clear");

  first->set("target", ObjectRef{"block_2"});
  first->set("only_in_first", 1);

  EXPECT_EQ(first->get<ObjectRef>("target"), ObjectRef{"block_2"});
  EXPECT_EQ(robot->get<ObjectRef>("target"), ObjectRef{"door_1"});
  EXPECT_EQ(second->get<ObjectRef>("target"), ObjectRef{"door_1"});
  EXPECT_FALSE(robot->contains("only_in_first"));
  EXPECT_FALSE(second->contains("only_in_first"));

  // A grandchild of `first` sees first's override; one of `second` does not.
  ContextScope under_first = first->begin_context("inner");
  ContextScope under_second = second->begin_context("inner");
  EXPECT_EQ(under_first->get<ObjectRef>("target"), ObjectRef{"block_2"});
  EXPECT_EQ(under_second->get<ObjectRef>("target"), ObjectRef{"door_1"});

  // Once the overriding context ends, the original data is intact (thesis figure 4.5).
  under_first.end();
  first.end();
  EXPECT_EQ(robot->get<ObjectRef>("target"), ObjectRef{"door_1"});
  EXPECT_THAT(robot->local_keys(), ElementsAre("target"));
}

TEST(ContextTree, EraseIsLocalOnly) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("speed", 0.5);
  ContextScope child = robot->begin_context("child");
  child->set("speed", 0.1);

  EXPECT_TRUE(child->erase("speed"));
  EXPECT_EQ(child->get<double>("speed"), 0.5);  // falls back again
  EXPECT_FALSE(child->erase("speed"));          // the parent's value is not the child's to erase
  EXPECT_EQ(robot->get<double>("speed"), 0.5);
  EXPECT_TRUE(robot->erase("speed"));
  EXPECT_FALSE(child->contains("speed"));
}

TEST(ContextTree, LocalAndVisibleKeysAreSorted) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("zeta", 1);
  robot->set("alpha", 2);
  ContextScope child = robot->begin_context("child");
  child->set("mid", 3);
  child->set("alpha", 4);
  EXPECT_THAT(robot->local_keys(), ElementsAre("alpha", "zeta"));
  EXPECT_THAT(child->local_keys(), ElementsAre("alpha", "mid"));
  EXPECT_THAT(child->visible_keys(), ElementsAre("alpha", "mid", "zeta"));
}

TEST(ContextTree, SeparateRootsDoNotSeeEachOther) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  ContextScope sim_a = tree.begin_root("sim_h1");
  ContextScope sim_b = tree.begin_root("sim_h2");
  EXPECT_THAT(tree.root_names(), ElementsAre("robot", "sim_h1", "sim_h2"));

  robot->set("target", ObjectRef{"button_1"});
  sim_a->set("target", ObjectRef{"button_2"});
  sim_b->set("hand", Eigen::Vector3d(1, 0, 0));

  EXPECT_EQ(robot->get<ObjectRef>("target"), ObjectRef{"button_1"});
  EXPECT_EQ(sim_a->get<ObjectRef>("target"), ObjectRef{"button_2"});
  EXPECT_FALSE(sim_b->contains("target"));
  EXPECT_FALSE(robot->contains("hand"));
  EXPECT_FALSE(sim_a->contains("hand"));

  // The same action code run under each root reads that root's parameters.
  ContextScope in_robot = robot->begin_context("push_button");
  ContextScope in_sim = sim_a->begin_context("push_button");
  in_sim->set("pressed", true);
  EXPECT_EQ(in_robot->get<ObjectRef>("target"), ObjectRef{"button_1"});
  EXPECT_EQ(in_sim->get<ObjectRef>("target"), ObjectRef{"button_2"});
  EXPECT_FALSE(in_robot->contains("pressed"));
  EXPECT_EQ(in_robot->path(), "robot/push_button");
  EXPECT_EQ(in_sim->path(), "sim_h1/push_button");
}

TEST(ContextTree, RootNamesAreUniqueWhileOpen) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  EXPECT_THAT(thrown_message<ContextError>([&] { (void)tree.begin_root("robot"); }),
              AllOf(HasSubstr("'robot'"), HasSubstr("already open")));
  robot.end();
  ContextScope again = tree.begin_root("robot");  // free again once ended
  EXPECT_TRUE(again.is_active());
  EXPECT_FALSE(again->contains("anything"));  // a new root starts empty
}

TEST(ContextTree, TwoTreesAreIndependent) {
  ContextTree one;
  ContextTree two;
  ContextScope a = one.begin_root("robot");
  ContextScope b = two.begin_root("robot");  // the same name in another tree is fine
  a->set("x", 1);
  EXPECT_FALSE(b->contains("x"));
}

TEST(ContextTree, BadNamesAndKeysAreRefused) {
  ContextTree tree;
  EXPECT_THROW((void)tree.begin_root(""), ContextError);
  EXPECT_THAT(thrown_message<ContextError>([&] { (void)tree.begin_root("a/b"); }), HasSubstr("may not contain '/'"));
  ContextScope robot = tree.begin_root("robot");
  EXPECT_THAT(thrown_message<ContextError>([&] { (void)robot->begin_context("x/y"); }),
              AllOf(HasSubstr("'x/y'"), HasSubstr("under 'robot'")));
  EXPECT_THROW(robot->set("", 1), ContextError);
  EXPECT_TRUE(robot->child_names().empty());
}

TEST(ContextTree, MissingKeyMessageNamesKeyPathTypeAndChain) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("targets", 2);
  ContextScope action = robot->begin_context("button_on");
  ContextScope segment = action->begin_context("push_button");

  const std::string message = thrown_message<ContextError>([&] { (void)segment->get<ObjectRef>("target"); });
  EXPECT_THAT(message, HasSubstr("context 'robot/button_on/push_button'"));
  EXPECT_THAT(message, HasSubstr("key 'target' is missing"));
  EXPECT_THAT(message, HasSubstr("expected object, found nothing"));
  EXPECT_THAT(message, HasSubstr("searched 'robot/button_on/push_button', 'robot/button_on', 'robot'"));
  EXPECT_THAT(message, HasSubstr("did you mean 'targets'?"));
  EXPECT_THAT(message, HasSubstr("visible keys: targets"));
}

TEST(ContextTree, MissingKeyInEmptyChainSaysSo) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  EXPECT_THAT(thrown_message<ContextError>([&] { (void)robot->get<bool>("enabled"); }),
              AllOf(HasSubstr("key 'enabled' is missing"), HasSubstr("expected bool"), HasSubstr("no keys are set")));
}

TEST(ContextTree, WrongTypeMessageNamesBothTypesAndWhereTheValueIs) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("target", "button_1");  // a string, not an ObjectRef: a typical slip
  ContextScope action = robot->begin_context("button_on");
  ContextScope segment = action->begin_context("push_button");

  const std::string message = thrown_message<ContextError>([&] { (void)segment->get<ObjectRef>("target"); });
  EXPECT_EQ(message,
            "context 'robot/button_on/push_button': key 'target' has type string, expected object "
            "(value \"button_1\", set in 'robot')");
}

TEST(ContextTree, TryGetAndGetOrStillRefuseTheWrongType) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("speed", "fast");
  EXPECT_THAT(thrown_message<ContextError>([&] { (void)robot->try_get<double>("speed"); }),
              AllOf(HasSubstr("key 'speed' has type string, expected double"), HasSubstr("context 'robot'")));
  EXPECT_THROW((void)robot->get_or<double>("speed", 1.0), ContextError);
}

TEST(ContextTree, IntIsAcceptedAsDoubleButNotTheOtherWay) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("rate", 10);
  robot->set("gain", 0.5);
  EXPECT_EQ(robot->get<double>("rate"), 10.0);
  EXPECT_EQ(robot->try_get<double>("rate"), 10.0);
  EXPECT_THAT(thrown_message<ContextError>([&] { (void)robot->get<std::int64_t>("gain"); }),
              HasSubstr("has type double, expected int"));
  EXPECT_THAT(thrown_message<ContextError>([&] { (void)robot->get<bool>("rate"); }),
              HasSubstr("has type int, expected bool"));
}

TEST(ContextTree, ChainDumpShowsEachLevelAndShadowing) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("speed", 0.5);
  robot->set("target", ObjectRef{"door_1"});
  ContextScope action = robot->begin_context("door_open");
  action->set("target", ObjectRef{"lock_1"});
  ContextScope segment = action->begin_context("unlock");

  EXPECT_EQ(segment->dump(),
            "context robot/door_open/unlock\n"
            "  [robot]\n"
            "    speed = 0.5 (double)\n"
            "    target = @door_1 (object) (shadowed)\n"
            "  [robot/door_open]\n"
            "    target = @lock_1 (object)\n"
            "  [robot/door_open/unlock]\n"
            "    (no local keys)\n");
}

TEST(ContextTree, TreeDumpShowsEveryOpenContext) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("speed", 0.5);
  ContextScope action = robot->begin_context("button_on");
  action->set("target", ObjectRef{"button_1"});
  ContextScope sim = tree.begin_root("sim_h1");
  sim->set("label", "x");

  EXPECT_EQ(tree.dump(),
            "[robot]\n"
            "  speed = 0.5 (double)\n"
            "  [button_on]\n"
            "    target = @button_1 (object)\n"
            "[sim_h1]\n"
            "  label = \"x\" (string)\n");
  EXPECT_THAT(tree.paths(), ElementsAre("robot", "robot/button_on", "sim_h1"));
}

TEST(ContextTree, IdentityQueries) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  ContextScope action = robot->begin_context("button_on");
  EXPECT_EQ(action->name(), "button_on");
  EXPECT_EQ(action->path(), "robot/button_on");
  EXPECT_EQ(action->depth(), 1U);
  EXPECT_FALSE(action->is_root());
  EXPECT_TRUE(robot->is_root());
  EXPECT_EQ(action->parent(), &robot.context());
  EXPECT_EQ(robot->parent(), nullptr);
  EXPECT_THAT(robot->child_names(), ElementsAre("button_on"));
  EXPECT_THAT(robot->dump(), Not(HasSubstr("button_on")));  // a chain dump goes up, not down
}

}  // namespace
}  // namespace selfsim
