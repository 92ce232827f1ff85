#include "motor_port.hpp"

namespace selfsim::motor_plugin {

namespace sa = segmentable_actions;

MotorPort::MotorPort(std::shared_ptr<motor_system::MotorSystem> motor, Required<sa::WorldView> world)
    : motor_(std::move(motor)), world_(std::move(world)) {}

namespace {

void put_position(motor_system::PoseParameters& parameters, const Eigen::Vector3d& p) {
  parameters.try_emplace("x", p.x());
  parameters.try_emplace("y", p.y());
  parameters.try_emplace("z", p.z());
}

}  // namespace

sa::MotionId MotorPort::request(const sa::MotionRequest& request) {
  motor_system::PlayRequest play;
  play.name = request.motion;
  play.requester = request.requester;
  for (const auto& [name, value] : request.parameters) {
    if (const auto* d = std::get_if<double>(&value))
      play.parameters[name] = *d;
    else if (const auto* i = std::get_if<std::int64_t>(&value))
      play.parameters[name] = static_cast<double>(*i);
  }
  if (const auto it = request.parameters.find("hold"); it != request.parameters.end()) {
    if (const auto* d = std::get_if<double>(&it->second)) play.hold = *d;
  }
  if (request.position) put_position(play.parameters, *request.position);
  if (request.target) {
    play.target = request.target->id;
    auto world = world_.get();
    const sa::WorldObject* object = world ? world->find(request.target->id) : nullptr;
    if (object == nullptr) {
      return motor_->reject(std::move(play), request.describe() + ": no object '" + request.target->id +
                                                 "' in the world view" +
                                                 (world ? ""
                                                        : " (the run has no WorldView: add world.virtual with "
                                                          "world_view: true, or the Belief System)"));
    }
    put_position(play.parameters, object->position);
  }
  return motor_->request(std::move(play));
}

sa::MotionStatus MotorPort::status(sa::MotionId id) const {
  const motor_system::PlayStatus s = motor_->status(id);
  switch (s.state) {
    case motor_system::PlayState::Queued:
    case motor_system::PlayState::Running:
      return {sa::MotionState::Running, {}};
    case motor_system::PlayState::Succeeded:
      return {sa::MotionState::Succeeded, {}};
    case motor_system::PlayState::Failed:
      return {sa::MotionState::Failed, s.reason};
  }
  return {sa::MotionState::Failed, "unknown state"};
}

void MotorPort::cancel(sa::MotionId id) { motor_->cancel(id); }

}  // namespace selfsim::motor_plugin
