// MovementPlayer and MotorSystem on a small test arm: a movement starts where the robot
// is and ends exactly at its last pose, holds, never asks a joint for more than `speed`
// times its velocity limit; the Motor System queues requests in order, reports their
// statuses and events, cancels, halts, and fails a movement the guard refused, holding
// the pose the guard last approved.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "../../support/small_arm.hpp"
#include "../../support/thrown.hpp"
#include "selfsim/motor_system/error.hpp"
#include "selfsim/motor_system/motor_system.hpp"
#include "selfsim/motor_system/movement_player.hpp"
#include "selfsim/motor_system/pose_graph.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::motor_system {
namespace {

using test_support::arm_q;
using test_support::small_arm;
using test_support::thrown_message;
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::StartsWith;

// lift: slow enough as authored in its hold, stretched in its moves. sweep: far apart
// poses with tiny authored durations, one step of each interpolation. aim_at: a blended
// pose and contacts. grab: a slow one. settle: to a pose whose values are small next to
// the start's (where from + (to - from) is not `to` in floating point).
const char* const kGraph = R"(rest: home
poses:
  home: {elbow: 0.5}
  up: {shoulder: 1.0}
  far: {shoulder: -1.5, elbow: 2.5, wrist: 6.0, finger_l: 0.04}
  open: {finger_l: 0.04}
  fine: {shoulder: 0.0404, elbow: 0.0017, wrist: 0.00001, finger_l: 0.0003}
blended:
  aim:
    parameters: {a: [0, 1]}
    base: up
    examples:
      - {at: [0], joints: {elbow: 0.2}}
      - {at: [1], joints: {elbow: 1.2}}
movements:
  lift: {path: [{pose: up, duration: 0.6, hold: 0.5}, {pose: home, duration: 0.4}]}
  sweep:
    path:
      - {pose: far, duration: 0.1}
      - {pose: up, duration: 0.1, interpolation: linear}
      - {pose: home, duration: 0.1, interpolation: smooth}
  aim_at: {contacts: [hand], path: [{pose: aim, duration: 0.5}, home]}
  grab: {contacts: [left_jaw, right_jaw], path: [{pose: open, duration: 3.0}, {pose: home, duration: 3.0}]}
  settle: {path: [fine]}
)";

constexpr double kDt = 0.01;
constexpr double kSpeed = 0.8;

std::shared_ptr<const PoseGraph> graph() {
  static const auto g = std::make_shared<const PoseGraph>(PoseGraph::parse(kGraph, "arm_graph.yaml", *small_arm()));
  return g;
}

Eigen::VectorXd pose_q(const std::string& name, const PoseParameters& p = {}) {
  Eigen::VectorXd q(4);
  EXPECT_EQ(graph()->configuration(graph()->find_pose(name).value(), p, q), "");
  return q;
}

MovementPlayer player(const std::string& movement, const Eigen::VectorXd& start, const PoseParameters& p = {}) {
  return MovementPlayer(*graph(), *small_arm(), graph()->find_movement(movement).value(), start, p, kSpeed);
}

// The largest |dq_j| / (dt * v_j) over one tick: at most `speed` if the player keeps to it.
double speed_used(const Eigen::VectorXd& previous, const Eigen::VectorXd& next, double dt) {
  return ((next - previous).cwiseAbs().array() / (dt * small_arm()->velocity_limits().array())).maxCoeff();
}

PlayRequest play(const std::string& name, PoseParameters parameters = {}, std::string target = {}) {
  PlayRequest r;
  r.name = name;
  r.parameters = std::move(parameters);
  r.target = std::move(target);
  r.requester = "test";
  return r;
}

// Steps until `done` holds (or a generous limit); returns the number of ticks.
int step_until(MotorSystem& motor, const std::function<bool()>& done, int limit = 100000) {
  int ticks = 0;
  while (!done() && ticks < limit) {
    (void)motor.step(kDt);
    ++ticks;
  }
  EXPECT_LT(ticks, limit) << "the condition never held";
  return ticks;
}

std::vector<std::pair<PlayEvent::Kind, std::uint64_t>> kinds(const std::vector<PlayEvent>& events) {
  std::vector<std::pair<PlayEvent::Kind, std::uint64_t>> out;
  for (const auto& e : events) out.emplace_back(e.kind, e.id);
  return out;
}

// --- MovementPlayer ----------------------------------------------------------------------

TEST(MovementPlayer, StartsExactlyWhereTheRobotIs) {
  const Eigen::VectorXd start = arm_q(0.3, 1.1, -2.0, 0.01);  // not a pose of the graph
  MovementPlayer p = player("lift", start);
  Eigen::VectorXd q(4);
  EXPECT_TRUE(p.advance(0.0, q));
  EXPECT_EQ(q, start);
  const GraphPosition at = p.position();
  EXPECT_EQ(at.movement, "lift");
  EXPECT_EQ(at.step, 0u);
  EXPECT_EQ(at.from_pose, "");  // wherever it was
  EXPECT_EQ(at.to_pose, "up");
  EXPECT_EQ(at.fraction, 0.0);
  // The first tick moves only a little (minimum jerk starts at rest).
  Eigen::VectorXd first(4);
  EXPECT_TRUE(p.advance(kDt, first));
  EXPECT_LT((first - start).lpNorm<Eigen::Infinity>(), 1e-3);
  EXPECT_NE(first, start);
}

TEST(MovementPlayer, EndsExactlyAtItsLastPoseAndStaysThere) {
  for (const std::string name : {"lift", "sweep", "grab"}) {
    MovementPlayer p = player(name, arm_q(0.3, 1.1, -2.0, 0.01));
    Eigen::VectorXd q(4);
    int ticks = 0;
    while (p.advance(kDt, q)) ++ticks;
    EXPECT_TRUE(p.finished());
    EXPECT_EQ(q, pose_q("home")) << name;  // bit for bit
    EXPECT_EQ(q, p.step_target(graph()->movements()[*graph()->find_movement(name)].steps.size() - 1));
    EXPECT_NEAR(ticks * kDt, p.total_duration(), kDt + 1e-9) << name;
    for (int k = 0; k < 5; ++k) {
      EXPECT_FALSE(p.advance(kDt, q));
      EXPECT_EQ(q, pose_q("home"));
    }
    EXPECT_EQ(p.position().fraction, 1.0);
    EXPECT_EQ(p.position().to_pose, "home");
  }
}

TEST(MovementPlayer, EndsBitForBitAtAPoseOfSmallValues) {
  MovementPlayer p = player("settle", arm_q(1.2, 2.3, -2.9, 0.037));
  Eigen::VectorXd q(4);
  while (p.advance(kDt, q)) {
  }
  EXPECT_EQ(q, pose_q("fine"));
  EXPECT_EQ(q[1], 0.0017);
}

TEST(MovementPlayer, HoldsAPoseForItsHold) {
  MovementPlayer p = player("lift", pose_q("home"));
  Eigen::VectorXd q(4);
  // Step 0 moves home -> up (stretched: the shoulder's 1 rad at 0.8 x 2 rad/s, times
  // 1.875 for minimum jerk's peak), then holds up for 0.5 s.
  const double move = 1.0 / (kSpeed * 2.0) * 1.875;
  EXPECT_NEAR(p.total_duration(), 2.0 * move + 0.5, 1e-12);
  double t = 0.0;
  int held = 0;
  while (p.advance(kDt, q)) {
    t += kDt;
    if (t > move + 1e-9 && t < move + 0.5 - 1e-9) {
      ++held;
      EXPECT_EQ(q, pose_q("up")) << "t = " << t;
      const GraphPosition at = p.position();
      EXPECT_EQ(at.step, 0u);
      EXPECT_EQ(at.to_pose, "up");
      EXPECT_EQ(at.fraction, 1.0);
    }
  }
  EXPECT_GE(held, 48);
}

TEST(MovementPlayer, NeverExceedsSpeedTimesTheVelocityLimits) {
  for (const double dt : {0.01, 0.013, 0.0025}) {
    for (const std::string name : {"lift", "sweep", "grab", "aim_at"}) {
      MovementPlayer p = player(name, arm_q(1.4, 0.0, 2.0, 0.0), {{"a", 0.7}});
      Eigen::VectorXd previous = arm_q(1.4, 0.0, 2.0, 0.0), q(4);
      double peak = 0.0;
      while (p.advance(dt, q)) {
        peak = std::max(peak, speed_used(previous, q, dt));
        previous = q;
      }
      peak = std::max(peak, speed_used(previous, q, dt));
      EXPECT_LE(peak, kSpeed * (1.0 + 1e-9)) << name << " at dt " << dt;
      // The stretched durations are tight: the fastest joint comes close to the bound.
      if (name == "sweep") {
        EXPECT_GT(peak, 0.95 * kSpeed) << name << " at dt " << dt;
      }
    }
  }
}

TEST(MovementPlayer, StretchesShortStepsToTheVelocityLimits) {
  MovementPlayer p = player("sweep", pose_q("home"));
  // home -> far: the elbow's 2 rad at 0.8 x 1 rad/s rules, times 1.875 for minimum jerk;
  // far -> up linear: the elbow's 2.0 rad (wrist 6 rad at 3.2 rad/s is shorter);
  // up -> home smooth: the shoulder's 1 rad at 1.6 rad/s, times 1.5.
  EXPECT_NEAR(p.total_duration(), 2.0 / 0.8 * 1.875 + 2.0 / 0.8 + 1.0 / 1.6 * 1.5, 1e-12);
  // An authored duration longer than the limits need is kept.
  MovementPlayer slow = player("grab", pose_q("home"));
  EXPECT_NEAR(slow.total_duration(), 6.0, 1e-12);
}

TEST(MovementPlayer, PositionThroughAMovement) {
  MovementPlayer p = player("sweep", pose_q("home"));
  Eigen::VectorXd q(4);
  std::vector<std::string> seen;
  double last_fraction = -1.0;
  std::size_t last_step = 0;
  while (p.advance(kDt, q)) {
    const GraphPosition at = p.position();
    EXPECT_EQ(at.movement, "sweep");
    const std::string edge = at.from_pose + ">" + at.to_pose;
    if (seen.empty() || seen.back() != edge) seen.push_back(edge);
    if (at.step == last_step) {
      EXPECT_GE(at.fraction, last_fraction);
    }
    EXPECT_GE(at.fraction, 0.0);
    EXPECT_LE(at.fraction, 1.0);
    last_fraction = at.fraction;
    last_step = at.step;
  }
  EXPECT_THAT(seen, ElementsAre(">far", "far>up", "up>home"));
}

TEST(MovementPlayer, ToPoseGoesThereAndHolds) {
  MovementPlayer p =
      MovementPlayer::to_pose(*graph(), *small_arm(), *graph()->find_pose("open"), pose_q("home"), {}, kSpeed, 2.0);
  EXPECT_EQ(p.position().movement, "open");
  EXPECT_EQ(p.position().to_pose, "open");
  // 0.04 m at 0.8 x 0.1 m/s, times 1.875: 0.9375 s, then 2 s of hold.
  EXPECT_NEAR(p.total_duration(), 0.9375 + 2.0, 1e-12);
  Eigen::VectorXd q(4);
  int ticks = 0;
  while (p.advance(kDt, q)) ++ticks;
  EXPECT_EQ(q, pose_q("open"));
  EXPECT_NEAR(ticks * kDt, 2.9375, kDt + 1e-9);
}

TEST(MovementPlayer, RefusesBadParametersAndStarts) {
  EXPECT_EQ(thrown_message<MotorError>([] { (void)player("aim_at", pose_q("home")); }),
            "movement 'aim_at': blended pose 'aim' needs parameter 'a'");
  EXPECT_EQ(thrown_message<MotorError>([] {
              (void)player("aim_at", pose_q("home"), {{"a", -0.5}});
            }),
            "movement 'aim_at': aim: parameter a = -0.5 is outside [0, 1]");
  EXPECT_THAT(thrown_message<MotorError>([] { (void)player("lift", Eigen::VectorXd::Zero(3)); }),
              AllOf(HasSubstr("movement 'lift'"), HasSubstr("3 values, the robot has 4 degrees of freedom")));
  EXPECT_THAT(thrown_message<MotorError>([] { (void)player("lift", arm_q(0, std::nan(""), 0, 0)); }),
              HasSubstr("the start configuration is not finite"));
  EXPECT_THAT(thrown_message<MotorError>([] {
                (void)MovementPlayer(*graph(), *small_arm(), *graph()->find_movement("lift"), pose_q("home"), {}, 1.5);
              }),
              HasSubstr("speed must be in (0, 1]"));
  EXPECT_THAT(thrown_message<MotorError>([] {
                (void)MovementPlayer(*graph(), *small_arm(), *graph()->find_movement("lift"), pose_q("home"), {}, 0.0);
              }),
              HasSubstr("speed must be in (0, 1]"));
}

// --- MotorSystem -------------------------------------------------------------------------

TEST(MotorSystem, StartsAtRestAndHoldsWhenIdle) {
  MotorSystem motor(graph(), small_arm());
  EXPECT_TRUE(motor.idle());
  EXPECT_EQ(motor.current(), pose_q("home"));
  EXPECT_EQ(motor.position().to_pose, "home");
  EXPECT_EQ(motor.position().movement, "");
  const JointTargets& t = motor.step(kDt);
  EXPECT_EQ(t.sequence, 1u);
  EXPECT_EQ(t.positions, pose_q("home"));
  EXPECT_EQ(t.movement, "");
  EXPECT_THAT(t.contacts, IsEmpty());
  EXPECT_EQ(motor.step(kDt).sequence, 2u);
}

TEST(MotorSystem, QueuesRequestsInOrderWithIdsAndStatuses) {
  MotorSystem motor(graph(), small_arm());
  const std::uint64_t a = motor.request(play("lift"));
  const std::uint64_t b = motor.request(play("grab"));
  const std::uint64_t c = motor.request(play("up"));
  EXPECT_EQ(b, a + 1);
  EXPECT_EQ(c, b + 1);
  EXPECT_EQ(motor.status(a).state, PlayState::Queued);
  EXPECT_FALSE(motor.idle());

  std::uint64_t sequence = motor.step(kDt).sequence;
  EXPECT_EQ(motor.status(a).state, PlayState::Running);
  EXPECT_EQ(motor.status(b).state, PlayState::Queued);
  EXPECT_EQ(motor.position().movement, "lift");
  EXPECT_EQ(motor.step(kDt).movement, "lift");

  sequence += 1;  // the second step above
  std::vector<std::string> order;
  while (!motor.idle()) {
    const JointTargets& t = motor.step(kDt);
    EXPECT_EQ(t.sequence, sequence + 1) << "one sequence number per step";
    sequence = t.sequence;
    if (!t.movement.empty() && (order.empty() || order.back() != t.movement)) order.push_back(t.movement);
  }
  EXPECT_THAT(order, ElementsAre("lift", "grab", "up"));
  for (const auto id : {a, b, c}) {
    EXPECT_EQ(motor.status(id).state, PlayState::Succeeded);
    EXPECT_EQ(motor.status(id).reason, "");
  }
  EXPECT_EQ(motor.current(), pose_q("up"));
  EXPECT_EQ(motor.position().to_pose, "up");
  const auto events = motor.take_events();
  EXPECT_THAT(kinds(events),
              ElementsAre(std::pair{PlayEvent::Kind::Started, a}, std::pair{PlayEvent::Kind::Finished, a},
                          std::pair{PlayEvent::Kind::Started, b}, std::pair{PlayEvent::Kind::Finished, b},
                          std::pair{PlayEvent::Kind::Started, c}, std::pair{PlayEvent::Kind::Finished, c}));
  EXPECT_EQ(events[0].name, "lift");
  EXPECT_EQ(events[0].requester, "test");
  EXPECT_THAT(motor.take_events(), IsEmpty());
  EXPECT_THAT(motor.status(999).reason, HasSubstr("unknown motion id 999"));
}

TEST(MotorSystem, TheTargetsFollowTheMovementsWithoutAJump) {
  MotorSystem motor(graph(), small_arm());
  (void)motor.request(play("sweep"));
  (void)motor.request(play("lift"));
  Eigen::VectorXd previous = motor.current();
  double peak = 0.0;
  for (int k = 0; k < 2000 && !motor.idle(); ++k) {
    const JointTargets& t = motor.step(kDt);
    peak = std::max(peak, speed_used(previous, t.positions, kDt));
    previous = t.positions;
  }
  EXPECT_TRUE(motor.idle());
  EXPECT_LE(peak, kSpeed * (1.0 + 1e-9));
}

TEST(MotorSystem, UnknownNameFailsAtOnceWithDidYouMean) {
  MotorSystem motor(graph(), small_arm());
  const std::uint64_t id = motor.request(play("lfit"));
  EXPECT_EQ(motor.status(id).state, PlayState::Failed);
  EXPECT_EQ(motor.status(id).reason, "no movement or pose 'lfit' in the pose graph (did you mean 'lift'?)");
  EXPECT_TRUE(motor.idle());
  const auto events = motor.take_events();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, PlayEvent::Kind::Failed);
  EXPECT_EQ(events[0].requester, "test");
  EXPECT_EQ(events[0].reason, motor.status(id).reason);
  EXPECT_EQ(motor.status(motor.request(play("zzzzzzzz"))).reason, "no movement or pose 'zzzzzzzz' in the pose graph");
  // reject(): a request that cannot be played for another reason.
  const std::uint64_t r = motor.reject(play("lift", {}, "ghost"), "no object 'ghost' in the world view");
  EXPECT_EQ(motor.status(r).state, PlayState::Failed);
  EXPECT_EQ(motor.status(r).reason, "no object 'ghost' in the world view");
  EXPECT_TRUE(motor.idle());
}

TEST(MotorSystem, BlendParametersOutOfRangeFailTheRequest) {
  MotorSystem motor(graph(), small_arm());
  const std::uint64_t bad = motor.request(play("aim_at", {{"a", 2.0}}));
  const std::uint64_t missing = motor.request(play("aim_at"));
  const std::uint64_t good = motor.request(play("grab"));
  (void)motor.step(kDt);
  EXPECT_EQ(motor.status(bad).state, PlayState::Failed);
  EXPECT_EQ(motor.status(bad).reason, "movement 'aim_at': aim: parameter a = 2 is outside [0, 1]");
  EXPECT_EQ(motor.status(missing).reason, "movement 'aim_at': blended pose 'aim' needs parameter 'a'");
  EXPECT_EQ(motor.status(good).state, PlayState::Running);  // the queue goes on
}

TEST(MotorSystem, CancelRunningHoldsWhereItIs) {
  MotorSystem motor(graph(), small_arm());
  const std::uint64_t id = motor.request(play("aim_at", {{"a", 0.5}}, "button"));
  for (int k = 0; k < 40; ++k) (void)motor.step(kDt);
  const Eigen::VectorXd there = motor.step(kDt).positions;
  EXPECT_NE(there, pose_q("home"));
  EXPECT_THAT(motor.step(kDt).contacts, ElementsAre(ContactAllowance{"hand", "button"}));
  const Eigen::VectorXd last = motor.current();
  motor.cancel(id);
  EXPECT_EQ(motor.status(id).state, PlayState::Failed);
  EXPECT_EQ(motor.status(id).reason, "cancelled");
  EXPECT_TRUE(motor.idle());
  for (int k = 0; k < 3; ++k) {
    const JointTargets& t = motor.step(kDt);
    EXPECT_EQ(t.positions, last);
    EXPECT_EQ(t.movement, "");
    EXPECT_THAT(t.contacts, IsEmpty()) << "the contact ends with the movement";
  }
  motor.cancel(id);  // an ended id: ignored
  motor.cancel(12345);
  EXPECT_EQ(motor.status(id).reason, "cancelled");
}

TEST(MotorSystem, CancelQueuedDropsIt) {
  MotorSystem motor(graph(), small_arm());
  const std::uint64_t a = motor.request(play("lift"));
  const std::uint64_t b = motor.request(play("grab"));
  const std::uint64_t c = motor.request(play("up"));
  (void)motor.step(kDt);
  motor.cancel(b);
  EXPECT_EQ(motor.status(b).state, PlayState::Failed);
  EXPECT_EQ(motor.status(b).reason, "cancelled");
  EXPECT_EQ(motor.status(a).state, PlayState::Running);
  std::vector<std::string> order;
  step_until(motor, [&] { return motor.idle(); });
  for (const auto& e : motor.take_events()) {
    if (e.kind == PlayEvent::Kind::Started) order.push_back(e.name);
  }
  EXPECT_THAT(order, ElementsAre("lift", "up"));
  EXPECT_EQ(motor.status(c).state, PlayState::Succeeded);
}

TEST(MotorSystem, RefusedFailsTheRunningRequestAndHoldsTheLastSafePose) {
  MotorSystem motor(graph(), small_arm());
  const std::uint64_t id = motor.request(play("aim_at", {{"a", 0.5}}, "button"));
  const std::uint64_t next = motor.request(play("lift"));
  for (int k = 0; k < 30; ++k) (void)motor.step(kDt);
  const JointTargets& t = motor.step(kDt);
  const std::uint64_t refused_sequence = t.sequence;
  const Eigen::VectorXd last_safe = arm_q(0.2, 0.6, 0.0, 0.0);
  (void)motor.take_events();
  motor.refused(refused_sequence, "world_collision hand table", last_safe);
  EXPECT_EQ(motor.status(id).state, PlayState::Failed);
  EXPECT_EQ(motor.status(id).reason, "guard rejected: world_collision hand table");
  EXPECT_EQ(motor.current(), last_safe);
  const auto events = motor.take_events();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, PlayEvent::Kind::Failed);
  EXPECT_EQ(events[0].id, id);
  EXPECT_EQ(events[0].reason, "guard rejected: world_collision hand table");
  EXPECT_EQ(events[0].requester, "test");
  // The next request starts from the pose the guard approved.
  const JointTargets& after = motor.step(kDt);
  EXPECT_EQ(motor.status(next).state, PlayState::Running);
  EXPECT_THAT(after.contacts, IsEmpty());
  EXPECT_LE(speed_used(last_safe, after.positions, kDt), kSpeed * (1.0 + 1e-9));
  EXPECT_LT((after.positions - last_safe).lpNorm<Eigen::Infinity>(), 1e-3);
}

TEST(MotorSystem, RefusedWithNothingQueuedHoldsTheLastSafePose) {
  MotorSystem motor(graph(), small_arm());
  const std::uint64_t id = motor.request(play("lift"));
  for (int k = 0; k < 30; ++k) (void)motor.step(kDt);
  const std::uint64_t seq = motor.step(kDt).sequence;
  const Eigen::VectorXd last_safe = arm_q(0.1, 0.5, 0.0, 0.0);
  motor.refused(seq, "self_collision hand upper_arm", last_safe);
  EXPECT_EQ(motor.status(id).reason, "guard rejected: self_collision hand upper_arm");
  EXPECT_TRUE(motor.idle());
  for (int k = 0; k < 3; ++k) {
    const JointTargets& t = motor.step(kDt);
    EXPECT_EQ(t.positions, last_safe);
    EXPECT_EQ(t.movement, "");
  }
}

TEST(MotorSystem, ALaterRequestThatHadStartedRestartsFromTheLastSafePose) {
  MotorSystem motor(graph(), small_arm());
  const std::uint64_t first = motor.request(play("lift"));
  const std::uint64_t second = motor.request(play("grab"));
  // Play lift to its end, and a few ticks of grab.
  std::uint64_t last_of_first = 0;
  for (int k = 0; k < 10000 && motor.status(first).state != PlayState::Succeeded; ++k) {
    const JointTargets& t = motor.step(kDt);
    if (t.movement == "lift") last_of_first = t.sequence;
  }
  for (int k = 0; k < 5; ++k) (void)motor.step(kDt);
  ASSERT_EQ(motor.status(second).state, PlayState::Running);
  ASSERT_GT(last_of_first, 0u);
  // The guard's answer to lift's last target arrives late: lift fails, grab starts over.
  const Eigen::VectorXd last_safe = arm_q(0.9, 0.5, 0.0, 0.0);
  (void)motor.take_events();
  motor.refused(last_of_first, "world_collision hand table", last_safe);
  EXPECT_EQ(motor.status(first).state, PlayState::Failed);
  EXPECT_EQ(motor.status(first).reason, "guard rejected: world_collision hand table");
  EXPECT_EQ(motor.status(second).state, PlayState::Queued);
  EXPECT_EQ(motor.current(), last_safe);
  const JointTargets& t = motor.step(kDt);
  EXPECT_EQ(motor.status(second).state, PlayState::Running);
  EXPECT_EQ(t.movement, "grab");
  EXPECT_LT((t.positions - last_safe).lpNorm<Eigen::Infinity>(), 1e-3) << "grab starts again from the safe pose";
  const auto events = motor.take_events();
  EXPECT_THAT(kinds(events),
              ElementsAre(std::pair{PlayEvent::Kind::Failed, first}, std::pair{PlayEvent::Kind::Started, second}));
  step_until(motor, [&] { return motor.idle(); });
  EXPECT_EQ(motor.status(second).state, PlayState::Succeeded);
  EXPECT_EQ(motor.current(), pose_q("home"));
}

TEST(MotorSystem, HaltFailsEverythingAndHolds) {
  MotorSystem motor(graph(), small_arm());
  const std::uint64_t a = motor.request(play("lift"));
  const std::uint64_t b = motor.request(play("grab"));
  for (int k = 0; k < 10; ++k) (void)motor.step(kDt);
  const Eigen::VectorXd q = arm_q(0.2, 0.5, 0.0, 0.0);
  motor.halt("the motor path failed", q);
  EXPECT_TRUE(motor.idle());
  EXPECT_EQ(motor.status(a).state, PlayState::Failed);
  EXPECT_EQ(motor.status(a).reason, "the motor path failed");
  EXPECT_EQ(motor.status(b).state, PlayState::Failed);
  EXPECT_EQ(motor.status(b).reason, "the motor path failed");
  for (int k = 0; k < 3; ++k) EXPECT_EQ(motor.step(kDt).positions, q);
  // A later request starts from there.
  (void)motor.request(play("grab"));
  const Eigen::VectorXd first = motor.step(kDt).positions;
  EXPECT_LT((first - q).lpNorm<Eigen::Infinity>(), 1e-3);
}

TEST(MotorSystem, PoseRequestGoesThereAndHolds) {
  MotorSystem motor(graph(), small_arm());
  PlayRequest r = play("up");
  r.hold = 1.0;
  const std::uint64_t id = motor.request(r);
  (void)motor.step(kDt);
  EXPECT_EQ(motor.position().movement, "up");
  EXPECT_EQ(motor.position().to_pose, "up");
  int ticks = 1;
  int at_pose = 0;
  while (motor.status(id).state == PlayState::Running) {
    const JointTargets& t = motor.step(kDt);
    ++ticks;
    if (t.positions == pose_q("up")) ++at_pose;
    EXPECT_EQ(t.pose, "up");
  }
  EXPECT_EQ(motor.status(id).state, PlayState::Succeeded);
  // 1 rad of shoulder at 0.8 x 2 rad/s, times 1.875 (minimum jerk), then the hold.
  EXPECT_NEAR(ticks * kDt, 1.0 / 1.6 * 1.875 + 1.0, kDt + 1e-9);
  EXPECT_GE(at_pose, 99);
  // A blended pose as a request takes its parameters.
  const std::uint64_t blended = motor.request(play("aim", {{"a", 1.0}}));
  step_until(motor, [&] { return motor.idle(); });
  EXPECT_EQ(motor.status(blended).state, PlayState::Succeeded);
  EXPECT_EQ(motor.current(), pose_q("aim", {{"a", 1.0}}));
}

TEST(MotorSystem, ContactsOnlyWhileAMovementWithATargetPlays) {
  MotorSystem motor(graph(), small_arm());
  EXPECT_THAT(motor.step(kDt).contacts, IsEmpty());
  const std::uint64_t grab = motor.request(play("grab", {}, "cup"));
  const std::uint64_t lift = motor.request(play("lift", {}, "cup"));  // no contacts of its own
  const std::uint64_t untargeted = motor.request(play("grab"));       // contacts, no target
  std::size_t with_contacts = 0;
  while (motor.status(grab).state != PlayState::Succeeded) {
    const JointTargets& t = motor.step(kDt);
    if (motor.status(grab).state == PlayState::Running) {
      ++with_contacts;
      EXPECT_THAT(t.contacts, ElementsAre(ContactAllowance{"left_jaw", "cup"}, ContactAllowance{"right_jaw", "cup"}));
    }
  }
  EXPECT_GT(with_contacts, 500u);
  while (motor.status(untargeted).state != PlayState::Succeeded) {
    const JointTargets& t = motor.step(kDt);
    if (motor.status(lift).state == PlayState::Running || motor.status(untargeted).state == PlayState::Running) {
      EXPECT_THAT(t.contacts, IsEmpty()) << t.movement;
    }
  }
  EXPECT_THAT(motor.step(kDt).contacts, IsEmpty());
}

TEST(MotorSystem, SetCurrentIsWhereTheNextMovementStarts) {
  MotorSystem motor(graph(), small_arm());
  const Eigen::VectorXd measured = arm_q(-0.4, 1.9, 1.0, 0.02);
  motor.set_current(measured);
  EXPECT_EQ(motor.current(), measured);
  EXPECT_EQ(motor.step(kDt).positions, measured);
  EXPECT_EQ(motor.position().to_pose, "");  // not at a pose of the graph
  (void)motor.request(play("lift"));
  EXPECT_LT((motor.step(kDt).positions - measured).lpNorm<Eigen::Infinity>(), 1e-3);
}

TEST(MotorSystem, SetCurrentOfTheWrongSizeThrows) {
  MotorSystem motor(graph(), small_arm());
  try {
    motor.set_current(Eigen::VectorXd::Zero(5));
    FAIL() << "no error";
  } catch (const MotorError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("5 values"), HasSubstr("the robot has 4")));
  }
  EXPECT_THROW(motor.set_current(arm_q(0.0, std::nan(""), 0.0, 0.0)), MotorError);
  EXPECT_EQ(motor.current(), pose_q("home"));  // unchanged
}

// A long run asks for many motions: the Motor System keeps the queued and running ones
// and the last 1024 finished ones, and says so of an older id instead of growing forever.
TEST(MotorSystem, KeepsTheLast1024FinishedRequestsAndForgetsOlderOnesClearly) {
  MotorSystem motor(graph(), small_arm());
  const std::uint64_t grab = motor.request(play("grab"));  // 6 s: runs throughout
  (void)motor.step(kDt);
  ASSERT_EQ(motor.status(grab).state, PlayState::Running);
  const std::uint64_t waiting = motor.request(play("lift"));  // queued behind it throughout
  std::vector<std::uint64_t> rejected;
  for (int i = 0; i < 1024 + 500; ++i) rejected.push_back(motor.reject(play("lift"), "rejected " + std::to_string(i)));
  (void)motor.take_events();

  EXPECT_EQ(motor.status(grab).state, PlayState::Running);
  EXPECT_EQ(motor.status(waiting).state, PlayState::Queued);
  const PlayStatus oldest = motor.status(rejected.front());
  EXPECT_EQ(oldest.state, PlayState::Failed);
  EXPECT_THAT(oldest.reason, AllOf(HasSubstr("motion id " + std::to_string(rejected.front()) + " is forgotten"),
                                   HasSubstr("the last 1024 finished requests")));
  EXPECT_THAT(motor.status(rejected[499]).reason, HasSubstr("is forgotten"));
  EXPECT_EQ(motor.status(rejected[500]).reason, "rejected 500");  // the 1024 newest are kept
  EXPECT_EQ(motor.status(rejected.back()).reason, "rejected 1523");
  EXPECT_THAT(motor.status(rejected.back() + 1).reason, HasSubstr("unknown motion id"));
  EXPECT_THAT(motor.status(0).reason, HasSubstr("unknown motion id 0"));

  // The running and queued ones still play and finish as before.
  for (int i = 0; i < 2000 && !motor.idle(); ++i) (void)motor.step(kDt);
  EXPECT_EQ(motor.status(grab).state, PlayState::Succeeded);
  EXPECT_EQ(motor.status(waiting).state, PlayState::Succeeded);
}

TEST(MotorSystem, RefusesABadSetup) {
  EXPECT_THROW(MotorSystem(nullptr, small_arm()), MotorError);
  EXPECT_THROW(MotorSystem(graph(), nullptr), MotorError);
  MotorOptions fast;
  fast.speed = 1.5;
  EXPECT_THROW(MotorSystem(graph(), small_arm(), fast), MotorError);
  fast.speed = 0.0;
  EXPECT_THROW(MotorSystem(graph(), small_arm(), fast), MotorError);
  MotorOptions forgetful;
  forgetful.keep_finished = 0;
  EXPECT_THROW(MotorSystem(graph(), small_arm(), forgetful), MotorError);
  // A graph read for another robot.
  const auto other = std::make_shared<const robot::RobotModel>(robot::RobotModel::parse(
      "<robot name='one'><link name='a'/><link name='b'/><joint name='j' type='revolute'><parent link='a'/>"
      "<child link='b'/><limit lower='-1' upper='1' velocity='1' effort='1'/></joint></robot>",
      "one.urdf", "."));
  try {
    MotorSystem motor(graph(), other);
    FAIL() << "no error";
  } catch (const MotorError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("4 degrees of freedom"), HasSubstr("one has 1")));
  }
}

TEST(MotorSystem, StateNames) {
  EXPECT_STREQ(to_string(PlayState::Queued), "queued");
  EXPECT_STREQ(to_string(PlayState::Running), "running");
  EXPECT_STREQ(to_string(PlayState::Succeeded), "succeeded");
  EXPECT_STREQ(to_string(PlayState::Failed), "failed");
  EXPECT_STREQ(to_string(Interpolation::MinimumJerk), "minimum_jerk");
  EXPECT_STREQ(to_string(Interpolation::Smooth), "smooth");
  EXPECT_STREQ(to_string(Interpolation::Linear), "linear");
  for (const auto i : {Interpolation::MinimumJerk, Interpolation::Smooth, Interpolation::Linear}) {
    EXPECT_EQ(interpolate(i, 0.0), 0.0);
    EXPECT_EQ(interpolate(i, 1.0), 1.0);
    EXPECT_NEAR(interpolate(i, 0.5), 0.5, 1e-12);
    // The peak speed factor is the largest slope.
    double peak = 0.0;
    for (int k = 0; k < 1000; ++k)
      peak = std::max(peak, (interpolate(i, (k + 1) / 1000.0) - interpolate(i, k / 1000.0)) * 1000.0);
    EXPECT_LE(peak, peak_speed_factor(i) + 1e-12);
    EXPECT_GT(peak, peak_speed_factor(i) - 1e-3);
  }
}

}  // namespace
}  // namespace selfsim::motor_system
