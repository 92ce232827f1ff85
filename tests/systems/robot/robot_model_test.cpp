// RobotModel on data/chain.urdf: structure, joint vector, limits, mimic joints and
// forward kinematics against poses worked out by hand.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <numbers>

#include "selfsim/robot/robot_model.hpp"

// Counts heap allocations in this test program while `counting` is set, to show that
// repeated forward kinematics allocates nothing.
namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"  // malloc/free pairs, on purpose
void* operator new(std::size_t size) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace selfsim::robot {
namespace {

constexpr double kPi = std::numbers::pi;
const std::filesystem::path kData = std::filesystem::path(SELFSIM_SOURCE_DIR) / "tests/systems/robot/data";

RobotModel chain() { return RobotModel::load(kData / "chain.urdf"); }

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tol = 1e-9) {
  EXPECT_TRUE(actual.isApprox(expected, tol) || (actual - expected).norm() < tol)
      << "actual " << actual.transpose() << ", expected " << expected.transpose();
}

TEST(RobotModel, ReadsTheTree) {
  const RobotModel model = chain();
  EXPECT_EQ(model.name(), "chain");
  ASSERT_EQ(model.links().size(), 8u);
  ASSERT_EQ(model.joints().size(), 7u);
  EXPECT_EQ(model.links()[model.root_link()].name, "base");
  // Declaration order is kept.
  EXPECT_EQ(model.links()[0].name, "base");
  EXPECT_EQ(model.joints()[0].name, "yaw");
  EXPECT_EQ(model.joints()[5].name, "follower");

  const Link& c = model.link("c");
  ASSERT_TRUE(c.parent_joint.has_value());
  EXPECT_EQ(model.joints()[*c.parent_joint].name, "slide");
  EXPECT_FALSE(model.link("base").parent_joint.has_value());
  EXPECT_EQ(model.link("base").child_joints.size(), 3u);
  EXPECT_GT(c.where.line, 0);
  EXPECT_EQ(model.joint("slide").where.line, 27);

  // Every link appears once in tree order, after its parent.
  const auto order = model.links_in_tree_order();
  ASSERT_EQ(order.size(), model.links().size());
  std::vector<int> position(model.links().size(), -1);
  for (std::size_t i = 0; i < order.size(); ++i) position[order[i]] = static_cast<int>(i);
  for (const Joint& j : model.joints()) EXPECT_LT(position[j.parent_link], position[j.child_link]) << j.name;
}

TEST(RobotModel, JointTypesLimitsAndAxes) {
  const RobotModel model = chain();
  EXPECT_EQ(model.joint("yaw").type, JointType::Revolute);
  EXPECT_EQ(model.joint("slide").type, JointType::Prismatic);
  EXPECT_EQ(model.joint("spin").type, JointType::Continuous);
  EXPECT_EQ(model.joint("tip_joint").type, JointType::Fixed);

  const JointLimits& yaw = model.joint("yaw").limits;
  EXPECT_DOUBLE_EQ(yaw.lower, -3.2);
  EXPECT_DOUBLE_EQ(yaw.upper, 3.2);
  EXPECT_DOUBLE_EQ(yaw.velocity, 2.0);
  EXPECT_DOUBLE_EQ(yaw.effort, 10.0);
  const JointLimits& spin = model.joint("spin").limits;
  EXPECT_FALSE(spin.has_position_limits());
  EXPECT_DOUBLE_EQ(spin.velocity, 6.0);
  EXPECT_FALSE(model.joint("tip_joint").limits.has_position_limits());

  expect_near(model.joint("pitch").axis, Eigen::Vector3d::UnitY());  // "0 2 0", normalised
}

TEST(RobotModel, JointVectorSkipsFixedAndMimicJoints) {
  const RobotModel model = chain();
  ASSERT_EQ(model.dof(), 4u);
  EXPECT_EQ(model.dof_names(), (std::vector<std::string>{"yaw", "pitch", "slide", "spin"}));
  EXPECT_EQ(model.dof_index("slide"), 2u);
  EXPECT_FALSE(model.find_dof("tip_joint").has_value());
  EXPECT_FALSE(model.find_dof("follower").has_value());
  EXPECT_THROW((void)model.dof_index("follower"), Error);
  try {
    (void)model.dof_index("slid");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'slide'"), std::string::npos) << e.what();
  }
  try {
    (void)model.link_index("tipp");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'tip'"), std::string::npos) << e.what();
  }

  const Joint& follower = model.joint("follower");
  ASSERT_TRUE(follower.mimic.has_value());
  EXPECT_EQ(model.joints()[follower.mimic->joint].name, "yaw");
  EXPECT_DOUBLE_EQ(follower.mimic->multiplier, 0.5);
  EXPECT_DOUBLE_EQ(follower.mimic->offset, 0.1);

  EXPECT_EQ(model.lower_limits().size(), 4);
  EXPECT_DOUBLE_EQ(model.lower_limits()[2], 0.0);
  EXPECT_DOUBLE_EQ(model.upper_limits()[2], 0.5);
  EXPECT_TRUE(std::isinf(model.upper_limits()[3]));
  EXPECT_DOUBLE_EQ(model.velocity_limits()[1], 1.5);
  EXPECT_DOUBLE_EQ(model.effort_limits()[2], 100.0);
}

TEST(RobotModel, ConfigurationsAndLimits) {
  const RobotModel model = chain();
  const Eigen::VectorXd q = model.configuration({{"yaw", 1.0}, {"slide", 0.2}});
  EXPECT_DOUBLE_EQ(q[0], 1.0);
  EXPECT_DOUBLE_EQ(q[2], 0.2);
  EXPECT_DOUBLE_EQ(model.joint_position(q, model.joint_index("follower")), 0.6);
  EXPECT_DOUBLE_EQ(model.joint_position(q, model.joint_index("tip_joint")), 0.0);
  EXPECT_TRUE(model.within_position_limits(q));

  Eigen::VectorXd out = q;
  out[2] = 0.7;  // slide beyond 0.5
  EXPECT_FALSE(model.within_position_limits(out));
  EXPECT_DOUBLE_EQ(model.clamp_to_limits(out)[2], 0.5);
  out = q;
  out[0] = 3.0;  // yaw fine, but the follower reaches 1.6 > 1
  EXPECT_FALSE(model.within_position_limits(out));
  out = q;
  out[3] = 100.0;  // continuous
  EXPECT_TRUE(model.within_position_limits(out));
  EXPECT_THROW((void)model.configuration({{"nope", 1.0}}), Error);
}

TEST(RobotModel, ForwardKinematicsAtZero) {
  const RobotModel model = chain();
  const auto poses = model.forward_kinematics(model.neutral_configuration());
  ASSERT_EQ(poses.size(), model.links().size());
  expect_near(poses[model.link_index("a")].translation(), {0, 0, 1});
  expect_near(poses[model.link_index("b")].translation(), {1, 0, 1});
  expect_near(poses[model.link_index("c")].translation(), {2, 0, 1});
  expect_near(poses[model.link_index("tip")].translation(), {2.5, 0, 1});
  // The tip frame is turned a quarter about z: its x axis points along world y.
  expect_near(poses[model.link_index("tip")].linear() * Eigen::Vector3d::UnitX(), {0, 1, 0});
  // The follower mimics yaw: 0.5 * 0 + 0.1 rad.
  expect_near(poses[model.link_index("flag_tip")].translation(), {std::cos(0.1), -1 + std::sin(0.1), 0});
}

TEST(RobotModel, ForwardKinematicsByHand) {
  const RobotModel model = chain();
  // yaw a quarter turn: the arm points along +y; slide 0.25 further out.
  Eigen::VectorXd q = model.configuration({{"yaw", kPi / 2}, {"slide", 0.25}});
  auto poses = model.forward_kinematics(q);
  expect_near(poses[model.link_index("b")].translation(), {0, 1, 1});
  expect_near(poses[model.link_index("c")].translation(), {0, 2.25, 1});
  expect_near(poses[model.link_index("tip")].translation(), {0, 2.75, 1});
  expect_near(poses[model.link_index("tip")].linear() * Eigen::Vector3d::UnitX(), {-1, 0, 0});
  // follower = 0.5 * pi/2 + 0.1
  const double f = kPi / 4 + 0.1;
  expect_near(poses[model.link_index("flag_tip")].translation(), {std::cos(f), -1 + std::sin(f), 0});

  // pitch a quarter turn about +y: the forearm points straight down.
  q = model.configuration({{"pitch", kPi / 2}, {"slide", 0.5}});
  poses = model.forward_kinematics(q);
  expect_near(poses[model.link_index("b")].translation(), {1, 0, 1});
  expect_near(poses[model.link_index("c")].translation(), {1, 0, -0.5});
  expect_near(poses[model.link_index("tip")].translation(), {1, 0, -1});

  // The continuous wheel turns in place.
  q = model.configuration({{"spin", 7.0}});
  const Eigen::Isometry3d wheel = model.link_pose(q, "wheel");
  expect_near(wheel.translation(), {0, 1, 0});
  expect_near(wheel.linear() * Eigen::Vector3d::UnitX(), {std::cos(7.0), std::sin(7.0), 0});

  // A base pose moves everything.
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translate(Eigen::Vector3d(10, 0, 0));
  base.rotate(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()));
  expect_near(model.link_pose(model.neutral_configuration(), "tip", base).translation(), {7.5, 0, 1});

  EXPECT_THROW((void)model.forward_kinematics(Eigen::VectorXd::Zero(3)), Error);
}

TEST(RobotModel, RepeatedForwardKinematicsAllocatesNothing) {
  const RobotModel model = chain();
  Eigen::VectorXd q = model.neutral_configuration();
  std::vector<Eigen::Isometry3d> poses;
  model.forward_kinematics(q, poses);  // sizes `poses`
  allocations = 0;
  counting = true;
  double sum = 0;
  for (int i = 0; i < 1000; ++i) {
    q[0] = 0.001 * i;
    q[2] = 0.0004 * i;
    model.forward_kinematics(q, poses);
    sum += poses.back().translation().x();
  }
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_NE(sum, 0.0);
}

TEST(RobotModel, ParsesText) {
  const std::string xml = R"(<robot name="tiny"><link name="only"/></robot>)";
  const RobotModel model = RobotModel::parse(xml, "<tiny>", kData);
  EXPECT_EQ(model.name(), "tiny");
  EXPECT_EQ(model.dof(), 0u);
  EXPECT_EQ(model.forward_kinematics(Eigen::VectorXd()).size(), 1u);
}

TEST(RobotModel, CopiesAreIndependentValues) {
  const RobotModel original = chain();
  const RobotModel copy = original;  // NOLINT(performance-unnecessary-copy-initialization)
  const Eigen::VectorXd q = copy.configuration({{"yaw", 0.3}});
  EXPECT_TRUE(copy.link_pose(q, "tip").isApprox(original.link_pose(q, "tip")));
}

}  // namespace
}  // namespace selfsim::robot
