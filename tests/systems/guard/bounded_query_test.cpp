// The guard's yes / no checks stop at a proof that a pair clears the margin (a separating
// direction) and measure only the rest with Bullet's GJK / EPA; closest_pair measures
// every pair. Their answers must be the same on every pose, at every margin, in every
// order the proofs are warm-started in, between links and with world objects (a box, a
// sphere and a convex mesh large enough to be climbed, all within Leo's reach).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "guard_test_util.hpp"
#include "selfsim/guard/collision_guard.hpp"

using namespace selfsim;
using namespace selfsim::guard;

namespace {

Eigen::VectorXd random_pose(const robot::RobotModel& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd q(static_cast<Eigen::Index>(m.dof()));
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double lo = std::isfinite(m.lower_limits()[i]) ? m.lower_limits()[i] : -3.14;
    const double hi = std::isfinite(m.upper_limits()[i]) ? m.upper_limits()[i] : 3.14;
    q[i] = lo + (hi - lo) * u(rng);
  }
  return q;
}

void add_objects(CollisionGuard& guard, double margin) {
  const auto& leo = guard_test::leo();
  const Eigen::VectorXd rest = leo.neutral_configuration();
  const Eigen::Vector3d right = leo.link_pose(rest, "right_hand").translation();
  const Eigen::Vector3d left = leo.link_pose(rest, "left_hand").translation();
  guard.add_object({"table", robot::Box{Eigen::Vector3d(0.6, 1.0, 0.02)},
                    Eigen::Isometry3d(Eigen::Translation3d(0.6, 0.0, right.z() - 0.1)), margin});
  guard.add_object({"ball", robot::Sphere{0.05},
                    Eigen::Isometry3d(Eigen::Translation3d(right + Eigen::Vector3d(0.2, 0.0, 0.1))), margin});
  ConvexMesh rock;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  for (int i = 0; i < 80; ++i) rock.points.push_back(0.06 * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized());
  guard.add_object(
      {"rock", rock, Eigen::Isometry3d(Eigen::Translation3d(left + Eigen::Vector3d(0.2, 0.0, 0.1))), margin});
}

}  // namespace

TEST(GuardBoundedQuery, PoseVerdictsAgreeWithExactDistancesAtEveryMargin) {
  const auto& leo = guard_test::leo();
  for (double m : {0.0, 0.005, 0.03}) {
    GuardOptions options;
    options.margin = m;
    CollisionGuard guard(leo, guard_test::leo_allowed(), options);
    add_objects(guard, m);
    std::mt19937_64 rng(17);
    std::size_t refused = 0, by_objects = 0;
    for (int i = 0; i < 3000; ++i) {
      const Eigen::VectorXd q = random_pose(leo, rng);
      const Verdict v = guard.check_pose(q);
      const double closest = guard.closest_pair(q).distance;
      ASSERT_FALSE(std::isnan(closest)) << "pose " << i;
      EXPECT_EQ(v.ok(), closest >= m) << "pose " << i << " at margin " << m << ": closest " << closest << ", "
                                      << v.str();
      if (!v.ok()) {
        ++refused;
        by_objects += v.kind == VerdictKind::WorldCollision ? 1 : 0;
        // A refusal reports Bullet's distance of the pair it names, never a bound.
        EXPECT_LT(v.distance, m) << "pose " << i;
        EXPECT_GE(v.distance, closest - 1e-12) << "pose " << i;
      }
    }
    EXPECT_GT(refused, 100u) << "margin " << m << ": the poses should include contacts";
    EXPECT_LT(refused, 2900u) << "margin " << m << ": and free poses";
    EXPECT_GT(by_objects, 10u) << "margin " << m << ": and contacts with the objects";
  }
}
