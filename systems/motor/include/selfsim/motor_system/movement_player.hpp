// MovementPlayer: plays one movement of a PoseGraph from wherever the robot is, as one
// joint target per tick. When it starts it resolves every step's configuration (blended
// poses at the movement's parameters) and stretches each step so that no joint exceeds
// `speed` times its velocity limit (a step's authored duration is its minimum); each tick
// then only interpolates between two resolved configurations, without allocating.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "selfsim/motor_system/pose_graph.hpp"

namespace selfsim::motor_system {

// Where the robot is in the graph: pose view and movement view.
struct GraphPosition {
  std::string movement;   // the movement playing ("" when none)
  std::size_t step = 0;   // its step (0-based) being moved toward or held
  std::string from_pose;  // the pose it left ("" at the start of a movement: wherever it was)
  std::string to_pose;    // the pose it is moving to or holding ("" when it holds an arbitrary pose)
  double fraction = 1.0;  // of the way from from_pose to to_pose (1: at to_pose)
};

class MovementPlayer {
 public:
  // Throws MotorError with the sentence PoseGraph::configuration gives (a missing or
  // out-of-range parameter), or for a start configuration of the wrong size.
  // speed in (0, 1]: the fraction of each joint's velocity limit a step may use.
  MovementPlayer(const PoseGraph& graph, const robot::RobotModel& model, std::size_t movement,
                 const Eigen::Ref<const Eigen::VectorXd>& start, const PoseParameters& parameters, double speed);
  // Goes to one pose and holds it for `hold` seconds (the thesis's babbling holds a basis
  // pose for about four seconds); its movement view is the pose's name.
  [[nodiscard]] static MovementPlayer to_pose(const PoseGraph& graph, const robot::RobotModel& model, std::size_t pose,
                                              const Eigen::Ref<const Eigen::VectorXd>& start,
                                              const PoseParameters& parameters, double speed, double hold);

  // Advances by dt and writes the target there. Returns false once the movement has ended
  // (the target then stays at its last pose).
  bool advance(double dt, Eigen::Ref<Eigen::VectorXd> target);
  [[nodiscard]] bool finished() const noexcept { return finished_; }
  [[nodiscard]] GraphPosition position() const;
  [[nodiscard]] double total_duration() const noexcept;
  // The configuration step i moves to (resolved).
  [[nodiscard]] const Eigen::VectorXd& step_target(std::size_t i) const { return targets_.at(i); }

 private:
  MovementPlayer(const PoseGraph& graph, const robot::RobotModel& model, std::string name,
                 std::vector<MovementStep> steps, const Eigen::Ref<const Eigen::VectorXd>& start,
                 const PoseParameters& parameters, double speed);

  const PoseGraph& graph_;
  std::string name_;
  std::vector<MovementStep> steps_;
  std::vector<Eigen::VectorXd> targets_;  // resolved configuration of each step
  Eigen::VectorXd start_;
  std::vector<double> durations_;  // stretched
  std::size_t step_ = 0;
  double t_ = 0.0;  // time within the current step
  bool finished_ = false;
};

}  // namespace selfsim::motor_system
