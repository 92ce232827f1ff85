// motor.pose_graph: the Motor System as a component (stage motor). Reads the pose graph,
// offers the Action System a MotionPort and the run its pose graph (a PoseGraphService,
// read-only), plays requested movements as JointTargets for the guard, and fails a
// movement the guard refuses.
#include <nlohmann/json.hpp>

#include "motor_port.hpp"
#include "selfsim/guard/guard_report.hpp"
#include "selfsim/motor_system/motor_system.hpp"
#include "selfsim/motor_system/pose_graph_service.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/robot/joint_state.hpp"
#include "selfsim/robot/model_cache.hpp"

namespace {

using namespace selfsim;
namespace ms = selfsim::motor_system;

nlohmann::json position_json(const ms::GraphPosition& p) {
  return {{"movement", p.movement},
          {"step", p.step},
          {"from_pose", p.from_pose},
          {"to_pose", p.to_pose},
          {"fraction", p.fraction}};
}

class PoseGraphMotor final : public Component {
 public:
  static std::vector<ParamSpec> params() {
    return {
        ParamSpec::Path("graph", "", "The pose graph YAML (e.g. robots/leo/posegraph.yaml)").required(),
        ParamSpec::String("targets", "motor.targets", "Channel the joint targets go out on (to the guard)"),
        ParamSpec::String("reports", "guard.reports", "Channel of the guard's answers (a refusal fails the movement)"),
        ParamSpec::String("state", "robot.joint_state", "Channel of the measured joint state (the start pose)"),
        ParamSpec::Double("speed", 0.8, "Fraction of each joint's velocity limit a movement may use").range(0.01, 1.0),
        ParamSpec::StringList("play", {}, "Movements or poses to play in order when the run starts"),
        ParamSpec::Double("hold_s", 0.5, "How long a pose named in play is held").at_least(0.0)};
  }

  explicit PoseGraphMotor(const ComponentArgs& args)
      : args_(args),
        graph_file_(args.params.get_string("graph")),
        targets_channel_(args.params.get_string("targets")),
        reports_channel_(args.params.get_string("reports")),
        state_channel_(args.params.get_string("state")),
        play_(args.params.get_string_list("play")),
        hold_s_(args.params.get_double("hold_s")) {
    options_.speed = args.params.get_double("speed");
  }

  void configure(Setup& setup) override {
    auto cache = setup.services().get<robot::RobotModelCache>();
    model_ = cache->load(args_.robot, args_.name);
    graph_ = std::make_shared<const ms::PoseGraph>(ms::PoseGraph::load(graph_file_, *model_));
    motor_ = std::make_shared<ms::MotorSystem>(graph_, model_, options_);
    for (const auto& name : play_) {
      if (!graph_->find_movement(name) && !graph_->find_pose(name)) {
        throw Error("motor.pose_graph '" + args_.name + "': parameter play names '" + name +
                    "', which is neither a "
                    "movement nor a pose of " +
                    graph_file_);
      }
    }
    setup.provide<ms::PoseGraphService>(
        std::make_shared<ms::PoseGraphService>(ms::PoseGraphService{graph_, model_, options_.speed, graph_file_}));
    // Targets given as objects are looked up in the run's WorldView, if it has one.
    setup.provide<segmentable_actions::MotionPort>(
        std::make_shared<motor_plugin::MotorPort>(motor_, setup.require_optional<segmentable_actions::WorldView>()));
    targets_ = setup.produce<ms::JointTargets>(targets_channel_);
    reports_ = setup.consume_optional<guard::GuardReport>(reports_channel_);
    state_ = setup.consume_optional<robot::JointState>(state_channel_);
  }

  void start() override {
    for (const auto& name : play_) {
      ms::PlayRequest r;
      r.name = name;
      r.hold = hold_s_;
      r.requester = "play";
      (void)motor_->request(std::move(r));
    }
  }

  void tick(TickContext& tick) override {
    if (!started_) {
      started_ = true;
      if (state_.has_value()) motor_->set_current(state_.latest()->positions);
    }
    if (reports_.has_value() && reports_.version() != report_version_) {
      report_version_ = reports_.version();
      const guard::GuardReport& r = *reports_.latest();
      if (!r.approved) motor_->refused(r.target_sequence, r.reason, r.last_safe);
    }
    if (halted_) {
      motor_->halt("the motor path failed", motor_->current());
      halted_ = false;
    }
    const ms::JointTargets& t = motor_->step(tick.dt());
    targets_.publish(t);
    for (auto& e : motor_->take_events()) {
      nlohmann::json payload{{"id", e.id}, {"movement", e.name}, {"requester", e.requester}};
      switch (e.kind) {
        case ms::PlayEvent::Kind::Started:
          payload["position"] = position_json(motor_->position());
          tick.emit("movement_started", std::move(payload));
          break;
        case ms::PlayEvent::Kind::Finished:
          tick.emit("movement_finished", std::move(payload));
          break;
        case ms::PlayEvent::Kind::Failed:
          payload["reason"] = e.reason;
          tick.emit("movement_failed", std::move(payload));
          break;
      }
    }
    if (motor_->idle() && !play_.empty() && !announced_idle_) {
      announced_idle_ = true;
      tick.emit("repertoire_played", {{"movements", play_}});
    }
  }

  void hold_last_safe_pose() override { halted_ = true; }

 private:
  ComponentArgs args_;
  std::string graph_file_, targets_channel_, reports_channel_, state_channel_;
  std::vector<std::string> play_;
  double hold_s_;
  ms::MotorOptions options_;
  std::shared_ptr<const robot::RobotModel> model_;
  std::shared_ptr<const ms::PoseGraph> graph_;
  std::shared_ptr<ms::MotorSystem> motor_;
  Publisher<ms::JointTargets> targets_;
  Subscriber<guard::GuardReport> reports_;
  Subscriber<robot::JointState> state_;
  std::uint64_t report_version_ = 0;
  bool started_ = false;
  bool halted_ = false;
  bool announced_idle_ = false;
};

}  // namespace

SELFSIM_PLUGIN(motor, "0.1.0") {
  registrar.add<PoseGraphMotor>("motor.pose_graph",
                                "The Motor System: plays pose-graph movements as joint targets for the guard");
}
