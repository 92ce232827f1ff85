// actuator.virtual_robot: the virtual robot's motor driver (stage actuate). Applies each
// guarded command to the robot in the virtual world (world.virtual) and publishes the
// joint state, exactly as a real driver publishes what it measured; so a config swaps it
// for actuator.udp_motor without changing anything upstream.
#include "selfsim/guard/guarded_command.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/robot/joint_state.hpp"
#include "selfsim/robot/model_cache.hpp"
#include "selfsim/world/virtual_world.hpp"

namespace {

using namespace selfsim;

class VirtualRobot final : public Component {
 public:
  static std::vector<ParamSpec> params() {
    return {ParamSpec::String("world", "world", "The world.virtual component the robot lives in"),
            ParamSpec::String("commands", "motor.commands", "Channel of guarded commands (from guard.collision)"),
            ParamSpec::String("state", "robot.joint_state", "Channel the joint state goes out on")};
  }

  explicit VirtualRobot(const ComponentArgs& args)
      : args_(args),
        world_name_(args.params.get_string("world")),
        commands_channel_(args.params.get_string("commands")),
        state_channel_(args.params.get_string("state")) {}

  void configure(Setup& setup) override {
    world_required_ = setup.require<world::VirtualWorld>(world_name_);
    model_ = setup.services().get<robot::RobotModelCache>()->load(args_.robot, args_.name);
    commands_ = setup.consume<guard::GuardedCommand>(commands_channel_);
    state_ = setup.produce<robot::JointState>(state_channel_);
  }

  void start() override {
    world_ = world_required_.get();
    const Eigen::VectorXd& q = world_->state().robot_joints;
    if (q.size() != static_cast<Eigen::Index>(model_->dof())) {
      throw Error("actuator.virtual_robot '" + args_.name + "': the world '" + world_name_ + "' holds " +
                  std::to_string(q.size()) + " robot joints, the robot " + model_->name() + " has " +
                  std::to_string(model_->dof()) + " (is robot: true set on the world?)");
    }
    // The pose the guard's stream starts from.
    last_.time = 0.0;
    last_.positions = q;
    last_.velocities = Eigen::VectorXd::Zero(q.size());
    state_.publish(last_);
  }

  void tick(TickContext& tick) override {
    if (!commands_.has_value() || commands_.version() == seen_) return;
    seen_ = commands_.version();
    const guard::GuardedCommand& command = *commands_.latest();
    world_->set_robot_joints(command.positions());
    const double dt = tick.dt() > 0.0 ? tick.dt() : 1.0;
    last_.velocities = (command.positions() - last_.positions) / dt;
    last_.positions = command.positions();
    last_.time = tick.t();
    last_.command_sequence = command.sequence();
    state_.publish(last_);
  }

 private:
  ComponentArgs args_;
  std::string world_name_, commands_channel_, state_channel_;
  Required<world::VirtualWorld> world_required_;
  std::shared_ptr<const robot::RobotModel> model_;
  std::shared_ptr<world::VirtualWorld> world_;
  Subscriber<guard::GuardedCommand> commands_;
  Publisher<robot::JointState> state_;
  robot::JointState last_;
  std::uint64_t seen_ = 0;
};

}  // namespace

SELFSIM_PLUGIN(virtual_robot, "0.1.0") {
  registrar.add<VirtualRobot>("actuator.virtual_robot",
                              "Applies guarded commands to the robot in the virtual world; publishes joint state");
}
