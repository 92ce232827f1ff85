// Leo's repertoire (configs/robots/leo/posegraph.yaml) played as the run plays it: the
// Motor System's targets at 100 Hz through the collision guard, on Leo's table with the
// three buttons. Every movement plays from rest without a refusal; push presses each
// button's cap with the right index fingertip; the push blend lands where it is asked to
// anywhere in its range; a push outside the range, or into an obstacle, fails and says why.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <random>
#include <set>

#include "selfsim/guard/allowed_cache.hpp"
#include "selfsim/guard/collision_guard.hpp"
#include "selfsim/motor_system/motor_system.hpp"
#include "selfsim/motor_system/pose_graph.hpp"
#include "selfsim/robot/model_cache.hpp"

namespace selfsim::motor_system {
namespace {

using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::StartsWith;

constexpr double kDt = 0.01;  // 100 Hz

// Leo, its allowed-collision set and its pose graph, loaded once as a run loads them.
struct Leo {
  std::shared_ptr<const robot::RobotModel> model;
  std::shared_ptr<const guard::AllowedCollisions> allowed;
  std::shared_ptr<const PoseGraph> graph;
};

const Leo& leo() {
  static robot::RobotModelCache cache;
  static guard::AllowedCollisionsCache allowed_cache;
  static const Leo leo = [] {
    const std::filesystem::path dir = std::filesystem::path(SELFSIM_SOURCE_DIR) / "configs/robots/leo";
    Leo l;
    l.model = cache.load(RobotModelRef{(dir / "leo.urdf").string(), {}}, "leo_repertoire_test");
    l.allowed = allowed_cache.allowed(l.model);
    l.graph = std::make_shared<const PoseGraph>(PoseGraph::load(dir / "posegraph.yaml", *l.model));
    return l;
  }();
  return leo;
}

struct Button {
  std::string name;
  double x, y;
};
const std::vector<Button> kButtons{{"green", 0.33, -0.28}, {"blue", 0.34, -0.17}, {"red", 0.27, -0.06}};

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(x, y, z);
  return pose;
}

// The guard as guard.collision builds it, with the table (top at z = 0) and the buttons
// (cylinders standing on it) as obstacles.
guard::CollisionGuard table_guard() {
  guard::CollisionGuard g(*leo().model, *leo().allowed);
  g.add_object({"table", robot::Box{Eigen::Vector3d(0.80, 1.20, 0.04)}, at(0.50, 0.0, -0.02), 0.01});
  g.allow_contact("base_link", "table");  // the pedestal stands against the table
  for (const auto& b : kButtons) g.add_object({b.name, robot::Cylinder{0.025, 0.03}, at(b.x, b.y, 0.015), 0.01});
  return g;
}

struct Played {
  PlayStatus status;
  int ticks = 0;
  int refused = 0;
  std::string first_refusal;
  Eigen::Vector3d lowest_tip = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  bool asked_for_contact = false;
  Eigen::VectorXd last_target;  // the last target the Motor System asked for
};

// Plays one request from rest through the guard, as the motor and guard components do:
// each tick's targets go to the guard with the contacts they ask for allowed, and a
// refusal goes back to the Motor System with the guard's last safe pose.
Played play_through(guard::CollisionGuard& guard, const PlayRequest& request) {
  MotorSystem motor(leo().graph, leo().model);
  Played out;
  const guard::Verdict start = guard.start(motor.current());
  EXPECT_TRUE(start.ok()) << "rest is not safe: " << start.str();
  const std::uint64_t id = motor.request(request);
  const std::size_t tip = leo().model->link_index("right_fingertip");
  std::vector<Eigen::Isometry3d> links;
  std::set<std::pair<std::string, std::string>> allowed;
  for (; out.ticks < 6000; ++out.ticks) {
    const JointTargets& t = motor.step(kDt);
    std::set<std::pair<std::string, std::string>> wanted;
    for (const auto& c : t.contacts) wanted.emplace(c.link, c.object);
    for (const auto& c : allowed) {
      if (!wanted.count(c)) guard.disallow_contact(c.first, c.second);
    }
    for (const auto& c : wanted) guard.allow_contact(c.first, c.second);
    allowed = wanted;
    out.asked_for_contact |= !wanted.empty();
    out.last_target = t.positions;
    const guard::GuardDecision d = guard.submit(t.positions, kDt);
    if (!d.approved()) {
      if (out.refused++ == 0) out.first_refusal = d.verdict.str();
      motor.refused(t.sequence, d.verdict.str(), guard.last_safe());
      // What the Motor System asks for next is the pose the guard last approved.
      EXPECT_EQ(motor.step(kDt).positions, guard.last_safe());
    }
    leo().model->forward_kinematics(guard.last_safe(), links);
    if (links[tip].translation().z() < out.lowest_tip.z()) out.lowest_tip = links[tip].translation();
    const PlayState s = motor.status(id).state;
    if (s == PlayState::Succeeded || s == PlayState::Failed) break;
  }
  out.status = motor.status(id);
  return out;
}

PlayRequest push_at(double x, double y, const std::string& target = "") {
  PlayRequest r;
  r.name = "push";
  r.parameters = {{"x", x}, {"y", y}};
  r.target = target;
  r.requester = "test";
  return r;
}

PlayRequest open_at(double x, double y, const std::string& target = "") {
  PlayRequest r = push_at(x, y, target);
  r.name = "open";
  return r;
}

double horizontal_distance(const Eigen::Vector3d& p, double x, double y) { return std::hypot(p.x() - x, p.y() - y); }

TEST(LeoRepertoire, HasEveryMovementAndBabblingZone) {
  const PoseGraph& g = *leo().graph;
  std::vector<std::string> expected{"push", "open", "point", "wave", "reach", "nod", "shrug"};
  const std::vector<std::string> zones{"right_arm",     "left_arm", "torso", "head", "right_eye_brow",
                                       "left_eye_brow", "eyes",     "mouth", "ears"};
  for (const auto& zone : zones) expected.push_back("wiggle_" + zone);
  for (const auto& name : expected) {
    ASSERT_TRUE(g.find_movement(name).has_value()) << name;
    EXPECT_FALSE(g.movements()[*g.find_movement(name)].doc.empty()) << name;
  }
  for (const auto& zone : zones) {
    ASSERT_TRUE(g.babbling().count(zone)) << zone;
    const auto& basis = g.babbling().at(zone);
    EXPECT_GE(basis.size(), 2u) << zone;
    for (const std::size_t p : basis) {
      EXPECT_EQ(g.poses()[p].zone, zone);
      // A basis pose differs from rest.
      EXPECT_NE(g.poses()[p].configuration, g.poses()[g.rest()].configuration) << g.poses()[p].name;
    }
  }
  const Movement& push = g.movements()[*g.find_movement("push")];
  EXPECT_EQ(push.zone, "right_arm");
  EXPECT_EQ(push.parameters, (std::vector<std::string>{"x", "y"}));
  EXPECT_FALSE(push.contacts.empty());
}

TEST(LeoRepertoire, OpenSlidesADoorPanelWithTheFingertipAgainstItsBackFace) {
  // The sliding door of configs/worlds/buttons.yaml: a 5 x 4 x 5 cm panel, top-face centre
  // at (0.25, -0.26). (A panel 6 cm high would meet the curled middle finger.) Only the index finger may touch it; the
  // rest of Leo stays clear of the panel where it starts and where the finger leaves it (9.6 cm further toward +y).
  for (const double slid : {0.0, 0.096}) {
    SCOPED_TRACE(slid);
    guard::CollisionGuard guard = table_guard();
    guard.add_object({"door", robot::Box{Eigen::Vector3d(0.05, 0.04, 0.05)}, at(0.25, -0.26 + slid, 0.025), 0.005});
    const Played p = play_through(guard, open_at(0.25, -0.26, "door"));
    EXPECT_EQ(p.refused, 0) << p.first_refusal;
    EXPECT_EQ(p.status.state, PlayState::Succeeded) << p.status.reason;
    EXPECT_TRUE(p.asked_for_contact);
    // The fingertip comes down beside the back face (y = -0.28) and low on the panel.
    EXPECT_NEAR(p.lowest_tip.z(), 0.021, 0.004);
    EXPECT_NEAR(p.lowest_tip.x(), 0.25, 0.004);
  }
}

TEST(LeoRepertoire, RestIsSafeOnTheTable) {
  guard::CollisionGuard guard = table_guard();
  const guard::Verdict v = guard.check_pose(leo().graph->poses()[leo().graph->rest()].configuration);
  EXPECT_TRUE(v.ok()) << v.str();
}

TEST(LeoRepertoire, EveryMovementPlaysFromRestThroughTheGuard) {
  const PoseGraph& g = *leo().graph;
  const Eigen::VectorXd& rest = g.poses()[g.rest()].configuration;
  for (const Movement& m : g.movements()) {
    SCOPED_TRACE(m.name);
    guard::CollisionGuard guard = table_guard();
    PlayRequest r;
    r.name = m.name;
    if (m.name == "push") r = push_at(0.34, -0.17, "blue");
    if (m.name == "open") r = open_at(0.25, -0.26);
    const Played p = play_through(guard, r);
    EXPECT_EQ(p.refused, 0) << p.first_refusal;
    EXPECT_EQ(p.status.state, PlayState::Succeeded) << p.status.reason;
    EXPECT_GT(p.ticks, 50);
    // Every movement of the repertoire returns to rest, exactly.
    EXPECT_EQ(p.last_target, rest);
  }
}

// Goes to every basis pose of the zones and holds it, each from rest, through the guard.
void expect_babbling_safe(const std::vector<std::string>& zones, bool held_out = false) {
  const PoseGraph& g = *leo().graph;
  for (const auto& zone : zones) {
    for (const std::size_t pose : (held_out ? g.held_out() : g.babbling()).at(zone)) {
      SCOPED_TRACE(g.poses()[pose].name);
      guard::CollisionGuard guard = table_guard();
      PlayRequest r;
      r.name = g.poses()[pose].name;
      r.hold = 1.0;
      const Played p = play_through(guard, r);
      EXPECT_EQ(p.refused, 0) << p.first_refusal;
      EXPECT_EQ(p.status.state, PlayState::Succeeded) << p.status.reason;
      EXPECT_EQ(p.last_target, g.poses()[pose].configuration);
    }
  }
}

TEST(LeoRepertoire, BabblingPosesAreReachedAndHeldThroughTheGuard) {
  expect_babbling_safe({"right_arm", "left_arm", "head", "right_eye_brow", "left_eye_brow", "eyes", "mouth", "ears"});
}

TEST(LeoRepertoire, TorsoBabblingPosesAreReachedAndHeldThroughTheGuard) { expect_babbling_safe({"torso"}); }

TEST(LeoRepertoire, HeldOutPosesAreReachedAndHeldThroughTheGuard) {
  const PoseGraph& g = *leo().graph;
  for (const std::string zone : {"right_arm", "left_arm", "torso"}) {
    ASSERT_TRUE(g.held_out().count(zone)) << zone;
    EXPECT_GE(g.held_out().at(zone).size(), 4u) << zone;
  }
  EXPECT_EQ(g.babbling().at("right_arm").size(), 15u) << "the thesis's 15 arm poses";
  EXPECT_EQ(g.babbling().at("torso").size(), 9u) << "and 9 torso poses";
  expect_babbling_safe({"right_arm", "left_arm", "torso"}, true);
}

TEST(LeoRepertoire, PushPressesEachButton) {
  for (const auto& b : kButtons) {
    SCOPED_TRACE(b.name);
    guard::CollisionGuard guard = table_guard();
    const Played p = play_through(guard, push_at(b.x, b.y, b.name));
    EXPECT_EQ(p.refused, 0) << p.first_refusal;
    EXPECT_EQ(p.status.state, PlayState::Succeeded) << p.status.reason;
    EXPECT_TRUE(p.asked_for_contact);
    // The fingertip comes down on the button's centre, 9 mm into its 3 cm cap.
    EXPECT_LE(horizontal_distance(p.lowest_tip, b.x, b.y), 0.003) << p.lowest_tip.transpose();
    EXPECT_GE(p.lowest_tip.z(), 0.019);
    EXPECT_LE(p.lowest_tip.z(), 0.024);
    RecordProperty(b.name + "_miss_mm", std::to_string(horizontal_distance(p.lowest_tip, b.x, b.y) * 1000.0));
    RecordProperty(b.name + "_lowest_z_mm", std::to_string(p.lowest_tip.z() * 1000.0));
  }
}

TEST(LeoRepertoire, PushWithoutItsContactsIsRefusedAtTheButton) {
  // The same push with no target: the fingertip may not touch the button, so the guard
  // stops it on the way down.
  guard::CollisionGuard guard = table_guard();
  const Played p = play_through(guard, push_at(0.34, -0.17));
  EXPECT_FALSE(p.asked_for_contact);
  EXPECT_EQ(p.status.state, PlayState::Failed);
  EXPECT_THAT(p.status.reason, StartsWith("guard rejected: world_collision "));
  EXPECT_THAT(p.status.reason, HasSubstr("blue"));
}

TEST(LeoRepertoire, PushBlendLandsAnywhereInItsRange) {
  const PoseGraph& g = *leo().graph;
  const std::size_t press = *g.find_pose("push_press");
  const auto& ranges = g.poses()[press].blend->ranges();
  ASSERT_EQ(ranges.size(), 2u);
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> x(ranges[0].lower, ranges[0].upper), y(ranges[1].lower, ranges[1].upper);
  Eigen::VectorXd q(static_cast<Eigen::Index>(g.dof()));
  double worst = 0.0;
  for (int k = 0; k < 20; ++k) {
    const double px = x(rng), py = y(rng);
    ASSERT_EQ(g.configuration(press, {{"x", px}, {"y", py}}, q), "");
    EXPECT_TRUE(leo().model->within_position_limits(q));
    const Eigen::Vector3d tip = leo().model->link_pose(q, "right_fingertip").translation();
    const double miss = horizontal_distance(tip, px, py);
    worst = std::max(worst, miss);
    EXPECT_LE(miss, 0.005) << "at (" << px << ", " << py << "): " << tip.transpose();
  }
  RecordProperty("worst_miss_mm", std::to_string(worst * 1000.0));
}

TEST(LeoRepertoire, PushOutsideItsRangeFailsWithTheRange) {
  MotorSystem motor(leo().graph, leo().model);
  const std::uint64_t far = motor.request(push_at(0.50, -0.17, "blue"));
  const std::uint64_t missing = motor.request([] {
    PlayRequest r = push_at(0.30, -0.17);
    r.parameters.erase("y");
    return r;
  }());
  (void)motor.step(kDt);
  EXPECT_EQ(motor.status(far).state, PlayState::Failed);
  EXPECT_EQ(motor.status(far).reason, "movement 'push': push_hover: parameter x = 0.5 is outside [0.22, 0.36]");
  EXPECT_EQ(motor.status(missing).reason, "movement 'push': blended pose 'push_hover' needs parameter 'y'");
  EXPECT_TRUE(motor.idle());
  EXPECT_EQ(motor.step(kDt).positions, leo().graph->poses()[leo().graph->rest()].configuration);
}

TEST(LeoRepertoire, BlockedPushIsRefusedByTheGuard) {
  guard::CollisionGuard guard = table_guard();
  // A lid above the blue button, between the hover and the press.
  guard.add_object({"lid", robot::Box{Eigen::Vector3d(0.08, 0.08, 0.01)}, at(0.34, -0.17, 0.045), 0.005});
  const Played p = play_through(guard, push_at(0.34, -0.17, "blue"));
  EXPECT_GE(p.refused, 1);
  EXPECT_EQ(p.status.state, PlayState::Failed);
  EXPECT_THAT(p.status.reason, StartsWith("guard rejected: world_collision "));
  EXPECT_THAT(p.status.reason, HasSubstr("lid"));
  // The robot never got below the lid.
  EXPECT_GT(p.lowest_tip.z(), 0.05);
}

}  // namespace
}  // namespace selfsim::motor_system
