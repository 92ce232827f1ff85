// The command stream: consecutive close commands cost far less than independent checks,
// and never miss a collision a fresh check finds.
#include <gtest/gtest.h>

#include <random>

#include "guard_test_util.hpp"
#include "selfsim/guard/collision_guard.hpp"

using namespace selfsim;
using namespace selfsim::guard;
using guard_test::leo;

namespace {

// The walkers' step per tick, as a fraction of each joint's velocity limit times dt: 90% of
// what the guard allows (the limit over the actuator's time-law peak factor).
constexpr double kWalk = 0.9 / kTimeLawPeakFactor;

// A smooth random walk within the limits, at most kWalk of each joint's velocity limit
// per tick.
std::vector<Eigen::VectorXd> random_walk(std::size_t ticks, double dt, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto& lo = leo().lower_limits();
  const auto& hi = leo().upper_limits();
  const auto& vel = leo().velocity_limits();
  Eigen::VectorXd q = leo().neutral_configuration();
  Eigen::VectorXd goal = q;
  std::vector<Eigen::VectorXd> out;
  for (std::size_t t = 0; t < ticks; ++t) {
    if (t % 100 == 0) {
      for (Eigen::Index i = 0; i < q.size(); ++i) goal[i] = lo[i] + (hi[i] - lo[i]) * u(rng);
    }
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      const double step = std::clamp(goal[i] - q[i], -kWalk * vel[i] * dt, kWalk * vel[i] * dt);
      q[i] += step;
    }
    out.push_back(q);
  }
  return out;
}

}  // namespace

TEST(GuardStream, NeverMissesWhatAFreshCheckFinds) {
  // A closed-loop walker: each command steps from the guard's last approved pose toward a
  // random goal; after a rejection it picks another goal.
  const double dt = 0.01;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto& lo = leo().lower_limits();
  const auto& hi = leo().upper_limits();
  const auto& vel = leo().velocity_limits();
  CollisionGuard stream(leo(), guard_test::leo_allowed());
  CollisionGuard fresh(leo(), guard_test::leo_allowed());
  ASSERT_TRUE(stream.start(leo().neutral_configuration()).ok());
  Eigen::VectorXd goal = leo().neutral_configuration();
  std::size_t approved = 0, rejected = 0;
  for (int t = 0; t < 2000; ++t) {
    if (t % 150 == 0 || (stream.last_safe() - goal).cwiseAbs().maxCoeff() < 1e-6) {
      for (Eigen::Index i = 0; i < goal.size(); ++i) goal[i] = lo[i] + (hi[i] - lo[i]) * u(rng);
    }
    const Eigen::VectorXd prev = stream.last_safe();
    Eigen::VectorXd target = prev;
    for (Eigen::Index i = 0; i < target.size(); ++i) {
      target[i] += std::clamp(goal[i] - prev[i], -kWalk * vel[i] * dt, kWalk * vel[i] * dt);
    }
    const GuardDecision d = stream.submit(target, dt);
    const Verdict pose = fresh.check_pose(target);
    if (!pose.ok()) {
      EXPECT_FALSE(d.approved()) << "tick " << t
                                 << ": the stream approved a pose a fresh check rejects: " << pose.str();
    }
    if (d.approved()) {
      ++approved;
      EXPECT_GE(fresh.closest_pair(target).distance, stream.options().margin) << "tick " << t;
      EXPECT_TRUE(fresh.check_motion(prev, target).ok()) << "tick " << t;
    } else {
      ++rejected;
      EXPECT_TRUE(d.command.is_hold());
      EXPECT_EQ(d.command.positions(), prev);
      for (Eigen::Index i = 0; i < goal.size(); ++i) goal[i] = lo[i] + (hi[i] - lo[i]) * u(rng);
    }
  }
  EXPECT_GT(approved, 1000u);
  EXPECT_GT(rejected, 0u);
  RecordProperty("approved", static_cast<int>(approved));
  RecordProperty("rejected", static_cast<int>(rejected));
}

TEST(GuardStream, CostsFarLessThanIndependentChecks) {
  const double dt = 0.01;
  auto walk = random_walk(2000, dt, 11);
  CollisionGuard stream(leo(), guard_test::leo_allowed());
  CollisionGuard fresh(leo(), guard_test::leo_allowed());
  ASSERT_TRUE(stream.start(leo().neutral_configuration()).ok());
  stream.reset_stats();
  std::size_t ticks = 0;
  for (const auto& q : walk) {
    const GuardDecision d = stream.submit(q, dt);
    (void)fresh.check_pose(stream.last_safe());
    ++ticks;
    (void)d;
  }
  const double per_tick_stream = static_cast<double>(stream.stats().narrow_phase) / static_cast<double>(ticks);
  const double per_tick_fresh = static_cast<double>(fresh.stats().narrow_phase) / static_cast<double>(ticks);
  EXPECT_LT(per_tick_stream * 2, per_tick_fresh) << per_tick_stream << " vs " << per_tick_fresh;
  RecordProperty("narrow_phase_per_tick_stream", std::to_string(per_tick_stream));
  RecordProperty("narrow_phase_per_tick_fresh", std::to_string(per_tick_fresh));
}

TEST(GuardStream, MovingObstacleIsSeenAtOnce) {
  CollisionGuard guard(leo(), guard_test::leo_allowed());
  guard.add_object({"arm", robot::Cylinder{0.04, 0.4}, Eigen::Isometry3d(Eigen::Translation3d(0.8, 0, 0.3)), 0.05});
  ASSERT_TRUE(guard.start(leo().neutral_configuration()).ok());
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(guard.submit(leo().neutral_configuration(), 0.01).approved());
  // One big jump of the human's arm right up to the torso.
  guard.set_object_pose("arm", Eigen::Isometry3d(Eigen::Translation3d(0.14, 0, 0.3)));
  const GuardDecision d = guard.submit(leo().neutral_configuration(), 0.01);
  EXPECT_EQ(d.verdict.kind, VerdictKind::WorldCollision);
  EXPECT_EQ(d.verdict.body_b, "arm");
}

namespace {

// The stream's decision against a fresh guard with the same world: a pose the fresh check
// rejects is never approved, and an approved command keeps every margin at the target
// and along the motion from the previous one.
void expect_sound(CollisionGuard& fresh, const Eigen::VectorXd& prev, const Eigen::VectorXd& target,
                  const GuardDecision& d, int tick) {
  const Verdict pose = fresh.check_pose(target);
  if (!pose.ok()) {
    EXPECT_FALSE(d.approved()) << "tick " << tick
                               << ": the stream approved a pose a fresh check rejects: " << pose.str();
  }
  if (d.approved()) {
    EXPECT_TRUE(fresh.check_motion(prev, target).ok()) << "tick " << tick;
  } else {
    EXPECT_TRUE(d.command.is_hold());
    EXPECT_EQ(d.command.positions(), prev);
  }
}

Eigen::VectorXd random_goal(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto& lo = leo().lower_limits();
  const auto& hi = leo().upper_limits();
  Eigen::VectorXd goal(lo.size());
  for (Eigen::Index i = 0; i < goal.size(); ++i) goal[i] = lo[i] + (hi[i] - lo[i]) * u(rng);
  return goal;
}

}  // namespace

// Only one joint moves per command (the others keep their exact values): the guard reuses
// the poses of every link above it and clears the pairs whose bodies did not move apart
// relative to each other; none of that may hide a collision.
TEST(GuardStream, OneJointAtATimeNeverMisses) {
  const double dt = 0.01;
  std::mt19937_64 rng(23);
  const auto& vel = leo().velocity_limits();
  CollisionGuard stream(leo(), guard_test::leo_allowed());
  CollisionGuard fresh(leo(), guard_test::leo_allowed());
  ASSERT_TRUE(stream.start(leo().neutral_configuration()).ok());
  Eigen::VectorXd goal = random_goal(rng);
  const Eigen::Index n = goal.size();
  Eigen::Index joint = 0;
  int ticks_on_joint = 0;
  std::size_t approved = 0, rejected = 0;
  for (int t = 0; t < 3000; ++t) {
    const Eigen::VectorXd prev = stream.last_safe();
    if (ticks_on_joint >= 40 || std::abs(goal[joint] - prev[joint]) < 1e-9) {
      joint = (joint + 1 + static_cast<Eigen::Index>(rng() % 7)) % n;
      goal = random_goal(rng);
      ticks_on_joint = 0;
    }
    ++ticks_on_joint;
    Eigen::VectorXd target = prev;
    target[joint] += std::clamp(goal[joint] - prev[joint], -kWalk * vel[joint] * dt, kWalk * vel[joint] * dt);
    const GuardDecision d = stream.submit(target, dt);
    expect_sound(fresh, prev, target, d, t);
    if (d.approved()) {
      ++approved;
    } else {
      ++rejected;
      ticks_on_joint = 40;  // another joint
    }
  }
  EXPECT_GT(approved, 2000u);
  RecordProperty("approved", static_cast<int>(approved));
  RecordProperty("rejected", static_cast<int>(rejected));
}

// Toward poses in collision, halving the step after each rejection: the stream creeps up
// to contact, where the bounds are tightest, and must still refuse the first pose inside
// the margin.
TEST(GuardStream, CreepingUpToContactNeverMisses) {
  const double dt = 0.01;
  std::mt19937_64 rng(5);
  const auto& vel = leo().velocity_limits();
  CollisionGuard stream(leo(), guard_test::leo_allowed());
  CollisionGuard fresh(leo(), guard_test::leo_allowed());
  ASSERT_TRUE(stream.start(leo().neutral_configuration()).ok());
  const double margin = stream.options().margin;
  auto colliding_goal = [&] {
    for (;;) {
      Eigen::VectorXd g = random_goal(rng);
      if (fresh.check_pose(g).kind == VerdictKind::SelfCollision) return g;
    }
  };
  Eigen::VectorXd goal = colliding_goal();
  double fraction = kWalk;
  std::size_t approved = 0, rejected = 0, near_contact = 0;
  for (int t = 0; t < 2000; ++t) {
    const Eigen::VectorXd prev = stream.last_safe();
    Eigen::VectorXd target = prev;
    for (Eigen::Index i = 0; i < target.size(); ++i) {
      target[i] += std::clamp(goal[i] - prev[i], -fraction * vel[i] * dt, fraction * vel[i] * dt);
    }
    const GuardDecision d = stream.submit(target, dt);
    expect_sound(fresh, prev, target, d, t);
    if (d.approved()) {
      ++approved;
      const double closest = fresh.closest_pair(target).distance;
      EXPECT_GE(closest, margin) << "tick " << t;
      if (closest < margin + 0.002) ++near_contact;
      if ((target - goal).cwiseAbs().maxCoeff() < 1e-9) goal = colliding_goal();
    } else {
      ++rejected;
      EXPECT_EQ(d.verdict.kind, VerdictKind::SelfCollision) << d.verdict.str();
      fraction /= 2;
      if (fraction < kWalk / 256) {
        fraction = kWalk;
        // Back off toward the neutral pose for a while, then another colliding goal.
        goal = leo().neutral_configuration();
        for (int k = 0; k < 30; ++k) {
          const Eigen::VectorXd p = stream.last_safe();
          Eigen::VectorXd q = p;
          for (Eigen::Index i = 0; i < q.size(); ++i) {
            q[i] += std::clamp(goal[i] - p[i], -kWalk * vel[i] * dt, kWalk * vel[i] * dt);
          }
          const GuardDecision back = stream.submit(q, dt);
          expect_sound(fresh, p, q, back, t);
        }
        goal = colliding_goal();
      }
    }
  }
  EXPECT_GT(rejected, 20u);
  EXPECT_GT(near_contact, 20u) << "the stream should come within 2 mm of the margin";
  RecordProperty("approved", static_cast<int>(approved));
  RecordProperty("rejected", static_cast<int>(rejected));
  RecordProperty("near_contact", static_cast<int>(near_contact));
}

// A world object moving between commands (small steps, now and then a jump) while the
// robot walks: the guard lowers its cached bounds by the object's displacement.
TEST(GuardStream, ObstacleMovedBetweenCommandsNeverMisses) {
  const double dt = 0.01;
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto& vel = leo().velocity_limits();
  CollisionGuard stream(leo(), guard_test::leo_allowed());
  CollisionGuard fresh(leo(), guard_test::leo_allowed());
  const WorldObject ball{"ball", robot::Sphere{0.06}, Eigen::Isometry3d(Eigen::Translation3d(0.6, 0, 0.3)), 0.02};
  const WorldObject bar{"bar", robot::Box{Eigen::Vector3d(0.05, 0.6, 0.05)},
                        Eigen::Isometry3d(Eigen::Translation3d(0.7, 0, 0.5)), -1.0};
  for (auto* g : {&stream, &fresh}) {
    g->add_object(ball);
    g->add_object(bar);
  }
  ASSERT_TRUE(stream.start(leo().neutral_configuration()).ok());
  Eigen::VectorXd goal = random_goal(rng);
  std::size_t approved = 0, world_rejections = 0;
  for (int t = 0; t < 2000; ++t) {
    // The ball circles through the space in front of the torso; the bar sways and turns.
    const double a = 0.02 * t;
    Eigen::Vector3d c(0.25 + 0.25 * std::cos(a), 0.35 * std::sin(1.3 * a), 0.25 + 0.2 * std::sin(0.7 * a));
    if (t % 97 == 0) c += Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.3;  // a jump
    const Eigen::Isometry3d ball_pose{Eigen::Translation3d(c)};
    Eigen::Isometry3d bar_pose = Eigen::Translation3d(0.45 + 0.2 * std::sin(0.5 * a), 0, 0.45) *
                                 Eigen::AngleAxisd(0.8 * a, Eigen::Vector3d::UnitZ());
    for (auto* g : {&stream, &fresh}) {
      g->set_object_pose("ball", ball_pose);
      g->set_object_pose("bar", bar_pose);
    }
    if (t % 150 == 0 || (stream.last_safe() - goal).cwiseAbs().maxCoeff() < 1e-6) goal = random_goal(rng);
    const Eigen::VectorXd prev = stream.last_safe();
    Eigen::VectorXd target = prev;
    for (Eigen::Index i = 0; i < target.size(); ++i) {
      target[i] += std::clamp(goal[i] - prev[i], -kWalk * vel[i] * dt, kWalk * vel[i] * dt);
    }
    const GuardDecision d = stream.submit(target, dt);
    expect_sound(fresh, prev, target, d, t);
    if (d.approved()) {
      ++approved;
    } else {
      if (d.verdict.kind == VerdictKind::WorldCollision) ++world_rejections;
      goal = random_goal(rng);
    }
  }
  EXPECT_GT(approved, 500u);
  EXPECT_GT(world_rejections, 10u);
  RecordProperty("approved", static_cast<int>(approved));
  RecordProperty("world_rejections", static_cast<int>(world_rejections));
}
