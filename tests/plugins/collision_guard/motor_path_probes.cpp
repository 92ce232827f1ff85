// Test plugin for the motor path: `motor.scripted_targets` sends joint targets from a
// script (the measured start pose, then at given ticks a NaN, a target of the wrong size,
// a jump faster than the velocity limits, or a move of one joint), and
// `sensor.motor_path_probe` reports each tick what the robot's joint state and the world's
// robot are, so a test can check that nothing refused ever reached them.
#include <nlohmann/json.hpp>

#include "selfsim/motor_system/joint_targets.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/robot/joint_state.hpp"
#include "selfsim/world/virtual_world.hpp"

namespace {

using namespace selfsim;

class ScriptedTargets final : public Component {
 public:
  explicit ScriptedTargets(const ComponentArgs& args) : script_(args.params.get_json("script")) {}
  void configure(Setup& setup) override {
    out_ = setup.produce<motor_system::JointTargets>("motor.targets");
    state_ = setup.consume<robot::JointState>("robot.joint_state");
  }
  void tick(TickContext& tick) override {
    if (base_.size() == 0) base_ = state_.latest()->positions;
    motor_system::JointTargets t;
    t.sequence = tick.index() + 1;
    t.positions = base_;
    t.movement = "script";
    for (const auto& step : script_) {
      if (step.at("tick").get<std::uint64_t>() != tick.index()) continue;
      const std::string what = step.at("do");
      if (what == "not_a_number") t.positions[0] = std::numeric_limits<double>::quiet_NaN();
      if (what == "too_short") t.positions.conservativeResize(t.positions.size() - 1);
      if (what == "too_fast") t.positions[0] += 0.5;
      if (what == "move") {
        base_[step.at("joint").get<Eigen::Index>()] += step.at("by").get<double>();
        t.positions = base_;
      }
    }
    out_.publish(std::move(t));
  }

 private:
  nlohmann::json script_;
  Eigen::VectorXd base_;
  Publisher<motor_system::JointTargets> out_;
  Subscriber<robot::JointState> state_;
};

class MotorPathProbe final : public Component {
 public:
  explicit MotorPathProbe(const ComponentArgs&) {}
  void configure(Setup& setup) override {
    world_required_ = setup.require_optional<world::VirtualWorld>("world");
    state_ = setup.consume<robot::JointState>("robot.joint_state");
  }
  void start() override { world_ = world_required_.get(); }
  void tick(TickContext& tick) override {
    const auto& world = world_;
    if (!world || !state_.has_value()) return;
    const Eigen::VectorXd& q = state_.latest()->positions;
    const Eigen::VectorXd& w = world->state().robot_joints;
    tick.emit("probe", {{"finite", q.allFinite() && w.allFinite()},
                        {"size", q.size()},
                        {"world_size", w.size()},
                        {"q0", q.size() > 0 ? q[0] : 0.0},
                        {"same_as_world", q.size() == w.size() && (q - w).cwiseAbs().maxCoeff() < 1e-12}});
  }

 private:
  Required<world::VirtualWorld> world_required_;
  std::shared_ptr<world::VirtualWorld> world_;
  Subscriber<robot::JointState> state_;
};

}  // namespace

SELFSIM_PLUGIN(motor_path_probes, "1.0.0") {
  registrar.add<ScriptedTargets>(
      "motor.scripted_targets", "Scripted joint targets for the guard's tests",
      {ParamSpec::Json("script", nlohmann::json::array(), "[{tick, do: not_a_number|too_short|too_fast|move}]")});
  registrar.add<MotorPathProbe>("sensor.motor_path_probe", "Reports the robot's joint state and the world's robot");
}
