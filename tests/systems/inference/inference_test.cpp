// Inference and help on a small button world: candidates ranked by fit, the goal judged in
// a simulation context, and each help strategy with the rules around it.
#include "selfsim/inference/inference.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../actions/mini_domain.hpp"
#include "selfsim/segmentable_actions/testing/test_world.hpp"

namespace {

using namespace selfsim;
using namespace selfsim::inference;
namespace sa = selfsim::segmentable_actions;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// The test world's motions, plus the gestures it does not know (nod, point), which succeed
// after a few ticks and are logged.
class Gestures final : public sa::MotionPort {
 public:
  explicit Gestures(std::shared_ptr<sa::testing::TestWorld> world) : world_(std::move(world)) {}
  sa::MotionId request(const sa::MotionRequest& request) override {
    if (request.motion != "nod" && request.motion != "point") return world_->request(request);
    gestures.push_back(request.describe());
    const sa::MotionId id = next_++;
    due_[id] = world_->ticks() + 3;
    return id;
  }
  [[nodiscard]] sa::MotionStatus status(sa::MotionId id) const override {
    auto it = due_.find(id);
    if (it == due_.end()) return world_->status(id);
    return {world_->ticks() >= it->second ? sa::MotionState::Succeeded : sa::MotionState::Running, {}};
  }
  void cancel(sa::MotionId id) override {
    if (!due_.contains(id)) world_->cancel(id);
  }
  std::vector<std::string> gestures;

 private:
  std::shared_ptr<sa::testing::TestWorld> world_;
  std::map<sa::MotionId, std::uint64_t> due_;
  sa::MotionId next_ = 1'000'000;
};

const Eigen::Vector3d kBlue(0.34, -0.17, 0.0), kRed(0.27, -0.06, 0.0), kGreen(0.36, -0.30, 0.0);

struct Rig {
  explicit Rig(InferenceOptions options = defaults()) {
    world->add_button("blue", kBlue);
    world->add_button("green", kGreen);
    world->add_lock("red", "blue", kRed, /*on=*/false);
    repertoire->add(sa::mini::library());
    executive = std::make_unique<sa::Executive>(repertoire, world, gestures);
    inference = std::make_unique<Inference>(repertoire, tree, options);
  }
  static InferenceOptions defaults() {
    InferenceOptions o;
    o.settle_s = 0.5;
    o.hold_off_s = 1.0;
    o.retry_s = 0.2;
    return o;
  }
  void hand_at(const Eigen::Vector3d& p) { world->set_agent(sa::Agent::Human, {Eigen::Vector3d(1.2, 0, 0.3), p}); }
  // The person pushes: a chunk from t to t + 0.5 s recognised as `motion`.
  void perform(const std::string& motion, const Eigen::Vector3d& hand) {
    hand_at(hand);
    ++chunk;
    inference->motion_started(chunk, t);
    run(0.3);
    inference->motion_recognized(chunk, motion, t);
    run(0.2);
    inference->motion_ended(chunk, t);
    run(0.01);  // judged in the tick the motion ended in, as the component does
  }
  void run(double seconds) {
    const int ticks = static_cast<int>(std::lround(seconds / 0.01));
    for (int i = 0; i < ticks; ++i) {
      t += 0.01;
      for (auto& e : inference->tick(t, *world, *executive, *gestures)) events.push_back(std::move(e));
      executive->tick();
      world->tick();
    }
  }
  [[nodiscard]] std::vector<std::string> types() const {
    std::vector<std::string> out;
    for (const auto& e : events) out.push_back(e.type);
    return out;
  }
  [[nodiscard]] const InferenceEvent& first(const std::string& type) const {
    for (const auto& e : events) {
      if (e.type == type) return e;
    }
    throw std::runtime_error("no " + type + " event");
  }
  [[nodiscard]] std::vector<std::string> strategies() const {
    std::vector<std::string> out;
    for (const auto& e : events) {
      if (e.type == "help_decided") out.push_back(e.payload["strategy"]);
    }
    return out;
  }

  std::shared_ptr<sa::testing::TestWorld> world = std::make_shared<sa::testing::TestWorld>();
  std::shared_ptr<Gestures> gestures = std::make_shared<Gestures>(world);
  std::shared_ptr<sa::Repertoire> repertoire = std::make_shared<sa::Repertoire>();
  ContextTree tree;
  std::unique_ptr<sa::Executive> executive;
  std::unique_ptr<Inference> inference;
  std::vector<InferenceEvent> events;
  double t = 0.0;
  std::uint64_t chunk = 0;
};

TEST(Candidates, AreRankedByHowNearTheirObjectIsToTheHandNotByWhichComesFirst) {
  Rig rig;
  rig.hand_at(kRed + Eigen::Vector3d(0.0, -0.02, 0.0));  // on red, 11 cm from blue
  CandidateSearch onto_red = find_candidates(*rig.repertoire, "push", *rig.world);
  ASSERT_EQ(onto_red.candidates.size(), 2u);
  EXPECT_EQ(onto_red.candidates[0].segment->name(), "unlock_button");
  EXPECT_EQ(onto_red.candidates[1].segment->name(), "push_button");
  EXPECT_LT(onto_red.candidates[0].context.distance, onto_red.candidates[1].context.distance);

  rig.hand_at(kBlue + Eigen::Vector3d(0.0, 0.01, 0.0));
  CandidateSearch onto_blue = find_candidates(*rig.repertoire, "push", *rig.world);
  ASSERT_FALSE(onto_blue.empty());
  EXPECT_EQ(onto_blue.candidates[0].segment->name(), "push_button");
}

TEST(Candidates, AMotionNoSegmentPerformsHasNoneAndAnUnseenPersonFitsNothing) {
  Rig rig;
  rig.hand_at(kBlue);
  EXPECT_TRUE(find_candidates(*rig.repertoire, "wave", *rig.world).empty());
  sa::testing::TestWorld empty;
  empty.add_button("blue", kBlue);
  CandidateSearch unseen = find_candidates(*rig.repertoire, "push", empty);
  EXPECT_TRUE(unseen.empty());
  ASSERT_FALSE(unseen.rejected.empty());
  EXPECT_THAT(unseen.rejected[0].reason, HasSubstr("not perceived"));
}

TEST(SimulationContext, HoldsThePersonsParametersApartFromTheRobotsAndJudgesTheGoalThere) {
  Rig rig;
  rig.world->object("red").properties["on"] = Value{true};
  rig.world->object("blue").properties["locked"] = Value{true};
  rig.hand_at(kBlue);
  CandidateSearch search = find_candidates(*rig.repertoire, "push", *rig.world);
  ContextScope robot = rig.tree.begin_root("robot");
  SimulationContext simulation(rig.tree, "sim_h1", search.candidates.at(0));
  EXPECT_FALSE(robot->contains("target"));
  EXPECT_EQ(simulation.context().get<ObjectRef>("target").id, "blue");
  GoalVerdict verdict = simulation.evaluate(*rig.repertoire, *rig.world);
  EXPECT_EQ(verdict.label, "button_on(blue)");
  EXPECT_FALSE(verdict.met);
  ASSERT_EQ(verdict.unmet.size(), 1u);
  EXPECT_EQ(verdict.unmet[0].label, "button_unlocked(blue)");
}

TEST(Help, ASuccessIsAcknowledgedWithANodAfterTheSettleTime) {
  Rig rig;
  rig.perform("push", kBlue);
  rig.world->object("blue").properties["lit"] = Value{true};  // the person's press worked
  const double ended = rig.t;
  rig.run(0.4);
  EXPECT_EQ(rig.strategies().size(), 0u) << "judged before the settle time";
  rig.run(0.5);
  EXPECT_THAT(rig.strategies(), ElementsAre("acknowledge"));
  EXPECT_GE(rig.first("goal_evaluated").payload["since_motion_end_s"].get<double>(), 0.5 - 1e-9);
  EXPECT_TRUE(rig.first("goal_evaluated").payload["met"].get<bool>());
  EXPECT_THAT(rig.gestures->gestures, ElementsAre("nod"));
  EXPECT_TRUE(rig.world->motion_log().empty());
  EXPECT_TRUE(rig.first("help_finished").payload["ok"].get<bool>());
  (void)ended;
}

TEST(Help, ARobotWithNoNodAcknowledgesWithoutAGesture) {
  InferenceOptions options = Rig::defaults();
  options.acknowledge_motion = "";
  Rig rig(options);
  rig.perform("push", kBlue);
  rig.world->object("blue").properties["lit"] = Value{true};
  rig.run(1.0);
  EXPECT_THAT(rig.strategies(), ElementsAre("acknowledge"));
  EXPECT_TRUE(rig.first("help_finished").payload["ok"].get<bool>());
  EXPECT_TRUE(rig.gestures->gestures.empty());
}

TEST(Help, AMotionWithNoFittingContextIsIgnoredAndAGestureNoActionPerformsToo) {
  Rig rig;
  rig.perform("push", Eigen::Vector3d(0.55, 0.05, 0.10));  // pressing the air
  rig.perform("wave", kBlue);
  rig.run(1.0);
  EXPECT_THAT(rig.strategies(), ElementsAre("ignore", "ignore"));
  EXPECT_THAT(rig.types(), ::testing::Not(::testing::Contains("goal_evaluated")));
  EXPECT_TRUE(rig.world->motion_log().empty());
  EXPECT_TRUE(rig.gestures->gestures.empty());
}

TEST(Help, AFailedPressWhosePreconditionsHeldIsRedoneOnTheSameButton) {
  Rig rig;
  rig.perform("push", kBlue);  // the hand slipped: blue stays off
  rig.run(1.0);
  EXPECT_THAT(rig.strategies(), ElementsAre("redo"));
  EXPECT_THAT(rig.world->motion_log(), ElementsAre("push blue"));
  EXPECT_TRUE(rig.world->object("blue").flag("lit"));
  EXPECT_TRUE(rig.first("help_finished").payload["ok"].get<bool>());
}

TEST(Help, ALockedButtonIsUnlockedAndThePersonLeftToFinish) {
  Rig rig;
  rig.world->object("red").properties["on"] = Value{true};
  rig.world->object("blue").properties["locked"] = Value{true};
  rig.perform("push", kBlue);
  rig.run(1.0);
  EXPECT_THAT(rig.strategies(), ElementsAre("achieve_preconditions"));
  EXPECT_EQ(rig.first("help_decided").payload["object"], "red");
  EXPECT_THAT(rig.world->motion_log(), ElementsAre("push red"));  // not blue: that is the person's
  EXPECT_FALSE(rig.world->object("blue").flag("locked"));
  EXPECT_FALSE(rig.world->object("blue").flag("lit"));
  EXPECT_EQ(rig.first("help_finished").payload["holding_off_s"].get<double>(), 1.0);
  // The person now presses blue themselves: acknowledged.
  rig.perform("push", kBlue);
  rig.world->object("blue").properties["lit"] = Value{true};
  rig.run(1.0);
  EXPECT_THAT(rig.strategies(), ElementsAre("achieve_preconditions", "acknowledge"));
  EXPECT_THAT(rig.world->motion_log(), ElementsAre("push red"));
}

TEST(Help, WhatTheRobotCannotReachItPointsAt) {
  InferenceOptions options = Rig::defaults();
  options.robot.reach = 0.2;  // blue is 0.38 m from the robot's base
  Rig rig(options);
  rig.perform("push", kBlue);
  rig.run(1.0);
  EXPECT_THAT(rig.strategies(), ElementsAre("point"));
  EXPECT_THAT(rig.first("help_decided").payload["reason"].get<std::string>(), HasSubstr("beyond its reach"));
  EXPECT_THAT(rig.gestures->gestures, ElementsAre("point on blue"));
  EXPECT_TRUE(rig.world->motion_log().empty());
}

TEST(Help, NeverWhileThePersonIsStillMoving) {
  Rig rig;
  rig.perform("push", kBlue);
  rig.run(0.3);
  rig.inference->motion_started(99, rig.t);  // the person moves on (not recognised)
  rig.run(1.5);
  EXPECT_TRUE(rig.strategies().empty()) << "judged while the person moved";
  rig.inference->motion_ended(99, rig.t);
  rig.run(0.4);
  EXPECT_TRUE(rig.strategies().empty()) << "judged before the person settled";
  rig.run(0.2);
  EXPECT_THAT(rig.strategies(), ElementsAre("redo"));
}

TEST(Help, AnAttemptTheSegmenterCutInTwoIsOneTrial) {
  Rig rig;
  rig.perform("push", kBlue);  // the hand slipped, and paused only an instant on the way
  rig.perform("push", kBlue);  // begins 0.01 s after the first ended
  rig.run(1.0);
  EXPECT_THAT(rig.strategies(), ElementsAre("redo"));
  std::size_t candidates = 0;
  for (const auto& e : rig.events) {
    if (e.type != "action_candidates") continue;
    ++candidates;
    EXPECT_EQ(e.payload["trial"], 1);
  }
  EXPECT_EQ(candidates, 2u);
  EXPECT_EQ(rig.inference->trials_started(), 1u);
  // Two presses 0.4 s apart are two attempts: the later supersedes the earlier.
  Rig apart;
  apart.perform("push", kBlue);
  apart.run(0.4);
  apart.perform("push", kBlue);
  apart.run(1.0);
  EXPECT_THAT(apart.strategies(), ElementsAre("ignore", "redo"));
  EXPECT_EQ(apart.inference->trials_started(), 2u);
}

TEST(Help, ARefusedHelpIsRetriedOnceThenGivenUpNeverMore) {
  Rig rig;
  rig.world->reject("push", "blue", "guard rejected: right_hand collides with the table");
  rig.perform("push", kBlue);
  rig.run(3.0);
  EXPECT_THAT(rig.types(), ::testing::Contains("help_retry"));
  EXPECT_THAT(rig.world->motion_log(), ElementsAre("push blue", "push blue"));
  const auto& finished = rig.first("help_finished");
  EXPECT_FALSE(finished.payload["ok"].get<bool>());
  EXPECT_THAT(finished.payload["reason"].get<std::string>(), HasSubstr("guard rejected"));
  EXPECT_EQ(finished.payload["tries"], 2);
}

TEST(Help, OneFailureIsHelpedOnceEvenIfThePersonTriesAgainMeanwhile) {
  InferenceOptions options = Rig::defaults();
  options.hold_off_s = 3.0;
  Rig rig(options);
  rig.world->object("red").properties["on"] = Value{true};
  rig.world->object("blue").properties["locked"] = Value{true};
  rig.perform("push", kBlue);
  rig.run(0.2);
  rig.perform("push", kBlue);  // tries again before the first was judged
  rig.run(1.0);
  rig.perform("push", kBlue);  // and again while the robot holds off: blue unlocked, not lit
  rig.run(0.7);
  std::vector<std::string> strategies = rig.strategies();
  EXPECT_EQ(std::count(strategies.begin(), strategies.end(), "achieve_preconditions"), 1);
  EXPECT_EQ(std::count(strategies.begin(), strategies.end(), "redo"), 0) << "helped while holding off";
  EXPECT_THAT(rig.world->motion_log(), ElementsAre("push red"));
}

// A view over the test world that keeps its history, as the Belief System's does.
class Remembering final : public sa::WorldView {
 public:
  explicit Remembering(const sa::testing::TestWorld& world) : world_(world) {}
  void record(double t) { history_.record(world_, t); }
  [[nodiscard]] const sa::WorldObject* find(std::string_view id) const override { return world_.find(id); }
  void visit(const std::function<void(const sa::WorldObject&)>& v) const override { world_.visit(v); }
  [[nodiscard]] std::optional<sa::AgentState> agent(sa::Agent a) const override { return world_.agent(a); }
  [[nodiscard]] std::unique_ptr<const sa::WorldView> at(double t) const override { return history_.at(t); }
  [[nodiscard]] bool keeps_history() const override { return true; }

 private:
  const sa::testing::TestWorld& world_;
  sa::WorldHistory history_;
};

TEST(Candidates, AreJudgedInTheWorldAsItWasWhenTheMotionEndedNotNow) {
  Rig rig;
  Remembering remembering(*rig.world);
  rig.hand_at(kBlue);
  remembering.record(1.0);
  rig.hand_at(Eigen::Vector3d(0.9, 0.3, 0.3));  // the hand is back home by the time it is judged
  remembering.record(1.5);
  Inference inference(rig.repertoire, rig.tree, Rig::defaults());
  inference.motion_started(1, 0.5);
  inference.motion_recognized(1, "push", 0.9);
  inference.motion_ended(1, 1.0);
  auto events = inference.tick(1.5, remembering, *rig.executive, *rig.gestures);
  ASSERT_GE(events.size(), 2u);
  EXPECT_EQ(events[0].type, "action_candidates");
  EXPECT_TRUE(events[0].payload["history"].get<bool>());
  EXPECT_EQ(events[1].type, "action_inferred");
  EXPECT_EQ(events[1].payload["parameters"]["target"], "blue");
}

TEST(WorldHistory, AnswersTheLatestStateAtOrBeforeATimeAndForgetsBeyondItsSpan) {
  sa::testing::TestWorld world;
  world.add_button("blue", kBlue);
  sa::WorldHistory history(1.0);
  EXPECT_EQ(history.at(0.0), nullptr);
  history.record(world, 0.0);
  world.object("blue").properties["lit"] = Value{true};
  history.record(world, 0.5);
  EXPECT_FALSE(history.at(0.4)->find("blue")->flag("lit"));
  EXPECT_TRUE(history.at(0.5)->find("blue")->flag("lit"));
  EXPECT_TRUE(history.at(9.0)->find("blue")->flag("lit"));
  history.record(world, 2.0);
  EXPECT_EQ(history.size(), 1u);  // 0.0 and 0.5 are more than 1 s before 2.0
}

}  // namespace
