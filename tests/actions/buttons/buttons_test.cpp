// actions.buttons: each condition and segment alone, forward execution of button_on(blue)
// while the red lock is on (unlock, then press), failures naming the chain, recognising
// push_button from the human's perspective, and a whole run through the Runtime.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../harness.hpp"
#include "selfsim/runtime/runtime.hpp"

namespace selfsim::actions_test {
namespace {

using ::testing::ElementsAre;

struct Buttons : ::testing::Test {
  Buttons() {
    h.add("actions_buttons", "actions.buttons");
    h.world->add_button("blue", {0.3, 0.0, 0.0});
    h.world->add_lock("red_lock", "blue", {0.3, 0.1, 0.0}, true);
    h.world->add_button("green", {0.3, 0.3, 0.0});
  }
  LibraryHarness h;
};

TEST_F(Buttons, TheLibraryJoinsTheRepertoireAndTheMotionRegistry) {
  EXPECT_THAT(h.repertoire().condition_names(), ElementsAre("button_on", "button_unlocked"));
  std::vector<std::string> pushers;
  for (const auto& s : h.repertoire().segments_performing("push")) pushers.push_back(s->name());
  EXPECT_THAT(pushers, ElementsAre("push_button", "unlock_button"));
}

TEST_F(Buttons, ConditionsAlone) {
  Context& robot = h.system().robot_context();
  ContextScope c = robot.begin_context("q");
  c->set("target", ref("blue"));
  EXPECT_FALSE(h.executive().query("button_on", *c));
  EXPECT_FALSE(h.executive().query("button_unlocked", *c));
  c->set("target", ref("green"));
  EXPECT_TRUE(h.executive().query("button_unlocked", *c));  // no lock at all
  h.world->object("green").properties["lit"] = Value{true};
  EXPECT_TRUE(h.executive().query("button_on", *c));
}

TEST_F(Buttons, PushButtonAlone) {
  const auto& report = h.run("button_on", {{"target", ref("green")}});
  ASSERT_EQ(report.state, sa::ActivationState::Succeeded) << report.message;
  EXPECT_THAT(h.world->motion_log(), ElementsAre("push green"));
}

TEST_F(Buttons, UnlockButtonAloneGoesThroughTheSubContextThatMapsTheButtonToItsLock) {
  const auto& report = h.run("button_unlocked", {{"target", ref("blue")}});
  ASSERT_EQ(report.state, sa::ActivationState::Succeeded) << report.message;
  EXPECT_THAT(h.world->motion_log(), ElementsAre("push red_lock"));
  EXPECT_FALSE(h.world->object("blue").flag("locked"));
  EXPECT_FALSE(h.world->object("blue").flag("lit"));
}

TEST_F(Buttons, ButtonOnWhileTheRedLockIsOnUnlocksThenPresses) {
  const auto& report = h.run("button_on", {{"target", ref("blue")}});
  ASSERT_EQ(report.state, sa::ActivationState::Succeeded) << report.message;
  EXPECT_THAT(h.world->motion_log(), ElementsAre("push red_lock", "push blue"));
  EXPECT_TRUE(h.world->object("blue").flag("lit"));
  EXPECT_EQ(h.world->requests()[0].requester, "unlock_button");
  EXPECT_EQ(h.world->requests()[1].requester, "push_button");
}

TEST_F(Buttons, AGuardRejectionReachesTheActivationAsCannotFinish) {
  h.world->reject("push", "red_lock", "guard rejected: the forearm would hit the table");
  const auto& report = h.run("button_on", {{"target", ref("blue")}});
  EXPECT_EQ(report.message,
            "activation of button_on(blue) failed: push_button: precondition button_unlocked(blue) could not be met: "
            "unlock_button: motion push on red_lock failed: guard rejected: the forearm would hit the table");
}

TEST_F(Buttons, PushButtonIsRecognisedFromTheHumansPerspective) {
  h.world->set_agent(sa::Agent::Human, sa::AgentState{{0.8, 0, 0}, {0.31, 0.01, 0.04}, std::nullopt, 0.8});
  ContextTree sims;
  auto push = h.repertoire().segment("push_button");
  ContextScope sim = sims.begin_root("sim_h1");
  ASSERT_TRUE(push->context_generator()->fill(*sim, *h.world, sa::Agent::Human));
  EXPECT_EQ(sim->get<ObjectRef>("target"), ref("blue"));
  EXPECT_FALSE(h.repertoire().condition(push->goal())->is_met(*sim, *h.world));  // the human failed: blue is locked
  EXPECT_FALSE(h.repertoire().condition("button_unlocked")->is_met(*sim, *h.world));  // ...because of the lock
}

TEST_F(Buttons, UnlockButtonIsRecognisedFromTheHumansPerspectiveAsAQuestionAboutTheButton) {
  // The human's hand on the red lock: unlock_button's generator finds the lock and answers
  // with the button it locks, which is the parameter its goal button_unlocked takes.
  h.world->set_agent(sa::Agent::Human, sa::AgentState{{0.8, 0, 0}, {0.30, 0.10, 0.04}, std::nullopt, 0.8});
  auto unlock = h.repertoire().segment("unlock_button");
  const auto found = unlock->context_generator()->generate(*h.world, sa::Agent::Human);
  ASSERT_TRUE(found.has_value());
  ASSERT_EQ(found->parameters.size(), 1u);
  EXPECT_EQ(found->parameters[0].first, "target");
  EXPECT_EQ(std::get<ObjectRef>(found->parameters[0].second), ref("blue"));
  EXPECT_NEAR(found->distance, 0.04, 1e-9);  // the hand's distance to the lock, kept
  EXPECT_THAT(found->summary, ::testing::HasSubstr("red_lock"));

  ContextTree sims;
  ContextScope sim = sims.begin_root("sim_h1");
  ASSERT_TRUE(unlock->context_generator()->fill(*sim, *h.world, sa::Agent::Human));
  EXPECT_EQ(sim->get<ObjectRef>("target"), ref("blue"));
  const auto goal = h.repertoire().condition(unlock->goal());
  EXPECT_EQ(goal->name(), "button_unlocked");
  EXPECT_FALSE(goal->is_met(*sim, *h.world));  // is blue unlocked? not while red_lock is on
  h.world->object("red_lock").properties["on"] = Value{false};
  h.world->object("blue").properties["locked"] = Value{false};
  EXPECT_TRUE(goal->is_met(*sim, *h.world));  // the human's unlock worked
}

TEST(ButtonsRuntime, AConfiguredGoalRunsThroughTheRuntime) {
  auto world = std::make_shared<TestWorld>();
  world->add_button("blue", {0.3, 0.0, 0.0});
  world->add_lock("red_lock", "blue", {0.3, 0.1, 0.0}, true);
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(parse_config(R"(plugins: {load: [actions_buttons]}
scheduler: {rate_hz: 100, clock: sim, duration_s: 0.5}
components:
  - {name: buttons, type: actions.buttons, params: {goal: button_on, goal_parameters: {target: "@blue"}}}
  - {name: world, type: world.action_test_world}
)",
                               "buttons.yaml"),
                  log);
  register_test_world(runtime.registry(), world);
  runtime.run();
  EXPECT_THAT(world->motion_log(), ElementsAre("push red_lock", "push blue"));
  EXPECT_TRUE(world->object("blue").flag("lit"));
  bool finished = false;
  for (const auto& e : log.events()) {
    if (e.type == "activation_finished") {
      finished = true;
      EXPECT_EQ(e.payload["state"], "succeeded");
      EXPECT_EQ(e.payload["message"], "button_on(blue) achieved");
      EXPECT_EQ(e.payload["motions"], 2);
    }
  }
  EXPECT_TRUE(finished);
}

TEST(ButtonsRuntime, WithoutAWorldViewTheConfigIsRefusedBeforeTheFirstTick) {
  // Only the motion port: the library requires the WorldView too, which nobody provides.
  class MotionsOnly final : public Component {
   public:
    explicit MotionsOnly(std::shared_ptr<TestWorld> w) : world_(std::move(w)) {}
    void configure(selfsim::Setup& setup) override { setup.provide<sa::MotionPort>(world_); }
    void tick(TickContext&) override {}

   private:
    std::shared_ptr<TestWorld> world_;
  };
  auto world = std::make_shared<TestWorld>();
  EventLog log;
  Runtime runtime(parse_config(R"(plugins: {load: [actions_buttons]}
scheduler: {rate_hz: 100, clock: sim, duration_s: 0.5}
components:
  - {name: buttons, type: actions.buttons}
  - {name: motor, type: motor.motions_only}
)",
                               "no_view.yaml"),
                  log);
  TypeInfo info{
      "motor.motions_only",
      "Provides a MotionPort and nothing else",
      Stage::Motor,
      {},
      [world](const ComponentArgs&) -> std::unique_ptr<Component> { return std::make_unique<MotionsOnly>(world); }};
  runtime.registry().commit(PluginInfo{"motions_only", "1.0.0", "", "", "", {info.name}}, nullptr, {info});
  try {
    runtime.prepare();
    FAIL() << "prepare() accepted an action library without a WorldView provider";
  } catch (const ValidationError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0],
              "no_view.yaml:4:5: component 'buttons' (actions.buttons) requires the service "
              "segmentable_actions::WorldView, which no component of this config provides "
              "(belief.system with world_view: true (the world as believed) or world.virtual with "
              "world_view: true (the simulator's ground truth) provides it)");
  }
}

}  // namespace
}  // namespace selfsim::actions_test
