// Test plugin for the motor path: `motor.scripted_targets` sends joint targets from a
// script (the measured start pose, then at given ticks a NaN, a target of the wrong size,
// a jump faster than the velocity limits, a move of one joint, or a new start from the
// measured pose), each asking for the `contacts` it is given; `sensor.motor_path_probe`
// reports each tick what the robot's joint state and the world's robot are, so a test can
// check that nothing refused ever reached them; `actuator.slipping_robot` is the virtual
// robot, except that on the first hold it is sent a joint slips (the robot stops elsewhere
// than where the guard held it).
#include <nlohmann/json.hpp>

#include "selfsim/guard/guarded_command.hpp"
#include "selfsim/motor_system/joint_targets.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/robot/joint_state.hpp"
#include "selfsim/world/virtual_world.hpp"

namespace {

using namespace selfsim;

class ScriptedTargets final : public Component {
 public:
  explicit ScriptedTargets(const ComponentArgs& args) : script_(args.params.get_json("script")) {
    for (const auto& c : args.params.get_json("contacts")) {
      contacts_.push_back({c.at(0).get<std::string>(), c.at(1).get<std::string>()});
    }
  }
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
    t.contacts = contacts_;
    for (const auto& step : script_) {
      if (step.at("tick").get<std::uint64_t>() != tick.index()) continue;
      const std::string what = step.at("do");
      if (what == "not_a_number") t.positions[0] = std::numeric_limits<double>::quiet_NaN();
      if (what == "too_short") t.positions.conservativeResize(t.positions.size() - 1);
      if (what == "too_fast") t.positions[0] += 0.5;
      if (what == "from_measured") {  // start again from where the robot is, then move
        base_ = state_.latest()->positions;
        t.positions = base_;
      }
      if (what == "move" || what == "from_measured") {
        if (!step.contains("joint")) continue;
        base_[step.at("joint").get<Eigen::Index>()] += step.at("by").get<double>();
        t.positions = base_;
      }
    }
    out_.publish(std::move(t));
  }

 private:
  nlohmann::json script_;
  std::vector<motor_system::ContactAllowance> contacts_;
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

// The virtual robot (actuator.virtual_robot), with one fault: the first hold it is sent
// leaves joint `joint` `slip` away from the held pose, at rest.
class SlippingRobot final : public Component {
 public:
  explicit SlippingRobot(const ComponentArgs& args)
      : joint_(static_cast<Eigen::Index>(args.params.get_int("joint"))), slip_(args.params.get_double("slip")) {}
  void configure(Setup& setup) override {
    world_required_ = setup.require<world::VirtualWorld>("world");
    commands_ = setup.consume<guard::GuardedCommand>("motor.commands");
    state_ = setup.produce<robot::JointState>("robot.joint_state");
  }
  void start() override {
    world_ = world_required_.get();
    last_.positions = world_->state().robot_joints;
    last_.velocities = Eigen::VectorXd::Zero(last_.positions.size());
    state_.publish(last_);
  }
  void tick(TickContext& tick) override {
    if (!commands_.has_value() || commands_.version() == seen_) return;
    seen_ = commands_.version();
    const guard::GuardedCommand& command = *commands_.latest();
    Eigen::VectorXd q = command.positions();
    if (command.is_hold() && !slipped_) {
      slipped_ = true;
      q[joint_] += slip_;
      tick.emit("robot_slipped", {{"joint", joint_}, {"by", slip_}});
    }
    world_->set_robot_joints(q);
    last_.velocities = command.is_hold() ? Eigen::VectorXd::Zero(q.size()) : ((q - last_.positions) / tick.dt()).eval();
    last_.positions = q;
    last_.time = tick.t();
    last_.command_sequence = command.sequence();
    state_.publish(last_);
  }

 private:
  Eigen::Index joint_;
  double slip_;
  bool slipped_ = false;
  Required<world::VirtualWorld> world_required_;
  std::shared_ptr<world::VirtualWorld> world_;
  Subscriber<guard::GuardedCommand> commands_;
  Publisher<robot::JointState> state_;
  robot::JointState last_;
  std::uint64_t seen_ = 0;
};

}  // namespace

SELFSIM_PLUGIN(motor_path_probes, "1.0.0") {
  registrar.add<ScriptedTargets>(
      "motor.scripted_targets", "Scripted joint targets for the guard's tests",
      {ParamSpec::Json("script", nlohmann::json::array(),
                       "[{tick, do: not_a_number|too_short|too_fast|move|from_measured, joint, by}]"),
       ParamSpec::Json("contacts", nlohmann::json::array(), "[[link, object]]: the contacts every target asks for")});
  registrar.add<MotorPathProbe>("sensor.motor_path_probe", "Reports the robot's joint state and the world's robot");
  registrar.add<SlippingRobot>("actuator.slipping_robot", "The virtual robot, whose joint slips on the first hold",
                               {ParamSpec::Int("joint", 0, "The joint that slips"),
                                ParamSpec::Double("slip", 0.02, "How far it slips (rad or m)")});
}
