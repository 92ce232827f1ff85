// MotorBabbling: the thesis's motor babbling action (3.1.2, 3.2.2) as an Action of the
// Action System. Zone by zone (the right arm, the left arm, the torso), the robot first
// wiggles the zone's joints so the person sees which ones matter, then goes to each pose
// of the zone's basis set through the Motor System (so through the guard) and holds it
// while the person imitates; the end of each hold, once the person has settled, becomes
// one training sample: the suit's mean reading of the zone's channels paired with the
// joint angles the robot measured. A zone's held-out poses, which the map is never fitted
// to, are sampled the same way afterwards, to check the map on. A sample whose window
// shows the person or the robot moving, or too few suit readings, is dropped (counted,
// the pose tried again once at the end of the zone); a motion the guard refuses is
// counted and skipped.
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
#include "selfsim/mapping/reading_assembler.hpp"
#include "selfsim/mapping/zone_file.hpp"
#include "selfsim/mapping/zone_layout.hpp"
#include "selfsim/mocap/mocap_frame.hpp"
#include "selfsim/robot/robot_model.hpp"
#include "selfsim/segmentable_actions/motion_port.hpp"

namespace selfsim::mapping {

// One zone's babbling plan.
struct BabblingZone {
  ZoneDefinition zone;                // the layout (channels, joints, defaults) and the effector
  std::string wiggle;                 // the movement played first ("": none)
  std::vector<std::string> poses;     // basis poses, in the order babbled
  std::vector<std::string> held_out;  // poses sampled afterwards to check the map on
};

struct BabblingOptions {
  double hold_s = 4.0;        // how long each pose is held (the thesis: about four seconds)
  double window_s = 1.5;      // the end of the hold that is sampled, once the person has settled
  double still_deg = 4.0;     // a channel ranging more than this within the window: the person moved
  double robot_still = 0.02;  // rad: a zone joint ranging more than this: the robot had not arrived
  int retries = 1;            // times a dropped pose is tried again, at the end of its zone
};

// What babbling one zone gave.
struct ZoneBabbling {
  ZoneDefinition zone;
  std::vector<TrainingSample> basis;            // one per basis pose sampled
  std::vector<std::string> basis_poses;         // their names
  std::vector<TrainingSample> held_out;         // one per held-out pose sampled
  std::vector<Eigen::VectorXd> held_out_robot;  // the whole robot's measured joints at each
  std::size_t dropped_samples = 0;              // windows refused (the person moved, too few readings)
  std::size_t failed_motions = 0;               // poses the Motor System or the guard refused
};

struct BabblingEvent {
  std::string type;  // babbling_zone_started, babbling_pose, babbling_sample_dropped, ...
  nlohmann::json payload;
};

class MotorBabbling final : public action_system::Action {
 public:
  // Every zone's joints are the model's degrees of freedom and it has at least one pose.
  // Throws selfsim::Error naming the zone and the joint otherwise.
  MotorBabbling(const robot::RobotModel& model, std::vector<BabblingZone> zones, BabblingOptions options);

  // The port the poses are requested through (the run's MotionPort, bound at start).
  void set_port(segmentable_actions::MotionPort* port) { port_ = port; }

  // What the robot senses, each tick before update(): the suit's frames and its joints.
  void observe_suit(double t, const mocap::MocapFrame& frame);
  void observe_robot(double t, const Eigen::Ref<const Eigen::VectorXd>& positions);

  void begin(const action_system::ActionTick& tick) override;
  void update(const action_system::ActionTick& tick) override;
  void end(const action_system::ActionTick& tick) override;

  [[nodiscard]] bool finished() const noexcept { return finished_; }
  // Steps done (wiggles and poses, held-out ones included) and planned, for a progress bar.
  [[nodiscard]] std::size_t steps_done() const noexcept { return steps_done_; }
  [[nodiscard]] std::size_t steps_planned() const noexcept { return steps_planned_; }
  [[nodiscard]] const std::vector<ZoneBabbling>& results() const noexcept { return results_; }
  // Events since the last call (the component emits them).
  [[nodiscard]] std::vector<BabblingEvent> take_events() { return std::exchange(events_, {}); }

 private:
  struct Step {
    std::string motion;
    bool wiggle = false;
    bool held_out = false;
    int tries = 0;
  };
  struct Reading {
    double t;
    Eigen::VectorXd values;
  };
  void start_zone();
  void request_next();
  void finish_step(const segmentable_actions::MotionStatus& status);
  void sample(const Step& step);
  void drop(const Step& step, const std::string& why);

  std::vector<BabblingZone> plan_;
  std::vector<std::vector<Eigen::Index>> dofs_;  // per zone, each joint's index in the model
  BabblingOptions options_;
  segmentable_actions::MotionPort* port_ = nullptr;
  std::vector<ReadingAssembler> assemblers_;
  std::vector<ZoneBabbling> results_;

  std::size_t zone_ = 0;
  std::deque<Step> queue_;
  std::optional<Step> current_;
  segmentable_actions::MotionId motion_ = 0;
  std::deque<Reading> suit_, robot_;
  Eigen::VectorXd scratch_;
  double now_ = 0.0;
  bool started_ = false, finished_ = false;
  std::size_t steps_done_ = 0, steps_planned_ = 0;
  std::vector<BabblingEvent> events_;
};

}  // namespace selfsim::mapping
