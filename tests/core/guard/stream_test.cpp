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

// A smooth random walk within the limits, at most `speed` (fraction of each joint's
// velocity limit) per tick.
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
      const double step = std::clamp(goal[i] - q[i], -0.9 * vel[i] * dt, 0.9 * vel[i] * dt);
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
      target[i] += std::clamp(goal[i] - prev[i], -0.9 * vel[i] * dt, 0.9 * vel[i] * dt);
    }
    const GuardDecision d = stream.submit(target, dt);
    const Verdict pose = fresh.check_pose(target);
    if (!pose.ok()) {
      EXPECT_FALSE(d.approved()) << "tick " << t << ": the stream approved a pose a fresh check rejects: " << pose.str();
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
