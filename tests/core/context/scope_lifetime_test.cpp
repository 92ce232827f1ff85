// ContextScope: RAII end, ends in any order, moving, contexts held across ticks.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "../../support/thrown.hpp"
#include "selfsim/context/context_tree.hpp"

namespace selfsim {
namespace {

using test_support::thrown_message;
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

static_assert(!std::is_copy_constructible_v<ContextScope>);
static_assert(!std::is_copy_assignable_v<ContextScope>);
static_assert(std::is_nothrow_move_constructible_v<ContextScope>);
static_assert(std::is_nothrow_move_assignable_v<ContextScope>);
static_assert(!std::is_copy_constructible_v<Context>);
static_assert(!std::is_copy_constructible_v<ContextTree>);

TEST(ContextScope, DestroyingTheScopeEndsTheContext) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  {
    ContextScope action = robot->begin_context("button_on");
    ContextScope segment = action->begin_context("push_button");
    EXPECT_THAT(tree.paths(), ElementsAre("robot", "robot/button_on", "robot/button_on/push_button"));
    EXPECT_THAT(robot->child_names(), ElementsAre("button_on"));
  }
  EXPECT_THAT(tree.paths(), ElementsAre("robot"));
  EXPECT_THAT(robot->child_names(), IsEmpty());
  EXPECT_EQ(tree.dump(), "[robot]\n");
}

TEST(ContextScope, EndingARootTakesItOffTheTree) {
  ContextTree tree;
  std::optional<ContextScope> sim(tree.begin_root("sim_h1"));
  ContextScope robot = tree.begin_root("robot");
  EXPECT_THAT(tree.root_names(), ElementsAre("sim_h1", "robot"));
  sim.reset();
  EXPECT_THAT(tree.root_names(), ElementsAre("robot"));
}

TEST(ContextScope, ExplicitEndIsIdempotentAndEmptiesTheScope) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  ContextScope child = robot->begin_context("child");
  EXPECT_TRUE(child.has_context());
  EXPECT_TRUE(child.is_active());
  child.end();
  child.end();
  EXPECT_FALSE(child.has_context());
  EXPECT_FALSE(child.is_active());
  EXPECT_THAT(robot->child_names(), IsEmpty());
  EXPECT_THAT(thrown_message<ContextError>([&] { (void)child->contains("x"); }), HasSubstr("holds no context"));
}

TEST(ContextScope, ReopeningGivesAFreshContext) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  ContextScope child = robot->begin_context("unlock");
  child->set("attempt", 1);
  child = robot->begin_context("unlock");  // the old one ends first
  EXPECT_FALSE(child->contains("attempt"));
  EXPECT_THAT(robot->child_names(), ElementsAre("unlock"));
}

TEST(ContextScope, ParentEndedBeforeChildIsSafe) {
  ContextTree tree;
  std::optional<ContextScope> robot(tree.begin_root("robot"));
  (*robot)->set("speed", 0.5);
  std::optional<ContextScope> action((*robot)->begin_context("button_on"));
  ContextScope segment = (*action)->begin_context("push_button");
  segment->set("local", 1);

  action.reset();  // the middle scope dies first: its open child ends with it
  EXPECT_FALSE(segment.is_active());
  EXPECT_TRUE(segment.has_context());
  EXPECT_EQ(segment->path(), "robot/button_on/push_button");  // identity stays readable
  EXPECT_FALSE(segment->is_active());
  EXPECT_EQ(segment->parent(), nullptr);
  const std::string message = thrown_message<ContextError>([&] { (void)segment->get<double>("speed"); });
  EXPECT_THAT(message, AllOf(HasSubstr("context 'robot/button_on/push_button' has ended"),
                             HasSubstr("its ancestor 'robot/button_on' ended while it was still open"),
                             HasSubstr("cannot read 'speed'")));
  EXPECT_THROW(segment->set("x", 1), ContextError);
  EXPECT_THROW((void)segment->begin_context("deeper"), ContextError);
  EXPECT_THAT(segment->dump(), HasSubstr("ended when robot/button_on ended"));
  EXPECT_THAT(tree.paths(), ElementsAre("robot"));
  EXPECT_EQ((*robot)->get<double>("speed"), 0.5);  // the root is untouched

  robot.reset();
  EXPECT_THAT(tree.paths(), IsEmpty());
  segment.end();  // ending an already-ended context is a no-op
}

TEST(ContextScope, RootEndCascadesToAllDescendants) {
  ContextTree tree;
  std::optional<ContextScope> robot(tree.begin_root("robot"));
  ContextScope a = (*robot)->begin_context("a");
  ContextScope b = a->begin_context("b");
  ContextScope c = b->begin_context("c");
  ContextScope sibling = (*robot)->begin_context("sibling");
  robot.reset();
  for (const ContextScope* scope : {&a, &b, &c, &sibling}) EXPECT_FALSE(scope->is_active());
  // Every descendant names the context whose end ended it: the root.
  EXPECT_THAT(thrown_message<ContextError>([&] { (void)c->contains("x"); }), HasSubstr("its ancestor 'robot' ended"));
  EXPECT_THAT(tree.root_names(), IsEmpty());
}

// Member scopes declared in the "wrong" order: members are destroyed in reverse order of
// declaration, so here the parent's scope dies before its child's.
struct BadlyOrderedHolder {
  ContextScope child;
  ContextScope parent;
};

TEST(ContextScope, MembersDestroyedInAnyOrderAreSafe) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  {
    BadlyOrderedHolder holder;
    holder.parent = robot->begin_context("parent");
    holder.child = holder.parent->begin_context("child");
    holder.child->set("value", std::string(1000, 'x'));  // something for the sanitizers to watch
  }
  EXPECT_THAT(tree.paths(), ElementsAre("robot"));
}

TEST(ContextScope, ScopesOutliveTheTreeObject) {
  ContextScope robot;
  ContextScope child;
  {
    ContextTree tree;
    robot = tree.begin_root("robot");
    child = robot->begin_context("child");
  }
  robot->set("speed", 1.0);
  EXPECT_EQ(child->get<double>("speed"), 1.0);
  robot.end();
  EXPECT_FALSE(child.is_active());
}

TEST(ContextScope, MovingHandsTheContextOver) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  ContextScope first = robot->begin_context("child");
  first->set("x", 1);
  Context* address = &first.context();

  ContextScope second(std::move(first));
  EXPECT_FALSE(first.has_context());  // NOLINT(bugprone-use-after-move): the point of the test
  EXPECT_THAT(thrown_message<ContextError>([&] { (void)first.context(); }), HasSubstr("moved from"));
  EXPECT_EQ(&second.context(), address);  // the context itself does not move
  EXPECT_EQ(second->get<std::int64_t>("x"), 1);
  EXPECT_THAT(robot->child_names(), ElementsAre("child"));

  ContextScope third;
  third = std::move(second);
  EXPECT_EQ(third->get<std::int64_t>("x"), 1);
  EXPECT_THAT(robot->child_names(), ElementsAre("child"));

  // Move-assigning over a live scope ends the context that scope held.
  ContextScope other = robot->begin_context("other");
  other = std::move(third);
  EXPECT_THAT(robot->child_names(), ElementsAre("child"));
  EXPECT_EQ(other->get<std::int64_t>("x"), 1);

  // Self-move-assignment leaves the context open.
  ContextScope& alias = other;
  other = std::move(alias);
  EXPECT_TRUE(other.is_active());
}

TEST(ContextScope, ScopesCanLiveInContainers) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  std::vector<ContextScope> scopes;
  for (int i = 0; i < 20; ++i) {  // enough to reallocate several times
    scopes.push_back(robot->begin_context("h" + std::to_string(i)));
    scopes.back()->set("index", i);
  }
  EXPECT_EQ(robot->child_names().size(), 20U);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(scopes[static_cast<std::size_t>(i)]->get<std::int64_t>("index"), i);
  scopes.erase(scopes.begin() + 5);
  EXPECT_EQ(robot->child_names().size(), 19U);
  scopes.clear();
  EXPECT_THAT(robot->child_names(), IsEmpty());
}

// An action that runs for many ticks keeps its scope as a member.
class LongAction {
 public:
  explicit LongAction(Context& parent) : scope_(parent.begin_context("long_action")) { scope_->set("ticks", 0); }
  void tick() { scope_->set("ticks", scope_->get<std::int64_t>("ticks") + 1); }
  [[nodiscard]] std::int64_t ticks() const { return scope_->get<std::int64_t>("ticks"); }
  [[nodiscard]] double speed() const { return scope_->get<double>("speed"); }

 private:
  ContextScope scope_;
};

TEST(ContextScope, ContextsLiveAcrossTicks) {
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  robot->set("speed", 0.2);
  auto action = std::make_unique<LongAction>(robot.context());
  for (int tick = 0; tick < 100; ++tick) {
    action->tick();
    if (tick == 50) robot->set("speed", 0.4);  // a parameter changed while it runs
  }
  EXPECT_EQ(action->ticks(), 100);
  EXPECT_EQ(action->speed(), 0.4);
  EXPECT_FALSE(robot->contains("ticks"));
  EXPECT_THAT(tree.paths(), ElementsAre("robot", "robot/long_action"));

  LongAction moved = std::move(*action);  // the action object moves, its context does not end
  action.reset();
  EXPECT_EQ(moved.ticks(), 100);
  EXPECT_THAT(tree.paths(), ElementsAre("robot", "robot/long_action"));
}

TEST(ContextScope, EmptyScopeIsHarmless) {
  ContextScope empty;
  EXPECT_FALSE(empty.has_context());
  EXPECT_FALSE(empty.is_active());
  empty.end();
  EXPECT_THROW((void)empty.context(), ContextError);
}

}  // namespace
}  // namespace selfsim
