// SegmentUpsampler: every upsampled point lies on a segment the guard checked, moving
// forward along it; vertices are exact; straight runs keep their speed across junctions,
// reversals and holds stop; late commands stop at rest; jumps no guard checked are refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <random>

#include "../../support/tiny_guarded_robot.hpp"
#include "selfsim/guard/allowed_collisions.hpp"
#include "selfsim/guard/collision_guard.hpp"
#include "selfsim/motor_system/segment_upsampler.hpp"
#include "selfsim/robot/robot_model.hpp"

using namespace selfsim;
using motor_system::PushResult;
using motor_system::SegmentUpsampler;
using motor_system::UpsampledPoint;
using motor_system::UpsamplerOptions;
using test_support::distance_to_segment;
using Stream = test_support::TinyGuard;

namespace {

// Plays commands arriving at given times, calling next() every `step` seconds until `end`.
std::vector<UpsampledPoint> play(SegmentUpsampler& u, const std::vector<guard::GuardedCommand>& commands,
                                 const std::vector<double>& arrivals, double step, double end, double tick = 0.01) {
  std::vector<UpsampledPoint> points;
  std::size_t k = 0;
  const auto steps = static_cast<long>(std::ceil(end / step));
  for (long i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) * step;
    while (k < commands.size() && arrivals[k] <= t) {
      EXPECT_EQ(u.push(commands[k], arrivals[k], tick), PushResult::Queued) << "command " << k;
      ++k;
    }
    while (auto p = u.next(t)) points.push_back(std::move(*p));
  }
  return points;
}

std::vector<double> on_time(std::size_t n, double dt = 0.01) {
  std::vector<double> a;
  for (std::size_t k = 0; k < n; ++k) a.push_back(static_cast<double>(k) * dt);
  return a;
}

// Step lengths between consecutive points of one segment and across into the next.
std::vector<double> steps_of(const std::vector<UpsampledPoint>& points, const Eigen::VectorXd& start) {
  std::vector<double> out;
  Eigen::VectorXd last = start;
  for (const auto& p : points) {
    out.push_back((p.positions - last).norm());
    last = p.positions;
  }
  return out;
}

}  // namespace

TEST(SegmentUpsampler, TimeLawStaysInsideZeroOneAndIsMonotone) {
  for (double m0 : {0.0, 0.3, 1.0, 2.0, 3.0, 5.0, 50.0}) {
    for (double m1 : {0.0, 0.5, 1.0, 2.9, 4.0, 50.0}) {
      EXPECT_EQ(SegmentUpsampler::time_law(0.0, m0, m1), 0.0);
      EXPECT_EQ(SegmentUpsampler::time_law(1.0, m0, m1), 1.0);
      double last = 0.0;
      for (int i = 1; i <= 1000; ++i) {
        const double s = SegmentUpsampler::time_law(i / 1000.0, m0, m1);
        EXPECT_GE(s, last - 1e-15) << m0 << " " << m1 << " at " << i;
        EXPECT_LE(s, 1.0);
        last = s;
      }
    }
  }
  EXPECT_DOUBLE_EQ(SegmentUpsampler::time_law(0.3, 1.0, 1.0), 0.3);  // unit slopes: constant speed
}

TEST(SegmentUpsampler, JunctionSpeedKeepsStraightRunsAndStopsReversals) {
  const Eigen::Vector3d d(0.01, 0.02, 0.0);
  EXPECT_DOUBLE_EQ(SegmentUpsampler::junction_speed(d, 0.01, d, 0.01), d.norm() / 0.01);
  EXPECT_DOUBLE_EQ(SegmentUpsampler::junction_speed(d, 0.01, 2 * d, 0.01), d.norm() / 0.01);  // the slower one
  EXPECT_EQ(SegmentUpsampler::junction_speed(d, 0.01, -d, 0.01), 0.0);
  EXPECT_EQ(SegmentUpsampler::junction_speed(d, 0.01, Eigen::Vector3d(-0.02, 0.01, 0.0), 0.01), 0.0);  // 90 degrees
  EXPECT_EQ(SegmentUpsampler::junction_speed(d, 0.01, Eigen::Vector3d::Zero(), 0.01), 0.0);            // a hold
}

TEST(SegmentUpsampler, RandomWalkNeverLeavesTheCheckedSegments) {
  const Eigen::Vector3d q0(0.1, -0.2, 0.05);
  Stream stream(q0);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<guard::GuardedCommand> commands;
  std::vector<double> arrivals;
  Eigen::Vector3d q = q0;
  Eigen::Vector3d direction(0.05, 0.02, 0.01);
  std::size_t holds = 0;
  for (int k = 0; k < 300; ++k) {
    if (k % 17 == 0) direction = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.06;  // turns
    if (k % 41 == 0) direction = -direction;                                      // reversals
    Eigen::Vector3d target = q + direction;
    if (k % 53 == 0) target = q + Eigen::Vector3d(1.0, 0, 0);  // too fast: the guard holds instead
    if (k % 29 == 0) target = q;                               // a pause
    if ((target.array().abs() > 0.9).any()) {
      direction = -direction;
      target = q + direction;
    }
    guard::GuardedCommand c = stream.submit(target);
    if (c.is_hold()) ++holds;
    q = c.positions();
    commands.push_back(c);
    // Arrivals jitter by up to 2 ms around the tick; every 37 ticks the sender overruns by
    // 8 ms and goes on from there (as the real-clock scheduler does).
    arrivals.push_back(k * 0.01 + 0.002 * std::abs(u(rng)) + 0.008 * (k / 37));
  }
  ASSERT_GT(holds, 0u);

  UpsamplerOptions options;
  options.upsample = 4;
  SegmentUpsampler upsampler(q0, options);
  const std::vector<UpsampledPoint> points = play(upsampler, commands, arrivals, 0.0007, 3.5);
  ASSERT_TRUE(upsampler.idle());
  std::map<std::uint64_t, const guard::GuardedCommand*> by_sequence;
  for (const auto& c : commands) by_sequence[c.sequence()] = &c;

  std::uint64_t last_sequence = 0;
  double last_s = 0.0;
  std::vector<std::uint64_t> ends;
  for (const auto& p : points) {
    ASSERT_TRUE(by_sequence.count(p.guard_sequence)) << p.guard_sequence;
    const guard::GuardedCommand& c = *by_sequence[p.guard_sequence];
    EXPECT_GE(p.s, 0.0);
    EXPECT_LE(p.s, 1.0);
    EXPECT_LT(distance_to_segment(p.positions, c.previous(), c.positions()), 1e-12);
    EXPECT_LT((p.positions - ((1 - p.s) * c.previous() + p.s * c.positions())).norm(), 1e-12);
    EXPECT_GE(p.guard_sequence, last_sequence);
    if (p.guard_sequence == last_sequence) {
      EXPECT_GE(p.s, last_s);  // forward along it
    }
    if (p.segment_end) {
      EXPECT_TRUE(p.positions == c.positions()) << "vertex " << p.guard_sequence << " not exact";
      ends.push_back(p.guard_sequence);
    }
    last_sequence = p.guard_sequence;
    last_s = p.s;
  }
  // Every command's endpoint was sent exactly once, in order.
  ASSERT_EQ(ends.size(), commands.size());
  for (std::size_t k = 0; k < commands.size(); ++k) EXPECT_EQ(ends[k], commands[k].sequence());
  EXPECT_EQ(upsampler.counters().samples, points.size());
  EXPECT_GT(upsampler.counters().late, 0u);  // after the overruns
}

TEST(SegmentUpsampler, PeakSpeedIsAtMostOneAndAHalfTimesTheCheckedMean) {
  Stream stream(Eigen::Vector3d::Zero());
  std::vector<guard::GuardedCommand> commands;
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (int k = 0; k < 60; ++k) {
    q += Eigen::Vector3d(u(rng), u(rng), u(rng));
    commands.push_back(stream.submit(q));
  }
  UpsamplerOptions options;
  options.upsample = 50;
  SegmentUpsampler upsampler(Eigen::Vector3d::Zero(), options);
  const auto points = play(upsampler, commands, on_time(commands.size()), 0.0001, 1.0);
  const std::vector<double> steps = steps_of(points, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const guard::GuardedCommand* c = nullptr;
    for (const auto& x : commands) {
      if (x.sequence() == points[i].guard_sequence) c = &x;
    }
    ASSERT_NE(c, nullptr);
    const double mean_step = (c->positions() - c->previous()).norm() / options.upsample;
    EXPECT_LE(steps[i], 1.5 * mean_step + 1e-12) << "point " << i;
  }
}

TEST(SegmentUpsampler, StraightRunsKeepTheirSpeedAcrossJunctions) {
  Stream stream(Eigen::Vector3d::Zero());
  const Eigen::Vector3d d(0.03, -0.01, 0.02);
  std::vector<guard::GuardedCommand> commands;
  for (int k = 1; k <= 10; ++k) commands.push_back(stream.submit(k * d));
  SegmentUpsampler upsampler(Eigen::Vector3d::Zero());  // 4x
  const auto points = play(upsampler, commands, on_time(commands.size()), 0.0005, 0.2);
  ASSERT_EQ(points.size(), 40u);
  const std::vector<double> steps = steps_of(points, Eigen::Vector3d::Zero());
  // The first segment starts from rest and the last ends at rest; between them the speed
  // is constant, junctions included.
  for (std::size_t i = 4; i < 36; ++i) EXPECT_NEAR(steps[i], d.norm() / 4, 1e-12) << "step " << i;
  EXPECT_LT(steps[39], steps[36]);
  EXPECT_TRUE(points.back().positions == commands.back().positions());

  // An accelerating straight run: the speed is continuous at each junction (first step of
  // the next segment vs the last of this one, at a fine sampling).
  Stream accelerating(Eigen::Vector3d::Zero());
  std::vector<guard::GuardedCommand> faster;
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  for (int k = 1; k <= 8; ++k) {
    q += d * (0.5 + 0.1 * k);
    faster.push_back(accelerating.submit(q));
  }
  UpsamplerOptions options;
  options.upsample = 100;
  SegmentUpsampler fine(Eigen::Vector3d::Zero(), options);
  const auto fine_points = play(fine, faster, on_time(faster.size()), 0.00005, 0.2);
  const std::vector<double> fine_steps = steps_of(fine_points, Eigen::Vector3d::Zero());
  for (std::size_t k = 1; k + 1 < faster.size(); ++k) {
    const std::size_t last_of_k = (k + 1) * 100 - 1;
    EXPECT_NEAR(fine_steps[last_of_k + 1] / fine_steps[last_of_k], 1.0, 0.03) << "junction " << k;
  }
}

TEST(SegmentUpsampler, ReversalsAndHoldsStopAtTheVertex) {
  Stream stream(Eigen::Vector3d::Zero());
  const Eigen::Vector3d d(0.02, 0.01, 0.0);
  std::vector<guard::GuardedCommand> commands;
  for (int k = 1; k <= 4; ++k) commands.push_back(stream.submit(k * d));
  for (int k = 3; k >= 0; --k) commands.push_back(stream.submit(k * d));  // back the way it came
  commands.push_back(stream.submit(Eigen::Vector3d(2.0, 0, 0)));          // refused: a hold
  ASSERT_TRUE(commands.back().is_hold());
  commands.push_back(stream.submit(d));
  UpsamplerOptions options;
  options.upsample = 100;
  SegmentUpsampler upsampler(Eigen::Vector3d::Zero(), options);
  const auto points = play(upsampler, commands, on_time(commands.size()), 0.00005, 0.2);
  ASSERT_EQ(points.size(), commands.size() * 100);
  const std::vector<double> steps = steps_of(points, Eigen::Vector3d::Zero());
  const double mean = d.norm() / 100;
  // The reversal at the end of segment 3 (index 399 | 400): speed goes to zero on both sides.
  EXPECT_LT(steps[399], 0.05 * mean);
  EXPECT_LT(steps[400], 0.05 * mean);
  EXPECT_GT(steps[350], 0.5 * mean);
  // The hold (segment 8) does not move at all; the motion stops before and starts after it.
  for (std::size_t i = 800; i < 900; ++i) EXPECT_EQ(steps[i], 0.0) << i;
  EXPECT_LT(steps[799], 0.05 * mean);
  EXPECT_LT(steps[900], 0.05 * mean);
  EXPECT_TRUE(points[850].hold);
}

TEST(SegmentUpsampler, PlaysOneTickLateAndStopsAtRestWhenTheNextCommandIsLate) {
  Stream stream(Eigen::Vector3d::Zero());
  const Eigen::Vector3d d(0.02, 0.0, 0.0);
  const guard::GuardedCommand c1 = stream.submit(d);
  const guard::GuardedCommand c2 = stream.submit(2 * d);
  const guard::GuardedCommand c3 = stream.submit(3 * d);
  SegmentUpsampler u(Eigen::Vector3d::Zero());  // 4x, slack 0.25
  ASSERT_EQ(u.push(c1, 0.0, 0.01), PushResult::Queued);
  EXPECT_DOUBLE_EQ(u.next_due(), 0.0125);  // one tick plus slack after it arrived
  ASSERT_EQ(u.push(c2, 0.01, 0.01), PushResult::Queued);
  EXPECT_FALSE(u.next(0.0149).has_value());
  const auto first = u.next(0.01501);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->guard_sequence, c1.sequence());
  EXPECT_DOUBLE_EQ(first->time, 0.015);
  // Segment 2 starts at 0.0225 without c3 in hand, so it ends at rest at 0.0325 and holds.
  std::vector<UpsampledPoint> points;
  for (double t = 0.016; t < 0.040; t += 0.0005) {
    while (auto p = u.next(t)) points.push_back(*p);
  }
  ASSERT_FALSE(points.empty());
  EXPECT_TRUE(points.back().positions == c2.positions());
  EXPECT_TRUE(u.idle());
  EXPECT_EQ(u.counters().late, 0u);
  ASSERT_EQ(u.push(c3, 0.040, 0.01), PushResult::Queued);
  EXPECT_EQ(u.counters().late, 1u);                // c2 had started without it
  EXPECT_DOUBLE_EQ(u.next_due(), 0.040 + 0.0125);  // the lead is re-established
  const auto resumed = u.next(0.0560);
  ASSERT_TRUE(resumed.has_value());
  EXPECT_EQ(resumed->guard_sequence, c3.sequence());
  // It starts from rest: its first step is shorter than the mean.
  EXPECT_LT((resumed->positions - c2.positions()).norm(), d.norm() / 4);
}

TEST(SegmentUpsampler, LateCallsSkipPointsButNeverAVertex) {
  Stream stream(Eigen::Vector3d::Zero());
  std::vector<guard::GuardedCommand> commands;
  for (int k = 1; k <= 6; ++k) commands.push_back(stream.submit(Eigen::Vector3d(0.02 * k, 0.0, 0.01 * k)));
  SegmentUpsampler u(Eigen::Vector3d::Zero());
  // Called only every 7 ms: several points are due at once.
  const auto points = play(u, commands, on_time(commands.size()), 0.007, 0.2);
  std::size_t ends = 0;
  for (const auto& p : points) ends += p.segment_end ? 1 : 0;
  EXPECT_EQ(ends, commands.size());
  EXPECT_GT(u.counters().skipped_samples, 0u);
  EXPECT_EQ(u.counters().samples + u.counters().skipped_samples, commands.size() * 4);
}

TEST(SegmentUpsampler, RefusesJumpsNoGuardChecked) {
  Stream stream(Eigen::Vector3d::Zero());
  Stream elsewhere(Eigen::Vector3d(0.5, 0.0, 0.0));
  SegmentUpsampler u(Eigen::Vector3d::Zero());
  const guard::GuardedCommand c1 = stream.submit(Eigen::Vector3d(0.02, 0, 0));
  ASSERT_EQ(u.push(c1, 0.0, 0.01), PushResult::Queued);
  EXPECT_EQ(u.push(c1, 0.001, 0.01), PushResult::Repeated);
  EXPECT_EQ(u.push(elsewhere.submit(Eigen::Vector3d(0.52, 0, 0)), 0.002, 0.01), PushResult::Discontinuous);
  const guard::GuardedCommand c2 = stream.submit(Eigen::Vector3d(0.04, 0, 0));
  const guard::GuardedCommand c3 = stream.submit(Eigen::Vector3d(0.06, 0, 0));
  // c2 lost: c3 starts where the motion does not end.
  EXPECT_EQ(u.push(c3, 0.02, 0.01), PushResult::Discontinuous);
  EXPECT_EQ(u.push(c2, 0.02, 0.01), PushResult::Queued);
  EXPECT_EQ(u.push(c3, 0.02, 0.01), PushResult::Queued);
  EXPECT_EQ(u.counters().discontinuous, 2u);
  EXPECT_EQ(u.counters().repeated, 1u);
  EXPECT_EQ(u.queued(), 3u);

  const robot::RobotModel one = robot::RobotModel::parse(
      R"(<robot name="one"><link name="base"/><link name="a"/>
         <joint name="j" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
         <limit lower="-1" upper="1" velocity="10" effort="1"/></joint></robot>)",
      "one.urdf", {});
  guard::CollisionGuard one_guard(one, guard::adjacent_pairs(one));
  ASSERT_TRUE(one_guard.start(Eigen::VectorXd::Zero(1)).ok());
  EXPECT_EQ(u.push(one_guard.submit(Eigen::VectorXd::Constant(1, 0.01), 0.01).command, 0.03, 0.01),
            PushResult::WrongSize);
}

TEST(SegmentUpsampler, HoldFreezesWhereItIsAndAcceptsOnlyAStreamFromThere) {
  Stream stream(Eigen::Vector3d::Zero());
  const Eigen::Vector3d d(0.04, 0.0, 0.0);
  SegmentUpsampler u(Eigen::Vector3d::Zero());
  std::vector<guard::GuardedCommand> commands;
  for (int k = 1; k <= 3; ++k) commands.push_back(stream.submit(k * d));
  for (std::size_t k = 0; k < commands.size(); ++k) {
    ASSERT_EQ(u.push(commands[k], 0.01 * static_cast<double>(k), 0.01), PushResult::Queued);
  }
  std::optional<UpsampledPoint> last;
  for (double t = 0.0; t < 0.019; t += 0.0005) {
    while (auto p = u.next(t)) last = p;
  }
  ASSERT_TRUE(last.has_value());
  ASSERT_FALSE(last->segment_end);  // mid-segment
  u.hold();
  EXPECT_TRUE(u.idle());
  EXPECT_FALSE(u.next(1.0).has_value());
  EXPECT_TRUE(u.last_point() == last->positions);
  // The old stream goes on from a vertex the driver never reached: refused.
  EXPECT_EQ(u.push(stream.submit(4 * d), 1.0, 0.01), PushResult::Discontinuous);
  // A new guard stream started from the held pose (the measured one) is accepted.
  Stream restarted(last->positions);
  EXPECT_EQ(u.push(restarted.submit(last->positions + Eigen::Vector3d(0, 0.01, 0)), 1.0, 0.01), PushResult::Queued);
}

TEST(SegmentUpsampler, RefusesBadOptions) {
  UpsamplerOptions zero;
  zero.upsample = 0;
  EXPECT_THROW(SegmentUpsampler(Eigen::Vector3d::Zero(), zero), Error);
  UpsamplerOptions negative;
  negative.slack = -1;
  EXPECT_THROW(SegmentUpsampler(Eigen::Vector3d::Zero(), negative), Error);
}
