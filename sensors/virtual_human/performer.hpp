// Performer: plays a scenario with the virtual human's body. It turns each step into
// hand motions with natural timing (minimum-jerk segments, so velocity is bell-shaped;
// durations from Fitts' law with seeded variation between repetitions; pauses before and
// after each motion, so a segmenter can cut at them), solves the arm's inverse kinematics
// every tick, and keeps the script's ground truth. In an imitate step it follows the
// robot's joints instead, after a reaction delay, only in the zones the robot is moving,
// with occasional movements that imitate nothing; its face imitates the robot's face
// region by region (face_imitation.hpp).
#pragma once

#include <deque>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "body.hpp"
#include "face_imitation.hpp"
#include "face_model.hpp"
#include "scenario.hpp"
#include "selfsim/mocap/face_frame.hpp"
#include "selfsim/world/human_truth.hpp"

namespace selfsim::virtual_human {

// What the person knows of an object it can press, slide or point at.
struct ObjectTarget {
  Eigen::Vector3d top =
      Eigen::Vector3d::Zero();  // centre of the button's cap, or the door panel's top face (base frame)
  double radius = 0.02;
  // A sliding door: the way its panel slides open (unit, horizontal) and the panel's box
  // (world axes); zero for a button.
  Eigen::Vector3d slide_direction = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();

  [[nodiscard]] bool is_door() const { return !slide_direction.isZero(); }
};

// One robot joint the person imitates: its suit-free body channel follows
// offset + gain * robot joint (radians -> the channel's degrees).
struct ImitationLink {
  std::string robot_joint;
  std::string channel;  // the body's channel, e.g. "right_shoulder.Xrotation"
  double gain = 57.29577951308232;
  double offset = 0.0;
  std::string zone;  // right_arm, left_arm, torso, head...
};

struct PerformerOptions {
  Eigen::Vector3d rest_palm{0.78, 0.15, 0.11};  // where the hand rests, palm down, fingers toward the robot
  double press_depth = 0.009;                   // how far a press pushes the cap (m)
  double slip_depth = 0.002;                    // how far a slipping hand pushes before it slides off
  double hover = 0.07;                          // above the cap before and after a press
  double slide_contact = 0.015;                 // slide: the hand's underside this far below the panel's top (m)
  double timing_spread = 0.08;                  // relative standard deviation of durations between repetitions
  double aim_spread = 0.003;                    // standard deviation of where on the cap the fingers land (m)
  double pause_min = 0.35, pause_max = 0.75;    // the still moments before and after a motion (s)
  std::vector<ImitationLink> imitation;
  double show_threshold = 0.05;  // rad: a robot joint moving this much within show_window "shows" its zone
  double show_window = 1.5;      // s
  // The robot's eyes for the face tracker's view (base frame), its focal length and image.
  Eigen::Vector3d eye{0.05, 0.0, 0.35};
  double focal_px = 600.0;
  double image_width = 640, image_height = 480;
  FaceOptions face;
  FaceImitationOptions face_imitation;  // no links: the face never imitates
};

struct PerformerEvent {
  std::string type;
  nlohmann::json payload;
};

class Performer {
 public:
  // Throws InputError (at the step) for an object it cannot reach, and Error for bad options.
  Performer(const Body& body, Scenario scenario, PerformerOptions options, std::map<std::string, ObjectTarget> objects,
            std::vector<std::string> robot_joints, std::uint64_t seed);

  // Advances to time t. `robot` holds the robot's joint positions at t (empty when the
  // run has none; imitate steps then keep the person still).
  void step(double t, const Eigen::VectorXd& robot);

  [[nodiscard]] const std::vector<double>& values() const { return values_; }  // the body's channels (truth)
  [[nodiscard]] const world::HumanTruth& truth() const { return truth_; }
  [[nodiscard]] bool finished() const { return truth_.finished; }
  [[nodiscard]] std::vector<PerformerEvent> take_events() { return std::exchange(events_, {}); }
  [[nodiscard]] const Body& body() const { return body_; }
  [[nodiscard]] const Segments& segments() const { return segments_; }  // where the body is now
  // The face tracker's reading now: the expression's points where the head is in the
  // robot's view.
  [[nodiscard]] mocap::FaceFrame face(double t, const std::string& source);

 private:
  struct Key {
    double t0, t1;
    HandPose from, to;
  };
  void begin_step(double t);
  void plan_press(double t, const ScenarioStep& step, const Eigen::Vector3d& top, bool on_object);
  void plan_slide(double t, const ScenarioStep& step, const ObjectTarget& door);
  [[nodiscard]] HandPose slide_pose(const ObjectTarget& door) const;
  void plan_wave(double t, const ScenarioStep& step);
  void plan_point(double t, const ScenarioStep& step);
  double add_move(double t, const HandPose& to, double duration);
  double add_hold(double t, double duration);
  [[nodiscard]] double fitts(double distance);
  [[nodiscard]] double vary(double seconds);
  [[nodiscard]] double pause();
  [[nodiscard]] HandPose hand_at(double t) const;
  [[nodiscard]] HandPose press_pose(const Eigen::Vector3d& contact, double depth) const;
  void imitate(double t);
  void imitate_face(double t);
  void check_reach() const;

  Body body_;
  Scenario scenario_;
  PerformerOptions options_;
  std::map<std::string, ObjectTarget> objects_;
  std::vector<std::string> robot_joints_;
  std::mt19937_64 random_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  FaceModel face_;
  std::optional<FaceImitation> face_imitation_;  // when the scenario imitates and there are face links

  std::vector<double> values_;
  std::vector<double> rest_values_;
  HandPose rest_;
  world::HumanTruth truth_;
  std::vector<PerformerEvent> events_;

  // The step being played.
  std::size_t next_step_ = 0;
  int repetition_ = 0;
  bool started_ = false;
  double step_end_ = 0.0;
  std::vector<Key> keys_;
  double contact_start_ = -1, contact_end_ = -1;
  double hold_start_ = -1, hold_end_ = -1;  // a press's planned stillness on the cap (or in the air)
  bool motion_open_ = false;
  bool face_shown_ = false;
  double last_t_ = 0.0;
  Segments segments_;

  // Imitation.
  bool imitating_ = false;
  double imitate_delay_ = 0.4;
  double distraction_rate_ = 0.0;
  std::deque<std::pair<double, Eigen::VectorXd>> robot_history_;
  // Per zone, when (in the person's delayed view) the robot was last seen moving it.
  std::map<std::string, double, std::less<>> last_shown_;
  std::vector<std::pair<std::size_t, std::size_t>> links_;  // (robot joint index, body channel) per link
  std::vector<double> velocity_;                            // of the body's channels, for the person's smooth tracking
  double distraction_start_ = -1, distraction_end_ = -1;
  std::vector<double> distraction_offsets_;
};

}  // namespace selfsim::virtual_human
