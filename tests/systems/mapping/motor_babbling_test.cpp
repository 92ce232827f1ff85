// MotorBabbling on Leo's right-arm zone, through a scripted motion port (each pose: 1 s to
// get there, then the hold) and a person whose suit reads each joint the robot holds with
// an offset and a lag: every basis pose becomes one sample pairing the settled reading
// with the robot's measured joints; a person who moves during the window, a frame with a
// NaN and a refused motion are each counted, never a bad sample; and the map fitted to
// the samples predicts the held-out poses.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <set>

#include "selfsim/mapping/held_out_error.hpp"
#include "selfsim/mapping/motor_babbling.hpp"
#include "selfsim/mapping/zone_file.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace {

namespace mapping = selfsim::mapping;
namespace sa = selfsim::segmentable_actions;

constexpr double kDt = 0.01;
constexpr double kDeg = 57.29577951308232;

const selfsim::robot::RobotModel& leo() {
  static const auto model =
      selfsim::robot::RobotModel::load(std::filesystem::path(SELFSIM_SOURCE_DIR) / "configs/robots/leo/leo.urdf");
  return model;
}

mapping::ZoneDefinition right_arm() {
  const auto zones =
      mapping::load_zones(std::filesystem::path(SELFSIM_SOURCE_DIR) / "configs/robots/leo/body_zones.yaml");
  return mapping::find_zone(zones, "right_arm", "body_zones.yaml");
}

// Plays each requested pose as the Motor System would: 1 s to reach it, then the hold.
class ScriptedPort final : public sa::MotionPort {
 public:
  std::map<std::string, Eigen::VectorXd> poses;  // by motion name; a wiggle is absent: back to rest
  std::set<std::string> refused;                 // motions the "guard" refuses
  double now = 0.0;
  std::vector<std::string> requested;

  explicit ScriptedPort(Eigen::VectorXd rest) : from_(rest), to_(rest) {}

  sa::MotionId request(const sa::MotionRequest& r) override {
    requested.push_back(r.motion);
    from_ = at(now);
    to_ = poses.count(r.motion) ? poses.at(r.motion) : from_;
    start_ = now;
    const auto hold = r.parameters.find("hold");
    duration_ = 1.0 + (hold == r.parameters.end() ? 0.5 : std::get<double>(hold->second));
    refusing_ = refused.count(r.motion) > 0;
    return ++id_;
  }
  sa::MotionStatus status(sa::MotionId id) const override {
    if (id != id_) return {sa::MotionState::Failed, "unknown"};
    if (refusing_) return {sa::MotionState::Failed, "guard refused: right_hand collides with table"};
    return now < start_ + duration_ ? sa::MotionStatus{} : sa::MotionStatus{sa::MotionState::Succeeded, {}};
  }
  void cancel(sa::MotionId) override {}

  Eigen::VectorXd at(double t) const {
    const double s = std::clamp((t - start_) / 1.0, 0.0, 1.0);
    return from_ + (to_ - from_) * (s * s * (3 - 2 * s));
  }

 private:
  Eigen::VectorXd from_, to_;
  double start_ = 0.0, duration_ = 0.0;
  bool refusing_ = false;
  sa::MotionId id_ = 0;
};

struct Session {
  std::unique_ptr<mapping::MotorBabbling> babbling;
  std::unique_ptr<ScriptedPort> port;
  std::vector<mapping::BabblingEvent> events;
};

// The person: each channel reads its joint (the default's sign) in degrees plus an
// offset, tracking the robot with a first-order lag of 0.3 s. `disturb(t)` is added to
// every reading; `nan_at` makes one frame hold a NaN.
Session babble(const std::vector<Eigen::VectorXd>& basis, const std::vector<Eigen::VectorXd>& held_out,
               const std::function<double(double)>& disturb = {}, const std::set<std::string>& refused = {},
               double nan_at = -1.0) {
  const mapping::ZoneDefinition zone = right_arm();
  mapping::BabblingZone plan;
  plan.zone = zone;
  plan.wiggle = "wiggle_right_arm";
  Session s;
  s.port = std::make_unique<ScriptedPort>(leo().neutral_configuration());
  s.port->refused = refused;
  for (std::size_t i = 0; i < basis.size(); ++i) {
    plan.poses.push_back("babble_" + std::to_string(i));
    s.port->poses[plan.poses.back()] = basis[i];
  }
  for (std::size_t i = 0; i < held_out.size(); ++i) {
    plan.held_out.push_back("check_" + std::to_string(i));
    s.port->poses[plan.held_out.back()] = held_out[i];
  }
  s.babbling = std::make_unique<mapping::MotorBabbling>(leo(), std::vector<mapping::BabblingZone>{plan},
                                                        mapping::BabblingOptions{});
  s.babbling->set_port(s.port.get());

  auto channels = std::make_shared<std::vector<std::string>>(zone.layout.channels);
  channels->push_back("hips.Xrotation");  // a channel of another zone, ignored
  std::vector<double> person(zone.layout.channels.size(), 0.0);
  for (std::uint64_t k = 0; k < 40000 && !s.babbling->finished(); ++k) {
    const double t = static_cast<double>(k) * kDt;
    s.port->now = t;
    const Eigen::VectorXd q = s.port->at(t);
    s.babbling->observe_robot(t, q);
    selfsim::mocap::MocapFrame frame;
    frame.t = t;
    frame.channels = channels;
    for (std::size_t c = 0; c < person.size(); ++c) {
      const auto& d = zone.layout.defaults[c];
      const double target = q[static_cast<Eigen::Index>(leo().dof_index(d.joint))] / d.gain + 5.0 * (c + 1.0);
      person[c] += (target - person[c]) * kDt / 0.3;
      frame.values.push_back(person[c] + (disturb ? disturb(t) : 0.0));
    }
    frame.values.push_back(0.0);
    if (nan_at >= 0 && std::abs(t - nan_at) < kDt / 2) frame.values[1] = std::nan("");
    s.babbling->observe_suit(t, frame);
    s.babbling->update(selfsim::action_system::ActionTick{k, kDt, nullptr});
    for (auto& e : s.babbling->take_events()) s.events.push_back(std::move(e));
  }
  return s;
}

// Leo's right-arm joints at (pitch, roll, yaw, elbow, wrist roll, wrist pitch), the rest neutral.
Eigen::VectorXd arm(double a, double b, double c, double d, double e, double f) {
  return leo().configuration({{"right_shoulder_pitch", a},
                              {"right_shoulder_roll", b},
                              {"right_shoulder_yaw", c},
                              {"right_elbow", d},
                              {"right_wrist_roll", e},
                              {"right_wrist_pitch", f}});
}

std::vector<Eigen::VectorXd> basis_poses() {
  return {arm(0.4, 1.1, 0.5, 1.3, 0.6, -0.3), arm(1.2, 0.7, 0.4, 1.4, 0.5, -0.4),  arm(1.7, 0.4, 0.4, 0.7, -0.5, 0.0),
          arm(1.6, 0.9, -0.4, 0.8, 0.6, 0.3), arm(0.8, 0.6, -0.2, 1.1, 0.8, -0.1), arm(1.2, 0.8, 0.1, 0.8, -0.2, -0.2),
          arm(1.5, 1.1, 0.2, 0.6, -0.5, 0.4)};
}

std::size_t count(const std::vector<mapping::BabblingEvent>& events, const std::string& type) {
  return static_cast<std::size_t>(
      std::count_if(events.begin(), events.end(), [&](const auto& e) { return e.type == type; }));
}

TEST(MotorBabbling, EachBasisPoseGivesOneSettledSample) {
  const auto basis = basis_poses();
  const Session s = babble(basis, {arm(1.0, 0.5, 0.2, 1.0, 0.2, 0.2)});
  ASSERT_TRUE(s.babbling->finished());
  ASSERT_EQ(s.babbling->results().size(), 1u);
  const mapping::ZoneBabbling& r = s.babbling->results()[0];
  EXPECT_EQ(s.port->requested.front(), "wiggle_right_arm") << "the zone is shown first";
  ASSERT_EQ(r.basis.size(), basis.size());
  EXPECT_EQ(r.held_out.size(), 1u);
  EXPECT_EQ(r.dropped_samples, 0u);
  const auto& zone = r.zone.layout;
  for (std::size_t i = 0; i < basis.size(); ++i) {
    for (std::size_t j = 0; j < zone.joints.size(); ++j) {
      const auto dof = static_cast<Eigen::Index>(leo().dof_index(zone.joints[j]));
      EXPECT_NEAR(r.basis[i].joints[static_cast<Eigen::Index>(j)], basis[i][dof], 1e-9) << "the held pose";
      // The person has settled: the reading is the joint's, not on its way there.
      const double expected = basis[i][dof] / zone.defaults[j].gain + 5.0 * (j + 1.0);
      EXPECT_NEAR(r.basis[i].reading[static_cast<Eigen::Index>(j)], expected, 0.05) << zone.channels[j];
    }
  }
  EXPECT_EQ(count(s.events, "babbling_pose"), 1 + basis.size() + 1);
  EXPECT_EQ(count(s.events, "babbling_finished"), 1u);
  EXPECT_EQ(s.babbling->steps_done(), s.babbling->steps_planned());
}

TEST(MotorBabbling, TheLearnedMapPredictsTheHeldOutPose) {
  const Session s = babble(basis_poses(), {arm(1.0, 0.5, 0.2, 1.0, 0.2, 0.2), arm(1.4, 0.8, 0.0, 0.9, -0.1, 0.1)});
  const mapping::ZoneBabbling& r = s.babbling->results()[0];
  auto mapper = mapping::make_mapper("rbf_residual");
  (void)mapper->fit(r.zone.layout, r.basis);
  const auto error = mapping::held_out_error(*mapper, r.zone, r.held_out, r.held_out_robot, leo());
  EXPECT_EQ(error.poses, 2u);
  EXPECT_LT(error.rms_deg, 0.5) << "an offset suit: the map learns the offsets";
  EXPECT_LT(error.ee_cm, 0.5);
  auto untrained = mapping::make_mapper("linear");
  EXPECT_THROW((void)mapping::held_out_error(*untrained, r.zone, r.held_out, r.held_out_robot, leo()), selfsim::Error);
}

TEST(MotorBabbling, APersonMovingInTheWindowDropsTheSampleAndThePoseIsTriedAgain) {
  const auto basis = basis_poses();
  // A distraction of 10 degrees at t = 10..11.5 s, inside the hold of the second pose.
  const auto disturb = [](double t) { return t > 10.0 && t < 11.5 ? 10.0 * std::sin(M_PI * (t - 10.0) / 1.5) : 0.0; };
  const Session s = babble(basis, {}, disturb);
  const mapping::ZoneBabbling& r = s.babbling->results()[0];
  EXPECT_EQ(r.dropped_samples, 1u);
  EXPECT_EQ(r.basis.size(), basis.size()) << "the dropped pose was babbled again";
  ASSERT_EQ(count(s.events, "babbling_sample_dropped"), 1u);
  for (const auto& e : s.events) {
    if (e.type == "babbling_sample_dropped") {
      EXPECT_NE(e.payload["reason"].get<std::string>().find("not still"), std::string::npos) << e.payload.dump();
      EXPECT_TRUE(e.payload["retry"].get<bool>());
    }
  }
  for (const auto& sample : r.basis) EXPECT_TRUE(sample.reading.allFinite());
}

TEST(MotorBabbling, ANaNFrameIsRefusedAndARefusedMotionIsCounted) {
  const auto basis = basis_poses();
  const Session s = babble(basis, {}, {}, {"babble_3"}, 9.0);
  const mapping::ZoneBabbling& r = s.babbling->results()[0];
  EXPECT_EQ(r.failed_motions, 1u);
  EXPECT_EQ(r.basis.size(), basis.size() - 1) << "every pose but the refused one";
  EXPECT_EQ(r.dropped_samples, 0u) << "one NaN frame in a window of 150 leaves enough readings";
  ASSERT_EQ(count(s.events, "babbling_motion_failed"), 1u);
  for (const auto& e : s.events) {
    if (e.type == "babbling_zone_finished") {
      EXPECT_EQ(e.payload["suit_frames_refused"], 1) << e.payload.dump();
    }
  }
  for (const auto& sample : r.basis) EXPECT_TRUE(sample.reading.allFinite() && sample.joints.allFinite());
}

TEST(MotorBabbling, RefusesAPlanItCannotRun) {
  mapping::BabblingZone z;
  z.zone = right_arm();
  EXPECT_THROW(mapping::MotorBabbling(leo(), {z}, {}), selfsim::Error) << "no poses";
  z.poses = {"babble_1"};
  z.zone.layout.joints[0] = "right_shoulder_pitchh";
  z.zone.layout.defaults[0].joint = "right_shoulder_pitchh";
  try {
    mapping::MotorBabbling b(leo(), {z}, {});
    FAIL() << "a joint Leo lacks";
  } catch (const selfsim::Error& e) {
    EXPECT_NE(std::string(e.what()).find("right_shoulder_pitchh"), std::string::npos) << e.what();
  }
  mapping::BabblingOptions window_too_long;
  window_too_long.window_s = 5.0;
  EXPECT_THROW(mapping::MotorBabbling(leo(), {mapping::BabblingZone{right_arm(), "", {"p"}, {}}}, window_too_long),
               selfsim::Error);
}

}  // namespace
