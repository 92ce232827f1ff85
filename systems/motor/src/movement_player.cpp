#include "selfsim/motor_system/movement_player.hpp"

#include <algorithm>
#include <cmath>

#include "selfsim/motor_system/error.hpp"

namespace selfsim::motor_system {

MovementPlayer::MovementPlayer(const PoseGraph& graph, const robot::RobotModel& model, std::size_t movement,
                               const Eigen::Ref<const Eigen::VectorXd>& start, const PoseParameters& parameters,
                               double speed)
    : MovementPlayer(graph, model, graph.movements().at(movement).name, graph.movements().at(movement).steps, start,
                     parameters, speed) {}

MovementPlayer MovementPlayer::to_pose(const PoseGraph& graph, const robot::RobotModel& model, std::size_t pose,
                                       const Eigen::Ref<const Eigen::VectorXd>& start, const PoseParameters& parameters,
                                       double speed, double hold) {
  MovementStep step;
  step.pose = pose;
  step.duration = 0.5;
  step.hold = hold;
  return MovementPlayer(graph, model, graph.poses().at(pose).name, {step}, start, parameters, speed);
}

MovementPlayer::MovementPlayer(const PoseGraph& graph, const robot::RobotModel& model, std::string name,
                               std::vector<MovementStep> steps, const Eigen::Ref<const Eigen::VectorXd>& start,
                               const PoseParameters& parameters, double speed)
    : graph_(graph), name_(std::move(name)), steps_(std::move(steps)), start_(start) {
  if (start.size() != static_cast<Eigen::Index>(graph.dof())) {
    throw MotorError("movement '" + name_ + "': the start configuration has " + std::to_string(start.size()) +
                     " values, the robot has " + std::to_string(graph.dof()) + " degrees of freedom");
  }
  if (!(speed > 0.0 && speed <= 1.0)) throw MotorError("movement '" + name_ + "': speed must be in (0, 1]");
  if (!start.allFinite()) throw MotorError("movement '" + name_ + "': the start configuration is not finite");
  const Eigen::VectorXd& vmax = model.velocity_limits();
  Eigen::VectorXd previous = start_;
  for (const auto& step : steps_) {
    Eigen::VectorXd q(static_cast<Eigen::Index>(graph.dof()));
    if (std::string problem = graph.configuration(step.pose, parameters, q); !problem.empty()) {
      throw MotorError("movement '" + name_ + "': " + problem);
    }
    double needed = 0.0;
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      if (std::isfinite(vmax[j]) && vmax[j] > 0.0)
        needed = std::max(needed, std::abs(q[j] - previous[j]) / (speed * vmax[j]));
    }
    durations_.push_back(std::max(step.duration, needed * peak_speed_factor(step.interpolation)));
    targets_.push_back(q);
    previous = std::move(q);
  }
}

bool MovementPlayer::advance(double dt, Eigen::Ref<Eigen::VectorXd> target) {
  if (!finished_) t_ += dt;
  while (!finished_) {
    const double move = durations_[step_];
    const double hold = steps_[step_].hold;
    if (t_ < move + hold - 1e-12) break;
    if (step_ + 1 == targets_.size()) {
      finished_ = true;
      t_ = move + hold;
      break;
    }
    t_ -= move + hold;
    ++step_;
  }
  const Eigen::VectorXd& to = targets_[step_];
  const Eigen::VectorXd& from = step_ == 0 ? start_ : targets_[step_ - 1];
  const double f = interpolate(steps_[step_].interpolation, std::min(1.0, t_ / durations_[step_]));
  // At the pose itself, exactly: from + (to - from) can differ from `to` in the last bit.
  if (f >= 1.0)
    target = to;
  else
    target = from + f * (to - from);
  return !finished_;
}

GraphPosition MovementPlayer::position() const {
  GraphPosition p;
  p.movement = name_;
  p.step = step_;
  p.from_pose = step_ == 0 ? std::string() : graph_.poses()[steps_[step_ - 1].pose].name;
  p.to_pose = graph_.poses()[steps_[step_].pose].name;
  p.fraction = std::min(1.0, t_ / durations_[step_]);
  return p;
}

double MovementPlayer::total_duration() const noexcept {
  double total = 0.0;
  for (std::size_t i = 0; i < durations_.size(); ++i) total += durations_[i] + steps_[i].hold;
  return total;
}

}  // namespace selfsim::motor_system
