// guard.collision: the collision guard as a component (stage guard). Every JointTargets
// from the Motor System passes CollisionGuard::submit(); what comes out is the only
// command type actuator drivers accept (guard::GuardedCommand). The guard's stream starts
// from the measured joint state (or, with no driver that measures, the first target,
// checked like any pose); the world's obstacles (table, buttons, the human's hand and arm)
// are moved into the guard every tick, and the contacts a movement asks for (a fingertip
// on the button it pushes) are allowed only while it asks for them, and never with the
// table or the robot itself. After a refusal or a hold the stream re-syncs with the
// measured joint state, so the robot can move on from where it is.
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
  o.velocity_peak_factor = p.get_double("velocity_peak_factor");
  return o;
}

// The world.virtual object no movement may ask to touch: a link in the table is a link in
// the table, whatever the movement says.
constexpr const char* kTable = "table";

// A measured joint speed at or below this (rad/s or m/s) is at rest.
constexpr double kAtRest = 1e-6;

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
        ParamSpec::Bool("check_motion", true, "Check the motion between consecutive targets, not only each target"),
        ParamSpec::Double("velocity_peak_factor", 1.0,
                          "The actuator's time-law peak factor: a tick's mean speed may be the velocity limit "
                          "divided by it (1: actuator.virtual_robot; 1.5: actuator.udp_motor, which refuses less)")
            .range(1.0, 3.0)};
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
    for (auto& link : find_static_links(*model_)) static_links_.insert(std::move(link));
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
    allow_contacts(tick, t);
    if (resync_pending_) resync(tick);
    try {
      guard::GuardDecision d = guard_->submit(t.positions, tick.dt());
      guard::GuardReport report{t.sequence, d.approved(), d.approved() ? std::string() : d.verdict.str(),
                                guard_->last_safe()};
      if (!d.approved()) {
        nlohmann::json payload = guard::guard_rejected_payload(d.verdict, t.sequence);
        payload["movement"] = t.movement;
        payload["pose"] = t.pose;
        tick.emit(guard::kGuardRejectedEvent, std::move(payload));
        request_resync();
      }
      commands_.publish(std::move(d.command));
      reports_.publish(std::move(report));
    } catch (const guard::GuardError& e) {
      // A target of the wrong size: refuse it, say why, and hold.
      tick.emit(guard::kGuardRejectedEvent,
                {{"reason", "bad_target"}, {"message", e.what()}, {"sequence", t.sequence}});
      commands_.publish(guard_->hold());
      reports_.publish(guard::GuardReport{t.sequence, false, e.what(), guard_->last_safe()});
      request_resync();
    }
  }

  void hold_last_safe_pose() override {
    if (guard_ && guard_->started()) {
      commands_.publish(guard_->hold());
      request_resync();
    }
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

  // After a refusal or a hold the robot stops where the driver stops it, which need not be
  // the last approved target (a driver that halts mid-segment, a joint that slipped). The
  // next measured joint state that arrives after it, once it shows the robot at rest,
  // becomes the stream's previous pose (checked like a start pose), so commands are
  // checked from where the robot is and a producer that follows the measured pose is not
  // refused forever against a stale target.
  void request_resync() {
    if (!state_.valid()) return;
    resync_pending_ = true;
    resync_after_version_ = state_.has_value() ? state_.version() : 0;
  }

  void resync(TickContext& tick) {
    if (!state_.has_value() || state_.version() == resync_after_version_) return;  // nothing measured since
    const robot::JointState& s = *state_.latest();
    const Eigen::VectorXd& q = s.positions;
    if (q.size() != static_cast<Eigen::Index>(model_->dof()) || !q.allFinite()) return;
    if (s.velocities.size() == q.size() && !(s.velocities.cwiseAbs().maxCoeff() <= kAtRest)) return;  // moving
    resync_pending_ = false;
    const Eigen::VectorXd& last = guard_->last_safe();
    if (q == last) return;
    Eigen::Index joint = 0;
    const double moved = (q - last).cwiseAbs().maxCoeff(&joint);
    const std::string& joint_name = model_->joints()[model_->dof_joints()[static_cast<std::size_t>(joint)]].name;
    nlohmann::json payload{{"from", "joint_state"}, {"moved", moved}, {"joint", joint_name}};
    const guard::Verdict v = guard_->start(q);  // taken only when it passes
    payload["accepted"] = v.ok();
    if (!v.ok()) payload["verdict"] = v.to_json();
    tick.emit("guard_resynced", std::move(payload));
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

  // Why the guard does not honour a contact a target asks for ("" when it does): only a
  // robot link against a world object that is not the table.
  std::string contact_refusal(const motor_system::ContactAllowance& c) const {
    if (!model_->find_link(c.link)) return "'" + c.link + "' is not a link of the robot";
    if (c.object == kTable) return "the table is never exempt";
    if (model_->find_link(c.object)) return "the robot's own links are never exempt";
    if (!guard_->has_object(c.object)) return "no world object is named '" + c.object + "'";
    return {};
  }

  // The contacts the target asks for, restricted (contact_refusal) and logged once per
  // movement each: guard_contact_allowed for those honoured, guard_contact_refused for the
  // others. Links no joint moves are exempt from the world already.
  void allow_contacts(TickContext& tick, const motor_system::JointTargets& t) {
    if (t.movement != contact_motion_) {
      contact_motion_ = t.movement;
      logged_allowed_.clear();
      logged_refused_.clear();
    }
    std::set<std::pair<std::string, std::string>> wanted;
    for (const auto& c : t.contacts) {
      std::pair<std::string, std::string> key{c.link, c.object};
      if (std::string why = contact_refusal(c); !why.empty()) {
        if (logged_refused_.insert(key).second) {
          tick.emit("guard_contact_refused",
                    {{"link", c.link}, {"object", c.object}, {"requester", t.movement}, {"reason", why}});
        }
        continue;
      }
      if (static_links_.count(c.link)) continue;
      if (logged_allowed_.insert(key).second) {
        tick.emit("guard_contact_allowed", {{"link", c.link}, {"object", c.object}, {"requester", t.movement}});
      }
      wanted.insert(std::move(key));
    }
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
  std::set<std::pair<std::string, std::string>> allowed_;  // the contacts honoured now
  std::string contact_motion_;                             // the movement they were logged for
  std::set<std::pair<std::string, std::string>> logged_allowed_, logged_refused_;
  std::set<std::string> static_links_;
  bool resync_pending_ = false;  // a refusal or hold since the stream last matched the robot
  std::uint64_t resync_after_version_ = 0;
};

}  // namespace

SELFSIM_PLUGIN(collision_guard, "0.1.0") {
  registrar.add<GuardComponent>(
      "guard.collision", "The collision guard: checks every joint target; only its commands reach the actuators");
}
