// FaceBabbling: the thesis's motor babbling of the face (3.1.2-3.1.5) as an Action of the
// Action System. Region by region (the right eye and brow, the left eye and brow, the
// mouth), the robot wiggles the region, then goes to poses of the region's basis set
// (each pose `rounds` times, in a random order) through the Motor System and holds each
// while the person imitates. Every face-tracker frame gives the region's feature points
// (normalised_face_points); a ContingencyDetector per region says when the person's region
// moved in answer to the robot's movement and settled, and that held pose, paired with the
// joints the robot holds, is a contingent sample. The end of every hold is also kept, as
// an end-of-hold sample (the median of the window, paired the same way), which is what
// training would use without the detector: it includes holds the person did not imitate
// and movements that imitated nothing. Frames lacking a point or holding a NaN are refused
// and counted; a motion the guard refuses is counted and skipped.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <deque>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "selfsim/action_system/action.hpp"
#include "selfsim/mapping/contingency_detector.hpp"
#include "selfsim/mocap/face_frame.hpp"
#include "selfsim/robot/robot_model.hpp"
#include "selfsim/segmentable_actions/motion_port.hpp"

namespace selfsim::mapping {

// One region's babbling plan.
struct FaceRegionPlan {
  std::string region;
  std::vector<std::string> points;  // the face tracker's points of the region
  std::vector<std::string> joints;  // the robot's joints of the region
  std::string wiggle;               // the movement played first ("": none)
  std::vector<std::string> poses;   // basis poses in the order babbled (repeats included)
};

struct FaceBabblingOptions {
  double hold_s = 4.0;        // how long each pose is held
  double window_s = 1.0;      // the end of the hold an end-of-hold sample is the median of
  double robot_still = 0.02;  // a region joint ranging more than this (rad or m): the robot had not arrived
  ContingencyOptions detector;
};

struct FaceSample {
  double t = 0.0;
  std::string pose;          // the basis pose the robot held
  Eigen::VectorXd features;  // the region's normalised points
  Eigen::VectorXd joints;    // the robot's joints of the region
};

// What babbling one region gave.
struct FaceRegionBabbling {
  FaceRegionPlan plan;
  std::vector<FaceSample> contingent;  // the detector's samples
  std::vector<FaceSample> held;        // one per hold: its end
  std::size_t frames_refused = 0;      // face frames lacking one of the region's points, or with a NaN
  std::size_t not_contingent = 0;      // settled movements no robot movement had just asked for
  std::size_t not_still = 0;           // movements that never settled
  std::size_t robot_moving = 0;        // contingent answers dropped because the robot was not holding a pose
  std::size_t failed_motions = 0;      // poses the Motor System or the guard refused
  std::string last_refusal;            // why the last frame was refused
};

struct FaceBabblingEvent {
  std::string type;
  nlohmann::json payload;
};

class FaceBabbling final : public action_system::Action {
 public:
  // Every region's joints are the model's degrees of freedom, it has points and poses.
  // Throws selfsim::Error naming the region otherwise.
  FaceBabbling(const robot::RobotModel& model, std::vector<FaceRegionPlan> regions, FaceBabblingOptions options);

  void set_port(segmentable_actions::MotionPort* port) { port_ = port; }

  // What the robot senses, each tick before update(): the face tracker's frames and its joints.
  void observe_face(double t, const mocap::FaceFrame& frame);
  void observe_robot(double t, const Eigen::Ref<const Eigen::VectorXd>& positions);

  void begin(const action_system::ActionTick& tick) override;
  void update(const action_system::ActionTick& tick) override;
  void end(const action_system::ActionTick& tick) override;

  [[nodiscard]] bool finished() const noexcept { return finished_; }
  [[nodiscard]] std::size_t steps_done() const noexcept { return steps_done_; }
  [[nodiscard]] std::size_t steps_planned() const noexcept { return steps_planned_; }
  [[nodiscard]] const std::vector<FaceRegionBabbling>& results() const noexcept { return results_; }
  [[nodiscard]] std::vector<FaceBabblingEvent> take_events() { return std::exchange(events_, {}); }

 private:
  struct Step {
    std::string motion;
    bool wiggle = false;
  };
  struct Timed {
    double t;
    Eigen::VectorXd values;
  };
  void start_region();
  void request_next();
  void finish_step(const segmentable_actions::MotionStatus& status);
  void sample_hold(const Step& step);
  [[nodiscard]] std::optional<Eigen::VectorXd> robot_holding(double from, double to) const;
  [[nodiscard]] nlohmann::json sample_event(const FaceSample& s, const char* kind) const;

  std::vector<FaceRegionPlan> plan_;
  std::vector<std::vector<Eigen::Index>> dofs_;
  FaceBabblingOptions options_;
  segmentable_actions::MotionPort* port_ = nullptr;
  std::vector<FaceRegionBabbling> results_;
  std::optional<ContingencyDetector> detector_;

  std::size_t region_ = 0;
  std::deque<Step> queue_;
  std::optional<Step> current_;
  segmentable_actions::MotionId motion_ = 0;
  std::deque<Timed> face_, robot_;
  double now_ = 0.0;
  double last_request_t_ = -1.0;  // when the robot was last asked for a basis pose
  bool started_ = false, finished_ = false;
  std::size_t steps_done_ = 0, steps_planned_ = 0;
  std::vector<FaceBabblingEvent> events_;
};

}  // namespace selfsim::mapping
