// Activations over ticks against a small test world: each condition and segment alone,
// preconditions, failures naming the chain, cycles, context isolation, Cannot Finish
// before and while running, compound actions nested in compound actions, cancelling.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mini_domain.hpp"
#include "selfsim/action_system/action_group.hpp"
#include "selfsim/action_system/probabilistic_action_group.hpp"
#include "selfsim/context/context_tree.hpp"
#include "selfsim/segmentable_actions/condition_tuple.hpp"
#include "selfsim/segmentable_actions/error.hpp"
#include "selfsim/segmentable_actions/executive.hpp"
#include "selfsim/segmentable_actions/testing/test_world.hpp"

namespace selfsim::segmentable_actions {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using TestWorld = segmentable_actions::testing::TestWorld;

ObjectRef ref(const char* id) { return ObjectRef{id}; }

// A repertoire, a test world with blue (locked by red_lock), and an executive.
struct Fixture {
  explicit Fixture(std::vector<ActionLibrary> libraries = {}) {
    if (libraries.empty()) libraries.push_back(mini::library());
    for (auto& l : libraries) repertoire->add(std::move(l));
    world->add_button("blue", {0.3, 0.0, 0.0});
    world->add_lock("red_lock", "blue", {0.3, 0.1, 0.0}, true);
  }
  const ActivationReport& run(const std::string& condition, std::vector<std::pair<std::string, Value>> params,
                              std::uint64_t max_ticks = 200) {
    const ActivationId id = executive.activate(condition, *robot, std::move(params));
    return executive.run_until_done(id, max_ticks, [this] { world->tick(); });
  }

  std::shared_ptr<Repertoire> repertoire = std::make_shared<Repertoire>();
  std::shared_ptr<TestWorld> world = std::make_shared<TestWorld>();
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  Executive executive{repertoire, world, world};
};

TEST(Executive, AConditionAlreadyMetSucceedsWithoutMoving) {
  Fixture f;
  f.world->object("blue").properties["lit"] = Value{true};
  const auto& report = f.run("button_on", {{"target", ref("blue")}});
  EXPECT_EQ(report.state, ActivationState::Succeeded);
  EXPECT_EQ(report.message, "button_on(blue) achieved");
  EXPECT_EQ(report.motions_requested, 0u);
  EXPECT_TRUE(f.world->requests().empty());
}

TEST(Executive, ASegmentAloneRunsItsMotionUntilItsGoalHolds) {
  Fixture f;
  f.world->object("blue").properties["locked"] = Value{false};
  const ActivationId id = f.executive.activate("button_on", *f.robot, {{"target", ref("blue")}});
  f.executive.tick();  // plans down to the motion and requests it
  EXPECT_THAT(f.world->motion_log(), ElementsAre("push blue"));
  EXPECT_TRUE(f.executive.running(id));
  const auto& report = f.executive.run_until_done(id, 50, [&] { f.world->tick(); });
  EXPECT_EQ(report.state, ActivationState::Succeeded);
  EXPECT_TRUE(f.world->object("blue").flag("lit"));
  EXPECT_EQ(f.world->requests().at(0).requester, "push_button");
}

TEST(Executive, AnUnmetPreconditionIsActivatedFirst) {
  Fixture f;
  const auto& report = f.run("button_on", {{"target", ref("blue")}});
  ASSERT_EQ(report.state, ActivationState::Succeeded) << report.message;
  EXPECT_THAT(f.world->motion_log(), ElementsAre("push red_lock", "push blue"));
  EXPECT_THAT(report.trace,
              ::testing::Contains("push_button: precondition button_unlocked(blue) not met; activating it"));
  EXPECT_EQ(report.motions_requested, 2u);
}

TEST(Executive, AGuardRejectionFailsTheActivationNamingTheChain) {
  Fixture f;
  f.world->reject("push", "red_lock", "guard rejected: the elbow would hit the table");
  const auto& report = f.run("button_on", {{"target", ref("blue")}});
  EXPECT_EQ(report.state, ActivationState::Failed);
  EXPECT_EQ(report.failure, FailureKind::Unachievable);
  EXPECT_EQ(report.message,
            "activation of button_on(blue) failed: push_button: precondition button_unlocked(blue) could not be met: "
            "unlock_button: motion push on red_lock failed: guard rejected: the elbow would hit the table");
  EXPECT_THAT(f.world->motion_log(), ElementsAre("push red_lock"));  // never pushed the locked button
}

TEST(Executive, APreconditionNobodyCanAchieveFailsTheActivation) {
  Fixture f({ActionLibrary{"only_push", {mini::button_on(), mini::button_unlocked()}, {mini::push_button()}}});
  const auto& report = f.run("button_on", {{"target", ref("blue")}});
  EXPECT_EQ(report.message,
            "activation of button_on(blue) failed: push_button: precondition button_unlocked(blue) could not be met: "
            "no action segment can achieve button_unlocked");
  EXPECT_TRUE(f.world->requests().empty());
}

TEST(Executive, AnUnknownPreconditionOrConditionIsNamed) {
  Fixture f({ActionLibrary{"lib", {mini::button_on()}, {mini::push_button({"button_polished"})}}});
  EXPECT_THAT(f.run("button_on", {{"target", ref("blue")}}).message,
              HasSubstr("push_button: precondition button_polished is not a known condition"));
  EXPECT_THROW((void)f.executive.activate("door_open", *f.robot), SegmentableActionsError);
  EXPECT_THROW((void)f.executive.query("door_open", *f.robot), SegmentableActionsError);
}

TEST(Executive, ACycleInPreconditionsIsAClearErrorNotARecursion) {
  // unlock_button now needs the button on: button_on(blue) needs itself.
  Fixture f({ActionLibrary{
      "cyclic",
      {mini::button_on(), mini::button_unlocked()},
      {mini::push_button(), mini::unlock_button({Precondition{"button_on", {Binding::copy("target", "button")}}})}}});
  const auto& report = f.run("button_on", {{"target", ref("blue")}});
  EXPECT_EQ(report.state, ActivationState::Failed);
  EXPECT_EQ(report.failure, FailureKind::Cycle);
  EXPECT_EQ(report.message,
            "activation of button_on(blue) failed: cycle in preconditions: button_on(blue) <- push_button <- "
            "button_unlocked(blue) <- unlock_button <- button_on(blue)");
  EXPECT_TRUE(f.world->requests().empty());
}

TEST(Executive, TheSameConditionWithOtherParametersIsNotACycle) {
  // A button whose lock is itself locked by a second lock... modelled as: blue needs green on.
  auto needs_green = std::make_shared<MotionSegment>(
      ActionSegment::Spec{"push_button",
                          "button_on",
                          {Precondition{"button_on",
                                        {Binding::computed("target", "the button it depends on",
                                                           [](const Context& c, const WorldView&,
                                                              std::string& why) -> std::optional<Value> {
                                                             auto t = c.get<ObjectRef>("target");
                                                             if (t.id == "blue") return Value{ObjectRef{"green"}};
                                                             why = t.id + " depends on nothing";
                                                             return std::nullopt;
                                                           })}}},
                          {},
                          nullptr},
      MotionSpec{.motion = "push"});
  auto plain_push = std::make_shared<MotionSegment>(ActionSegment::Spec{"push_plain", "button_on", {}, {}, nullptr},
                                                    MotionSpec{.motion = "push"});
  Fixture f({ActionLibrary{"chain", {mini::button_on()}, {needs_green, plain_push}}});
  f.world->object("blue").properties["locked"] = Value{false};
  f.world->add_button("green", {0.5, 0, 0});
  const auto& report = f.run("button_on", {{"target", ref("blue")}});
  ASSERT_EQ(report.state, ActivationState::Succeeded) << report.message;
  EXPECT_THAT(f.world->motion_log(), ElementsAre("push green", "push blue"));
}

// A wrapped action that records what it sees and writes into its own context.
class ProbeRun final : public SegmentRun {
 public:
  ProbeRun(std::vector<std::string>& seen, bool succeed) : seen_(seen), succeed_(succeed) {}
  RunStatus start(SegmentEnv& env) override {
    seen_.push_back(env.segment + " sees target=" + label_value(*env.context.find("target")) +
                    " scratch=" + (env.context.contains("scratch") ? "set" : "unset"));
    env.context.set("scratch", 1);
    env.context.set("target", ObjectRef{"overridden"});
    return succeed_ ? RunStatus::done() : RunStatus::cannot_finish("probe gave up");
  }
  RunStatus update(SegmentEnv&) override { return RunStatus::done(); }

 private:
  std::vector<std::string>& seen_;
  bool succeed_;
};

class ProbeSegment final : public ActionSegment {
 public:
  ProbeSegment(std::string name, std::vector<std::string>& seen, bool succeed)
      : ActionSegment(Spec{std::move(name), "probed", {}, {}, nullptr}), seen_(seen), succeed_(succeed) {}
  std::unique_ptr<SegmentRun> make_run() const override { return std::make_unique<ProbeRun>(seen_, succeed_); }

 private:
  std::vector<std::string>& seen_;
  bool succeed_;
};

TEST(Executive, AChildsOverrideNeverLeaksToItsParentOrASibling) {
  std::vector<std::string> seen;
  auto probed = std::make_shared<PredicateCondition>(
      Condition::Spec{"probed", {"target"}, {}, {Binding::related("target", "target", "lock_of")}},
      [](const Context& c, const WorldView&) { return c.contains("scratch"); });
  Fixture f({ActionLibrary{
      "probes",
      {probed},
      {std::make_shared<ProbeSegment>("first", seen, false), std::make_shared<ProbeSegment>("second", seen, true)}}});
  ContextScope task = f.robot->begin_context("task");
  task->set("target", ref("blue"));
  const ActivationId id = f.executive.activate("probed", *task);
  const auto& report = f.executive.run_until_done(id, 20, [&] { f.world->tick(); });
  // Both siblings saw the condition's remapped target (the lock), and the second did not
  // see what the first wrote.
  EXPECT_THAT(seen,
              ElementsAre("first sees target=red_lock scratch=unset", "second sees target=red_lock scratch=unset"));
  // The parent's values are intact, and the condition (evaluated in its own context) never saw scratch.
  EXPECT_EQ(task->get<ObjectRef>("target"), ref("blue"));
  EXPECT_FALSE(task->contains("scratch"));
  EXPECT_FALSE(f.robot->contains("target"));
  EXPECT_EQ(report.state, ActivationState::Failed);
  EXPECT_THAT(report.message, HasSubstr("all 2 action segments failed: first: probe gave up; second: finished, but "
                                        "probed(blue) is still not met"));
  EXPECT_THAT(f.tree.paths(), ElementsAre("robot", "robot/task"));  // every sub-context ended
}

TEST(Executive, ASegmentThatCannotFinishNeverStarts) {
  Fixture f;
  const auto& report = f.run("button_on", {{"target", ref("red_lock")}});
  EXPECT_EQ(report.message,
            "activation of button_on(red_lock) failed: push_button: cannot finish: red_lock is a lock, "
            "not a button");
  EXPECT_TRUE(f.world->requests().empty());  // its precondition was not even attempted
}

TEST(Executive, ASegmentThatBecomesUnableToFinishWhileRunningFails) {
  Fixture f;
  f.world->object("blue").properties["locked"] = Value{false};
  const ActivationId id = f.executive.activate("button_on", *f.robot, {{"target", ref("blue")}});
  f.executive.tick();
  ASSERT_THAT(f.world->motion_log(), ElementsAre("push blue"));
  f.world->remove("blue");
  const auto& report = f.executive.run_until_done(id, 10, [&] { f.world->tick(); });
  EXPECT_EQ(report.message,
            "activation of button_on(blue) failed: push_button: cannot finish: blue is not in the world");
  EXPECT_EQ(f.world->status(1).reason, "cancelled");
}

TEST(Executive, TriesTheNextSegmentWhenOneFails) {
  auto slap = std::make_shared<MotionSegment>(ActionSegment::Spec{"slap_button", "button_on", {}, {}, nullptr},
                                              MotionSpec{.motion = "push", .target_class = "button"});
  Fixture f({ActionLibrary{"two_ways", {mini::button_on(), mini::button_unlocked()}, {mini::push_button(), slap}}});
  f.world->object("blue").properties["locked"] = Value{false};
  f.world->reject("push", "blue", "guard rejected: too fast", 1);
  const auto& report = f.run("button_on", {{"target", ref("blue")}});
  EXPECT_EQ(report.state, ActivationState::Succeeded) << report.message;
  EXPECT_THAT(f.world->motion_log(), ElementsAre("push blue", "push blue"));
  EXPECT_EQ(f.world->requests()[1].requester, "slap_button");
}

TEST(Executive, ACompoundActionNestsInsideACompoundAction) {
  // panel_ready(target) <- ready_panel, whose wrapped action is the whole button_on
  // compound on the panel's button, and which first needs the lamp on (another compound).
  auto panel_ready = std::make_shared<PredicateCondition>(
      Condition::Spec{"panel_ready", {"target"}, {}, {}}, [](const Context& c, const WorldView& w) {
        const WorldObject* panel = w.find(c.get<ObjectRef>("target").id);
        const WorldObject* button = w.find(panel->relation("button_of")->id);
        return button->flag("lit");
      });
  auto ready_panel = std::make_shared<CompoundSegment>(
      ActionSegment::Spec{"ready_panel",
                          "panel_ready",
                          {Precondition{"button_on", {Binding::related("target", "target", "lamp_of")}}},
                          {},
                          nullptr},
      Precondition{"button_on", {Binding::related("target", "target", "button_of")}});
  Fixture f({mini::library(), ActionLibrary{"panels", {panel_ready}, {ready_panel}}});
  f.world->add_button("lamp", {0.0, 0.3, 0.0});
  f.world->add(
      WorldObject{"panel", "panel", {0, 0, 0}, {{"button_of", Value{ref("blue")}}, {"lamp_of", Value{ref("lamp")}}}});
  const auto& report = f.run("panel_ready", {{"target", ref("panel")}});
  ASSERT_EQ(report.state, ActivationState::Succeeded) << report.message;
  EXPECT_THAT(f.world->motion_log(), ElementsAre("push lamp", "push red_lock", "push blue"));
}

TEST(Executive, CancellingStopsTheMotionAndEndsTheContexts) {
  Fixture f;
  const ActivationId id = f.executive.activate("button_on", *f.robot, {{"target", ref("blue")}});
  f.executive.tick();
  EXPECT_GT(f.tree.paths().size(), 1u);
  f.executive.cancel(id);
  EXPECT_FALSE(f.executive.running(id));
  EXPECT_EQ(f.executive.report(id).message, "activation of button_on(blue) was cancelled");
  EXPECT_EQ(f.world->status(1).reason, "cancelled");
  EXPECT_THAT(f.tree.paths(), ElementsAre("robot"));
  EXPECT_EQ(f.executive.take_finished().size(), 1u);
}

TEST(Executive, AnActivationWhoseCallerContextEndedFails) {
  Fixture f;
  f.world->object("blue").properties["locked"] = Value{false};
  ContextScope caller = f.robot->begin_context("caller");
  const ActivationId id = f.executive.activate("button_on", *caller, {{"target", ref("blue")}});
  f.executive.tick();
  caller.end();
  const auto& report = f.executive.run_until_done(id, 10, [&] { f.world->tick(); });
  EXPECT_EQ(report.state, ActivationState::Failed);
  EXPECT_EQ(report.failure, FailureKind::Error);
}

// A chain c0 <- s0 (precondition c1) <- s1 (precondition c2) ... <- s(n-1) (a motion).
ActionLibrary chain(int n) {
  ActionLibrary lib{"chain", {}, {}};
  for (int i = 0; i < n; ++i) {
    const std::string c = "c" + std::to_string(i);
    lib.conditions.push_back(std::make_shared<PredicateCondition>(
        Condition::Spec{c, {}, {}, {}},
        [c](const Context&, const WorldView& w) { return w.find(c) != nullptr && w.find(c)->flag("lit"); }));
    std::vector<Precondition> pre;
    if (i + 1 < n) pre.emplace_back("c" + std::to_string(i + 1));
    lib.segments.push_back(
        std::make_shared<MotionSegment>(ActionSegment::Spec{"s" + std::to_string(i), c, pre, {}, nullptr},
                                        MotionSpec{.motion = "push", .target_key = "target_" + c}));
  }
  return lib;
}

// The chain's buttons in `world` and its parameters.
std::vector<std::pair<std::string, Value>> chain_world(int n, TestWorld& world) {
  std::vector<std::pair<std::string, Value>> params;
  for (int i = 0; i < n; ++i) {
    world.add_button("c" + std::to_string(i), {0, 0, 0});
    params.emplace_back("target_c" + std::to_string(i), Value{ObjectRef{"c" + std::to_string(i)}});
  }
  return params;
}

TEST(Executive, HierarchiesOfAnyDepth) {
  const int n = 100;
  Fixture f({chain(n)});
  const auto params = chain_world(n, *f.world);
  const auto& report = f.run("c0", params, 10 * n);
  ASSERT_EQ(report.state, ActivationState::Succeeded) << report.message;
  ASSERT_EQ(f.world->motion_log().size(), static_cast<std::size_t>(n));
  EXPECT_EQ(f.world->motion_log().front(), "push c99");
  EXPECT_EQ(f.world->motion_log().back(), "push c0");
}

TEST(Executive, AHierarchyDeeperThanTheLimitIsAnError) {
  auto repertoire = std::make_shared<Repertoire>();
  repertoire->add(chain(50));
  auto world = std::make_shared<TestWorld>();
  Executive executive(repertoire, world, world, {.trace = false, .max_depth = 20});
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  const ActivationId id = executive.activate("c0", *robot, chain_world(50, *world));
  const auto& report = executive.run_until_done(id, 5);
  EXPECT_EQ(report.failure, FailureKind::Error);
  EXPECT_THAT(report.message, HasSubstr("the hierarchy is deeper than 20"));
}

TEST(ConditionTuple, AConditionRunsAsAnActionTupleInAnActionGroup) {
  Fixture f;
  auto repertoire_condition = f.repertoire->condition("button_on");
  action_system::SimpleActionGroup group("behaviours");
  group.add(make_condition_tuple(f.executive, "button_on", {{"target", ref("blue")}}));
  action_system::ActionTick tick{0, 0.01, &*f.robot};
  for (int i = 0; i < 40 && !f.world->object("blue").flag("lit"); ++i) {
    group.update(tick);
    f.executive.tick();
    f.world->tick();
  }
  EXPECT_TRUE(f.world->object("blue").flag("lit"));
  group.update(tick);
  EXPECT_TRUE(group.active_names().empty());  // do-until: met
  EXPECT_THAT(f.world->motion_log(), ElementsAre("push red_lock", "push blue"));
}

TEST(ConditionTuple, ARunningConditionInAProbabilisticGroupIsNotCancelledByAnEqualCompetitor) {
  // Motions that take a while: the activation runs for many ticks, and a group that
  // re-drew every tick would cancel and restart it whenever its competitor won a draw.
  auto repertoire = std::make_shared<Repertoire>();
  repertoire->add(mini::library());
  auto world = std::make_shared<TestWorld>(TestWorld::Options{.motion_ticks = 30});
  world->add_button("blue", {0.3, 0.0, 0.0});
  world->add_lock("red_lock", "blue", {0.3, 0.1, 0.0}, true);
  ContextTree tree;
  ContextScope robot = tree.begin_root("robot");
  Executive executive{repertoire, world, world};
  action_system::ProbabilisticActionGroup group("behaviours", {.seed = 1});
  auto& condition = group.add(make_condition_tuple(executive, "button_on", {{"target", ref("blue")}}));
  int idle_ticks = 0;
  group.add("idle", action_system::always(0.9), action_system::never(),
            std::make_unique<action_system::FunctionAction>([&](const action_system::ActionTick&) { ++idle_ticks; }));
  action_system::ActionTick tick{0, 0.01, &*robot};
  for (int i = 0; i < 1000 && !world->object("blue").flag("lit"); ++i) {
    group.update(tick);
    executive.tick();
    world->tick();
    ++tick.index;
  }
  EXPECT_TRUE(world->object("blue").flag("lit"));
  EXPECT_EQ(condition.times_activated(), 1u);  // never cancelled and restarted
  EXPECT_THAT(world->motion_log(), ElementsAre("push red_lock", "push blue"));
  group.update(tick);
  EXPECT_EQ(group.active_names(), std::vector<std::string>{"idle"});  // met: the condition stops
}

}  // namespace
}  // namespace selfsim::segmentable_actions
