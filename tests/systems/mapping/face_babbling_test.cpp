// FaceBabbling on Leo's mouth, through a scripted motion port (each pose: 0.5 s to get there,
// then a 6 s hold) and a face tracker's person who answers most poses 0.6 s after Leo moves,
// leaves one pose unimitated and once moves the mouth on their own: the contingent samples
// pair each answer with the pose it answers, none comes from the unimitated hold or the
// distraction, while the end of every hold is kept as well; a frame with a NaN point is
// refused and counted, naming the point.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <random>

#include "selfsim/mapping/face_babbling.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace {

namespace mapping = selfsim::mapping;
namespace sa = selfsim::segmentable_actions;

constexpr double kDt = 0.01;

const selfsim::robot::RobotModel& leo() {
  static const auto model =
      selfsim::robot::RobotModel::load(std::filesystem::path(SELFSIM_SOURCE_DIR) / "configs/robots/leo/leo.urdf");
  return model;
}

// Plays each requested pose: 0.5 s to reach it, then the hold.
class ScriptedPort final : public sa::MotionPort {
 public:
  std::map<std::string, Eigen::VectorXd> poses;
  double now = 0.0;
  std::vector<double> started;  // when each basis pose was asked for

  explicit ScriptedPort(Eigen::VectorXd rest) : from_(rest), to_(rest) {}

  sa::MotionId request(const sa::MotionRequest& r) override {
    from_ = at(now);
    to_ = poses.count(r.motion) ? poses.at(r.motion) : from_;
    start_ = now;
    const auto hold = r.parameters.find("hold");
    duration_ = 0.5 + (hold == r.parameters.end() ? 0.5 : std::get<double>(hold->second));
    if (poses.count(r.motion)) started.push_back(now);
    return ++id_;
  }
  sa::MotionStatus status(sa::MotionId id) const override {
    if (id != id_) return {sa::MotionState::Failed, "unknown"};
    return now < start_ + duration_ ? sa::MotionStatus{} : sa::MotionStatus{sa::MotionState::Succeeded, {}};
  }
  void cancel(sa::MotionId) override {}
  Eigen::VectorXd at(double t) const {
    const double s = std::clamp((t - start_) / 0.5, 0.0, 1.0);
    return from_ + (to_ - from_) * (s * s * (3 - 2 * s));
  }

 private:
  Eigen::VectorXd from_, to_;
  double start_ = 0.0, duration_ = 0.0;
  sa::MotionId id_ = 0;
};

const auto kNames = std::make_shared<const std::vector<std::string>>(
    std::vector<std::string>{"nose_tip", "left_eye_inner", "right_eye_inner", "upper_lip", "lower_lip"});

TEST(FaceBabbling, KeepsTheAnswersWithTheirPosesAndDropsWhatThePersonDidNotImitate) {
  const std::vector<double> jaws = {0.1, 0.4, 0.2, 0.45, 0.05, 0.3, 0.15};
  const std::size_t unimitated = 4;  // the person leaves this pose's hold as it was
  mapping::FaceRegionPlan plan{"mouth", {"upper_lip", "lower_lip"}, {"jaw"}, "", {}};
  ScriptedPort port(leo().neutral_configuration());
  const auto jaw = static_cast<Eigen::Index>(leo().dof_index("jaw"));
  for (std::size_t i = 0; i < jaws.size(); ++i) {
    plan.poses.push_back("babble_mouth_" + std::to_string(i));
    Eigen::VectorXd q = leo().neutral_configuration();
    q[jaw] = jaws[i];
    port.poses[plan.poses.back()] = q;
  }
  mapping::FaceBabblingOptions options;
  options.hold_s = 6.0;
  mapping::FaceBabbling babbling(leo(), {plan}, options);
  babbling.set_port(&port);

  std::mt19937_64 random(4);
  std::normal_distribution<double> noise(0.0, 0.3);
  double lip = 0.0, lip_target = 0.0;           // the lower lip's drop (px)
  const double distraction_at = 6.5 * 2 + 2.5;  // in the third hold, long after its answer
  std::size_t refused_before = 0;
  for (std::uint64_t k = 0; k < 6000 && !babbling.finished(); ++k) {
    const double t = static_cast<double>(k) * kDt;
    port.now = t;
    babbling.observe_robot(t, port.at(t));
    // The person answers 0.6 s after each pose was asked for, except the unimitated one.
    for (std::size_t i = 0; i < port.started.size(); ++i) {
      if (i != unimitated && std::abs(t - (port.started[i] + 0.6)) < kDt / 2) lip_target = 60.0 * jaws[i];
    }
    const bool distracted = t > distraction_at && t < distraction_at + 2.0;
    lip += ((lip_target + (distracted ? 14.0 : 0.0)) - lip) * kDt / 0.15;
    selfsim::mocap::FaceFrame frame;
    frame.t = t;
    frame.names = kNames;
    for (const Eigen::Vector2d& p : {Eigen::Vector2d(320, 250), Eigen::Vector2d(331, 228), Eigen::Vector2d(309, 228),
                                     Eigen::Vector2d(320, 268), Eigen::Vector2d(320, 277 + lip)}) {
      frame.points.push_back(p + Eigen::Vector2d(noise(random), noise(random)));
    }
    if (k == 300) frame.points[4].y() = std::nan("");
    babbling.observe_face(t, frame);
    if (k == 300) refused_before = babbling.results().back().frames_refused;
    babbling.update(selfsim::action_system::ActionTick{k, kDt, nullptr});
  }
  ASSERT_TRUE(babbling.finished());
  const mapping::FaceRegionBabbling& r = babbling.results().front();
  EXPECT_EQ(r.held.size(), jaws.size()) << "the end of every hold";
  EXPECT_EQ(refused_before, 1u);
  EXPECT_EQ(r.last_refusal, "point 'lower_lip' of the face frame is not finite");

  // The first answers teach the detector the features' spread; the later ones are samples.
  EXPECT_GE(r.contingent.size(), jaws.size() - 3);
  for (const auto& s : r.contingent) {
    const auto pose = std::find(plan.poses.begin(), plan.poses.end(), s.pose) - plan.poses.begin();
    EXPECT_NE(static_cast<std::size_t>(pose), unimitated) << "no sample of the hold the person left as it was";
    EXPECT_NEAR(s.joints[0], jaws[static_cast<std::size_t>(pose)], 1e-9) << "paired with the pose it answers";
  }
  EXPECT_GE(r.not_contingent, 1u) << "the distraction settled, but answered nothing";
  // Without the detector, the unimitated hold pairs the previous pose's face with its jaw.
  const auto& held = r.held[unimitated];
  const auto& before = r.held[unimitated - 1];
  EXPECT_NEAR((held.features - before.features).norm(), 0.0, 0.05);
  EXPECT_NE(held.joints[0], before.joints[0]);
}

TEST(FaceBabbling, RefusesARegionWithoutPointsJointsOrPoses) {
  const auto error_of = [](mapping::FaceRegionPlan plan) -> std::string {
    try {
      mapping::FaceBabbling(leo(), {std::move(plan)}, mapping::FaceBabblingOptions{});
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of({"mouth", {}, {"jaw"}, "", {"p"}}), "face babbling region 'mouth' has no feature points");
  EXPECT_EQ(error_of({"mouth", {"upper_lip"}, {"jaww"}, "", {"p"}}),
            "face babbling region 'mouth' names joint 'jaww', which is not a degree of freedom of leo");
  EXPECT_EQ(error_of({"mouth", {"upper_lip"}, {"jaw"}, "", {}}),
            "face babbling region 'mouth' has no basis poses to babble");
}

}  // namespace
