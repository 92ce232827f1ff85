// motor.imitate: the imitation mode (thesis 3.2.3: "Leo imitates the human"). The robot
// mirrors the person as its body map sees them (mapping::OtherJointState, from a
// mapper.KIND component): each tick it moves the joints the map drives toward the person's,
// no faster than `speed` times each joint's velocity limit and within the joint limits, and
// publishes them as joint targets for the guard, like the Motor System; so nothing it asks
// for reaches a motor unchecked. A target the guard refuses leaves the robot at the last
// approved pose (`imitation_refused`); the joints that carry the links the guard names (the
// arm whose finger would touch the table) then hold there for `retry_s` while the others go
// on following, and try again after. `imitation_status`
// says, every status_every_s, how far the robot lags the person (the largest joint gap).
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "selfsim/guard/guard_report.hpp"
#include "selfsim/mapping/other_body.hpp"
#include "selfsim/motor_system/joint_targets.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/robot/joint_state.hpp"
#include "selfsim/robot/model_cache.hpp"

namespace {

using selfsim::ComponentArgs;
using selfsim::ParamSpec;

class ImitationComponent final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    return {
        ParamSpec::String("input", "human.joint_state", "Channel of the person's pose in the robot's joints"),
        ParamSpec::String("targets", "motor.targets", "Channel the joint targets go out on (to the guard)"),
        ParamSpec::String("reports", "guard.reports", "Channel of the guard's answers"),
        ParamSpec::String("state", "robot.joint_state", "Channel of the measured joint state (the start pose)"),
        ParamSpec::StringList("joints", {}, "The joints that imitate (empty: every joint the body map drives)"),
        ParamSpec::Double("speed", 0.5, "Fraction of each joint's velocity limit the robot may use").range(0.01, 1),
        ParamSpec::Double("smoothing_s", 0.1, "Time constant of the low-pass on the person's pose (s; 0: none)")
            .range(0.0, 5.0),
        ParamSpec::Int("report_every", 100, "Emit imitation_refused for the first refusal and then every Nth")
            .range(1, 1e9),
        ParamSpec::Double("retry_s", 1.0, "How long the joints behind a refused link hold before following again (s)")
            .range(0.0, 60),
        ParamSpec::Double("status_every_s", 1.0, "Emit imitation_status this often (s)").range(0.01, 3600)};
  }

  explicit ImitationComponent(const ComponentArgs& args)
      : args_(args),
        input_(args.params.get_string("input")),
        targets_channel_(args.params.get_string("targets")),
        reports_channel_(args.params.get_string("reports")),
        state_channel_(args.params.get_string("state")),
        joint_names_(args.params.get_string_list("joints")),
        speed_(args.params.get_double("speed")),
        smoothing_s_(args.params.get_double("smoothing_s")),
        report_every_(static_cast<std::uint64_t>(args.params.get_int("report_every"))),
        retry_s_(args.params.get_double("retry_s")),
        status_every_s_(args.params.get_double("status_every_s")) {}

  void configure(selfsim::Setup& setup) override {
    if (!model_) {
      model_ = setup.services().get<selfsim::robot::RobotModelCache>()->load(args_.robot, args_.name);
      chosen_.assign(model_->dof(), joint_names_.empty() ? 1 : 0);
      for (const auto& name : joint_names_) {
        const auto dof = model_->find_dof(name);
        if (!dof) {
          throw selfsim::Error("motor.imitate '" + args_.name + "': joint '" + name +
                               "' in 'joints' is not a degree of " + "freedom of " + model_->name());
        }
        chosen_[*dof] = 1;
      }
    }
    person_ = setup.consume<selfsim::mapping::OtherJointState>(input_);
    targets_ = setup.produce<selfsim::motor_system::JointTargets>(targets_channel_);
    reports_ = setup.consume_optional<selfsim::guard::GuardReport>(reports_channel_);
    state_ = setup.consume_optional<selfsim::robot::JointState>(state_channel_);
  }

  void tick(selfsim::TickContext& tick) override {
    if (current_.size() == 0) {
      current_ = state_.has_value() ? state_.latest()->positions : model_->neutral_configuration();
      goal_ = current_;
      held_until_.assign(model_->dof(), -1.0);
    }
    if (reports_.has_value() && reports_.version() != report_version_) {
      report_version_ = reports_.version();
      const auto& r = *reports_.latest();
      if (!r.approved && r.last_safe.size() == current_.size()) {
        current_ = r.last_safe;
        hold_joints_behind(r.reason, tick.t());
        if (refused_++ % report_every_ == 0) {
          tick.emit("imitation_refused", {{"reason", r.reason}, {"refused", refused_}});
        }
      }
    }
    if (const auto* person = person_.latest(); person != nullptr && person->positions.size() == current_.size()) {
      const double blend = smoothing_s_ > 0.0 ? std::min(1.0, tick.dt() / smoothing_s_) : 1.0;
      for (Eigen::Index i = 0; i < current_.size(); ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (!chosen_[k] || k >= person->mapped.size() || !person->mapped[k]) continue;
        if (held_until_[k] > tick.t()) {
          goal_[i] = current_[i];
          continue;
        }
        const double wanted = std::clamp(person->positions[i], model_->lower_limits()[i], model_->upper_limits()[i]);
        goal_[i] += (wanted - goal_[i]) * blend;
      }
      if (!following_) {
        following_ = true;
        tick.emit("imitation_started", {{"frame", person->frame}});
      }
    }
    const Eigen::VectorXd& limits = model_->velocity_limits();
    for (Eigen::Index i = 0; i < current_.size(); ++i) {
      const double step = std::isfinite(limits[i]) && limits[i] > 0.0 ? speed_ * limits[i] * tick.dt() : 0.0;
      current_[i] += std::clamp(goal_[i] - current_[i], -step, step);
    }
    if (following_ && tick.t() >= next_status_) {
      next_status_ = tick.t() + status_every_s_;
      double lag = 0.0;  // how far the robot is behind the person it follows
      for (Eigen::Index i = 0; i < current_.size(); ++i) {
        if (chosen_[static_cast<std::size_t>(i)]) lag = std::max(lag, std::abs(goal_[i] - current_[i]));
      }
      tick.emit("imitation_status", {{"lag_rad", lag}, {"refused", refused_}});
    }
    selfsim::motor_system::JointTargets t;
    t.sequence = ++sequence_;
    t.positions = current_;
    t.movement = following_ ? "imitate" : "";
    targets_.publish(std::move(t));
  }

  void hold_last_safe_pose() override { goal_ = current_; }

 private:
  // The guard's reason names links ("world_collision left_ring_finger table"): every joint
  // between each of them and the root holds where it is until `now + retry_s`.
  void hold_joints_behind(const std::string& reason, double now) {
    std::size_t start = 0;
    while (start < reason.size()) {
      const std::size_t end = std::min(reason.find(' ', start), reason.size());
      const auto link = model_->find_link(std::string_view(reason).substr(start, end - start));
      start = end + 1;
      if (!link) continue;
      for (auto joint = model_->links()[*link].parent_joint; joint;
           joint = model_->links()[model_->joints()[*joint].parent_link].parent_joint) {
        if (const auto dof = model_->joints()[*joint].dof) {
          held_until_[*dof] = now + retry_s_;
          goal_[static_cast<Eigen::Index>(*dof)] = current_[static_cast<Eigen::Index>(*dof)];
        }
      }
    }
  }

  ComponentArgs args_;
  std::string input_, targets_channel_, reports_channel_, state_channel_;
  std::vector<std::string> joint_names_;
  double speed_, smoothing_s_;
  std::uint64_t report_every_;
  double retry_s_, status_every_s_;
  std::vector<double> held_until_;  // per joint, until when a refusal holds it
  double next_status_ = 0.0;
  std::shared_ptr<const selfsim::robot::RobotModel> model_;
  std::vector<std::uint8_t> chosen_;
  Eigen::VectorXd current_, goal_;
  std::uint64_t sequence_ = 0, report_version_ = 0, refused_ = 0;
  bool following_ = false;
  selfsim::Subscriber<selfsim::mapping::OtherJointState> person_;
  selfsim::Publisher<selfsim::motor_system::JointTargets> targets_;
  selfsim::Subscriber<selfsim::guard::GuardReport> reports_;
  selfsim::Subscriber<selfsim::robot::JointState> state_;
};

}  // namespace

void register_imitation(selfsim::PluginRegistrar& registrar);
void register_imitation(selfsim::PluginRegistrar& registrar) {
  registrar.add<ImitationComponent>("motor.imitate",
                                    "Imitation mode: the robot mirrors the person's mapped pose, through the guard");
}
