// guard.collision: the collision guard as a component (stage guard). Every JointTargets
// from the Motor System passes CollisionGuard::submit(); what comes out is the only
// command type actuator drivers accept (guard::GuardedCommand). The guard's stream starts
// from the measured joint state (or, with no driver that measures, the first target,
// checked like any pose); the world's obstacles (table, buttons, the human's hand and arm)
// are moved into the guard every tick, and the contacts a movement asks for (a fingertip
// on the button it pushes) are allowed only while it asks for them.
#include <nlohmann/json.hpp>
#include <set>

#include "selfsim/guard/allowed_cache.hpp"
#include "selfsim/guard/collision_guard.hpp"
#include "selfsim/guard/guard_report.hpp"
#include "selfsim/motor_system/joint_targets.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/robot/joint_state.hpp"
#include "selfsim/robot/model_cache.hpp"
#include "selfsim/world/virtual_world.hpp"

namespace {

using namespace selfsim;

guard::GuardOptions make_options(const Params& p) {
  guard::GuardOptions o;
  o.margin = p.get_double("margin");
  o.world_margin = p.get_double("world_margin");
  o.limits = p.get_string("limits") == "clamp" ? guard::LimitPolicy::Clamp : guard::LimitPolicy::Reject;
  o.check_motion = p.get_bool("check_motion");
  return o;
}

class GuardComponent final : public Component {
 public:
  static std::vector<ParamSpec> params() {
    return {
        ParamSpec::String("targets", "motor.targets", "Channel of the Motor System's JointTargets"),
        ParamSpec::String("commands", "motor.commands", "Channel the guarded commands go out on (to the actuators)"),
        ParamSpec::String("reports", "guard.reports", "Channel of the answers to each target (to the Motor System)"),
        ParamSpec::String("state", "robot.joint_state", "Channel of the measured joint state the stream starts from"),
        ParamSpec::String("world", "", "The world.virtual component whose objects are obstacles (\"\": none)"),
        ParamSpec::Double("margin", 0.005, "Metres between two links below which they collide").range(0.0, 0.1),
        ParamSpec::Double("world_margin", 0.02, "Metres to a world object that gives no margin of its own")
            .range(0.0, 0.5),
        ParamSpec::String("limits", "reject", "A target outside the joint limits: reject it or clamp it")
            .one_of({"reject", "clamp"}),
        ParamSpec::Bool("check_motion", true, "Check the motion between consecutive targets, not only each target")};
  }

  explicit GuardComponent(const ComponentArgs& args)
      : args_(args),
        options_(make_options(args.params)),
        targets_channel_(args.params.get_string("targets")),
        commands_channel_(args.params.get_string("commands")),
        reports_channel_(args.params.get_string("reports")),
        state_channel_(args.params.get_string("state")),
        world_name_(args.params.get_string("world")) {}

  void configure(Setup& setup) override {
    if (!world_name_.empty()) world_required_ = setup.require<world::VirtualWorld>(world_name_);
    auto cache = setup.services().get<robot::RobotModelCache>();
    model_ = cache->load(args_.robot, args_.name);
    guard_.emplace(*model_, *setup.services().get<guard::AllowedCollisionsCache>()->allowed(model_), options_);
    static_links_ = find_static_links(*model_);
    targets_ = setup.consume<motor_system::JointTargets>(targets_channel_);
    state_ = setup.consume_optional<robot::JointState>(state_channel_);
    commands_ = setup.produce<guard::GuardedCommand>(commands_channel_);
    reports_ = setup.produce<guard::GuardReport>(reports_channel_);
  }

  void start() override {
    if (world_required_.declared()) world_ = world_required_.get();
  }

  void tick(TickContext& tick) override {
    if (world_) sync_world();
    if (!targets_.has_value() || targets_.version() == seen_version_) return;
    seen_version_ = targets_.version();
    const motor_system::JointTargets& t = *targets_.latest();
    if (!guard_->started() && !start_stream(tick, t)) return;
    allow_contacts(t);
    try {
      guard::GuardDecision d = guard_->submit(t.positions, tick.dt());
      guard::GuardReport report{t.sequence, d.approved(), d.approved() ? std::string() : d.verdict.str(),
                                guard_->last_safe()};
      if (!d.approved()) {
        nlohmann::json payload = guard::guard_rejected_payload(d.verdict, t.sequence);
        payload["movement"] = t.movement;
        payload["pose"] = t.pose;
        tick.emit(guard::kGuardRejectedEvent, std::move(payload));
      }
      commands_.publish(std::move(d.command));
      reports_.publish(std::move(report));
    } catch (const guard::GuardError& e) {
      // A target of the wrong size: refuse it, say why, and hold.
      tick.emit(guard::kGuardRejectedEvent,
                {{"reason", "bad_target"}, {"message", e.what()}, {"sequence", t.sequence}});
      commands_.publish(guard_->hold());
      reports_.publish(guard::GuardReport{t.sequence, false, e.what(), guard_->last_safe()});
    }
  }

  void hold_last_safe_pose() override {
    if (guard_ && guard_->started()) commands_.publish(guard_->hold());
  }

 private:
  bool start_stream(TickContext& tick, const motor_system::JointTargets& t) {
    const bool measured = state_.has_value();
    const Eigen::VectorXd& q0 = measured ? state_.latest()->positions : t.positions;
    guard::Verdict v = q0.size() == static_cast<Eigen::Index>(model_->dof())
                           ? guard_->start(q0)
                           : guard::Verdict::make_nan("(a start pose of " + std::to_string(q0.size()) + " values)");
    if (!v.ok()) {
      if (!start_refused_) {
        start_refused_ = true;
        nlohmann::json payload{{"verdict", v.to_json()}, {"from", measured ? "joint_state" : "first_target"}};
        tick.emit("guard_start_refused", std::move(payload));
      }
      reports_.publish(guard::GuardReport{t.sequence, false, "cannot start from the robot's pose: " + v.str(), q0});
      return false;
    }
    tick.emit("guard_started", {{"from", measured ? "joint_state" : "first_target"}});
    return true;
  }

  void sync_world() {
    for (const guard::WorldObject& o : world_->obstacles()) {
      if (guard_->has_object(o.name)) {
        guard_->set_object_pose(o.name, o.pose);
        continue;
      }
      guard_->add_object(o);
      // Links no joint moves (the pedestal standing at the table) cannot be brought into
      // contact by any command, so they are not checked against the world.
      for (const auto& link : static_links_) guard_->allow_contact(link, o.name);
    }
  }

  // Links whose every joint up to the root is fixed.
  static std::vector<std::string> find_static_links(const robot::RobotModel& model) {
    std::vector<std::string> out;
    for (const auto& link : model.links()) {
      bool moves = false;
      for (auto joint = link.parent_joint; joint && !moves;) {
        const auto& j = model.joints()[*joint];
        moves = j.is_moving();
        joint = model.links()[j.parent_link].parent_joint;
      }
      if (!moves) out.push_back(link.name);
    }
    return out;
  }

  void allow_contacts(const motor_system::JointTargets& t) {
    std::set<std::pair<std::string, std::string>> wanted;
    for (const auto& c : t.contacts) wanted.emplace(c.link, c.object);
    for (const auto& c : allowed_) {
      if (!wanted.count(c)) guard_->disallow_contact(c.first, c.second);
    }
    for (const auto& c : wanted) {
      if (!allowed_.count(c)) guard_->allow_contact(c.first, c.second);
    }
    allowed_ = std::move(wanted);
  }

  ComponentArgs args_;
  guard::GuardOptions options_;
  std::string targets_channel_, commands_channel_, reports_channel_, state_channel_, world_name_;
  Required<world::VirtualWorld> world_required_;  // when `world` names one
  std::shared_ptr<const robot::RobotModel> model_;
  std::optional<guard::CollisionGuard> guard_;
  std::shared_ptr<world::VirtualWorld> world_;
  Subscriber<motor_system::JointTargets> targets_;
  Subscriber<robot::JointState> state_;
  Publisher<guard::GuardedCommand> commands_;
  Publisher<guard::GuardReport> reports_;
  std::uint64_t seen_version_ = 0;
  bool start_refused_ = false;
  std::set<std::pair<std::string, std::string>> allowed_;
  std::vector<std::string> static_links_;
};

}  // namespace

SELFSIM_PLUGIN(collision_guard, "0.1.0") {
  registrar.add<GuardComponent>(
      "guard.collision", "The collision guard: checks every joint target; only its commands reach the actuators");
}
