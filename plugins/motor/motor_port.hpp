// MotorPort: the Motor System as the Action System's MotionPort. Turns an Action
// Segment's MotionRequest into a PlayRequest: the blend parameters come from the
// request's own parameters, else its position, else its target object's position in the
// run's WorldView (x, y, z); the movement's contact links may then touch that object.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "selfsim/component/services.hpp"
#include "selfsim/motor_system/motor_system.hpp"
#include "selfsim/segmentable_actions/motion_port.hpp"
#include "selfsim/segmentable_actions/world_view.hpp"

namespace selfsim::motor_plugin {

class MotorPort final : public segmentable_actions::MotionPort {
 public:
  MotorPort(std::shared_ptr<motor_system::MotorSystem> motor, Required<segmentable_actions::WorldView> world);

  [[nodiscard]] segmentable_actions::MotionId request(const segmentable_actions::MotionRequest& request) override;
  [[nodiscard]] segmentable_actions::MotionStatus status(segmentable_actions::MotionId id) const override;
  void cancel(segmentable_actions::MotionId id) override;

 private:
  std::shared_ptr<motor_system::MotorSystem> motor_;
  Required<segmentable_actions::WorldView> world_;  // optional
};

}  // namespace selfsim::motor_plugin
