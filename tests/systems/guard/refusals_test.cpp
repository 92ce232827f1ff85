// What the guard cannot prove safe it refuses: a distance query Bullet gives no answer for,
// a motion check that runs out of samples, and a step whose peak speed under the
// actuator's time law would break the joint's velocity limit.
#include <gtest/gtest.h>

#include "guard_test_util.hpp"
#include "selfsim/guard/collision_guard.hpp"
#include "selfsim/motor_system/segment_upsampler.hpp"

using namespace selfsim;
using namespace selfsim::guard;
using guard_test::leo;

namespace {

const robot::RobotModel& oracle() {
  static const robot::RobotModel model = robot::RobotModel::load(guard_test::data("oracle.urdf"));
  return model;
}

Eigen::VectorXd oracle_pose(double slide, double swing = 0.0, double lift = 0.0) {
  return oracle().configuration({{"slide", slide}, {"swing", swing}, {"lift", lift}});
}

// A collapsed hull: a 0.1 m square plate 1 mm thick (it passes the hull's volume check),
// placed half inside oracle.urdf's wall (a 0.2 m box at the origin) at an angle where
// Bullet's GJK reports the shapes overlapping and EPA's own GJK run finds them apart, so
// neither gives a distance. Found by a search over plate poses; the pose is exact (every
// digit is needed).
WorldObject crafted_plate(double margin) {
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i) {
    corners.emplace_back((i & 1) ? 0.05 : -0.05, (i & 2) ? 0.05 : -0.05, (i & 4) ? 0.0005 : -0.0005);
  }
  Eigen::Matrix3d rotation;
  rotation << 0.63650873211390835, 0.72886324667772795, -0.25222014508192298,  //
      -0.078782387162995571, -0.26386669084234349, -0.96133641610874743,       //
      -0.76723527644109568, 0.63176952847245849, -0.11053186634650991;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  pose.translation() = Eigen::Vector3d(-0.060919981615529535, -0.11140499222648026, 0.0013210496718122245);
  return {"plate", ConvexMesh{corners}, pose, margin};
}

// The slider, the arm and the post away from the wall: only the wall meets the plate.
Eigen::VectorXd away() { return oracle_pose(1.0, 0.0, -0.5); }

GuardOptions margin(double m) {
  GuardOptions o;
  o.margin = m;
  return o;
}

Eigen::VectorXd leo_pose(const std::map<std::string, double, std::less<>>& positions) {
  return leo().configuration(positions);
}

}  // namespace

TEST(GuardRefusals, AFailedDistanceQueryIsARefusalNotAContactAtMarginZero) {
  CollisionGuard guard(oracle(), AllowedCollisions{}, margin(0.0));
  guard.add_object(crafted_plate(0.0));
  const Verdict v = guard.check_pose(away());
  ASSERT_FALSE(v.ok()) << "the plate is half inside the wall, and Bullet gives no distance for them";
  EXPECT_EQ(v.kind, VerdictKind::QueryFailed) << v.str();
  EXPECT_EQ(v.body_a, "wall");
  EXPECT_EQ(v.body_b, "plate");
  EXPECT_TRUE(v.with_object);
  EXPECT_EQ(v.str(), "distance query failed between wall and plate (at 100% of the motion)");
  EXPECT_EQ(v.to_json()["reason"], "query_failed");
  EXPECT_EQ(v.to_json()["object"], "plate");
  // The stream refuses it too: a start there, and a command once the plate is moved there.
  EXPECT_EQ(guard.start(away()).kind, VerdictKind::QueryFailed);
  CollisionGuard stream(oracle(), AllowedCollisions{}, margin(0.0));
  WorldObject elsewhere = crafted_plate(0.0);
  elsewhere.pose.translation() = Eigen::Vector3d(0.0, 2.0, 0.0);
  stream.add_object(elsewhere);
  ASSERT_TRUE(stream.start(away()).ok());
  ASSERT_TRUE(stream.submit(away(), 0.01).approved());
  stream.set_object_pose("plate", crafted_plate(0.0).pose);
  const GuardDecision d = stream.submit(away(), 0.01);
  EXPECT_FALSE(d.approved());
  EXPECT_EQ(d.verdict.kind, VerdictKind::QueryFailed) << d.verdict.str();
  EXPECT_NE(d.verdict.str().find("distance query failed between wall and plate"), std::string::npos);
  EXPECT_TRUE(d.command.is_hold());
  // What cannot be measured is not a distance.
  const CollisionGuard::Closest closest = guard.closest_pair(away());
  EXPECT_TRUE(std::isnan(closest.distance));
  EXPECT_EQ(closest.a, "wall");
  EXPECT_EQ(closest.b, "plate");
}

namespace {
// The arm's sphere swings over the raised post, 7 cm above its top at the closest: the
// conservative advancement needs a few dozen samples to certify it.
const Eigen::VectorXd kSwingFrom = oracle_pose(1.0, -2.5, 0.5);
const Eigen::VectorXd kSwingTo = oracle_pose(1.0, -0.6, 0.5);
}  // namespace

TEST(GuardRefusals, AMotionCheckThatRunsOutOfSamplesRefusesTheMotion) {
  CollisionGuard unlimited(oracle(), AllowedCollisions{});
  EXPECT_EQ(unlimited.options().max_motion_samples, 100000u);
  ASSERT_TRUE(unlimited.check_motion(kSwingFrom, kSwingTo).ok());
  const std::uint64_t needed = unlimited.stats().motion_samples;
  ASSERT_GT(needed, 4u) << "the swing should need several samples";

  GuardOptions capped;
  capped.max_motion_samples = 3;
  CollisionGuard guard(oracle(), AllowedCollisions{}, capped);
  const Verdict v = guard.check_motion(kSwingFrom, kSwingTo);
  ASSERT_FALSE(v.ok()) << "the part of the motion the check did not reach was approved";
  EXPECT_EQ(v.kind, VerdictKind::MotionUnconverged);
  EXPECT_EQ(v.body_a, "arm");
  EXPECT_EQ(v.body_b, "post");
  EXPECT_FALSE(v.with_object);
  EXPECT_EQ(v.value, 3.0);
  EXPECT_GT(v.fraction, 0.0);
  EXPECT_LT(v.fraction, 1.0);
  EXPECT_EQ(v.str().rfind("motion check did not converge between arm and post (3 samples, up to ", 0), 0u) << v.str();
  EXPECT_EQ(v.to_json()["reason"], "motion_unconverged");

  // Through the stream (2 s: within the swing's velocity limit at the actuator's peak).
  ASSERT_TRUE(guard.start(kSwingFrom).ok());
  const GuardDecision d = guard.submit(kSwingTo, 2.0);
  EXPECT_FALSE(d.approved());
  EXPECT_EQ(d.verdict.kind, VerdictKind::MotionUnconverged);
  EXPECT_TRUE(d.command.is_hold());
  EXPECT_EQ(guard.last_safe(), kSwingFrom);
}

TEST(GuardRefusals, VelocityIsBoundedAtTheActuatorsPeakNotTheMean) {
  // right_elbow: 2.5 rad/s. A guard for an upsampling driver takes its time-law peak (1.5),
  // and its commands say so.
  GuardOptions upsampled;
  upsampled.velocity_peak_factor = kTimeLawPeakFactor;
  CollisionGuard guard(leo(), guard_test::leo_allowed(), upsampled);
  EXPECT_EQ(kTimeLawPeakFactor, 1.5);
  EXPECT_EQ(CollisionGuard(leo(), guard_test::leo_allowed()).options().velocity_peak_factor, 1.0)
      << "the default is a driver at constant speed within a tick (actuator.virtual_robot)";
  const double limit = 2.5, dt = 0.01;
  ASSERT_TRUE(guard.start(leo().neutral_configuration()).ok());
  // 0.8 of the limit on average: 1.2 of it at the peak.
  const GuardDecision fast = guard.submit(leo_pose({{"right_elbow", 0.8 * limit * dt}}), dt);
  EXPECT_FALSE(fast.approved()) << "a mean speed of 0.8x peaks at 1.2x the limit";
  EXPECT_EQ(fast.verdict.str(), "velocity right_elbow");
  EXPECT_NEAR(fast.verdict.value, 1.2 * limit, 1e-9);  // the peak speed
  EXPECT_DOUBLE_EQ(fast.verdict.bound, limit);
  // 0.6 of it: 0.9 at the peak.
  const GuardDecision ok = guard.submit(leo_pose({{"right_elbow", 0.6 * limit * dt}}), dt);
  ASSERT_TRUE(ok.approved()) << ok.verdict.str();
  EXPECT_EQ(ok.command.peak_factor(), kTimeLawPeakFactor);

  // What the driver makes of the approved command: the upsampler plays it from rest to
  // rest, its fastest sample within the limit.
  const Eigen::Index elbow = static_cast<Eigen::Index>(leo().dof_index("right_elbow"));
  motor_system::UpsamplerOptions options;
  options.upsample = 100;
  motor_system::SegmentUpsampler upsampler(leo().neutral_configuration(), options);
  ASSERT_EQ(upsampler.push(ok.command, 0.0, dt), motor_system::PushResult::Queued);
  double last_q = 0.0, last_t = -1.0, fastest = 0.0;
  for (double t = 0.0; t < 1.0; t += dt / options.upsample / 4) {
    while (auto point = upsampler.next(t)) {
      if (last_t >= 0.0 && point->time > last_t) {
        fastest = std::max(fastest, std::abs(point->positions[elbow] - last_q) / (point->time - last_t));
      }
      last_q = point->positions[elbow];
      last_t = point->time;
    }
  }
  EXPECT_GT(fastest, 0.85 * limit) << "the time law should peak near 1.5x the mean";
  EXPECT_LE(fastest, limit * (1 + 1e-6));
  // The peak factor is the time law's: rest to rest, its slope peaks at exactly 1.5.
  double slope = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const double a = k / 1000.0, b = (k + 1) / 1000.0;
    slope = std::max(slope, (motor_system::SegmentUpsampler::time_law(b, 0.0, 0.0) -
                             motor_system::SegmentUpsampler::time_law(a, 0.0, 0.0)) /
                                (b - a));
  }
  EXPECT_LE(slope, kTimeLawPeakFactor);
  EXPECT_NEAR(slope, kTimeLawPeakFactor, 1e-5);

  // A driver that plays at constant speed can say so; a factor below 1 is an error.
  GuardOptions constant;
  constant.velocity_peak_factor = 1.0;
  CollisionGuard mean_only(leo(), guard_test::leo_allowed(), constant);
  ASSERT_TRUE(mean_only.start(leo().neutral_configuration()).ok());
  const GuardDecision constant_speed = mean_only.submit(leo_pose({{"right_elbow", 0.8 * limit * dt}}), dt);
  EXPECT_TRUE(constant_speed.approved());
  EXPECT_EQ(constant_speed.command.peak_factor(), 1.0);  // an upsampling driver refuses it
  GuardOptions below;
  below.velocity_peak_factor = 0.9;
  EXPECT_THROW(CollisionGuard(leo(), guard_test::leo_allowed(), below), GuardError);
}
