// actions.motor_babbling: motor babbling as a component (stage act). It runs the MotorBabbling
// Action Tuple: zone by zone it wiggles, babbles the pose graph's basis set through the
// run's MotionPort (so through the guard) while the person imitates, samples the suit and
// the robot's joints at the end of each hold, and then checks the zone's held-out poses.
// When a zone is done it fits the chosen mapper to its samples, saves the map as a mapping
// file (for mapper.KIND components to load) and scores it and the linear baseline on the
// held-out poses (`calibration_result`). Progress: `babbling_pose` events, one per step.
#include <algorithm>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "selfsim/action_system/action_group.hpp"
#include "selfsim/action_system/action_tuple.hpp"
#include "selfsim/mapping/held_out_error.hpp"
#include "selfsim/mapping/mapping_file.hpp"
#include "selfsim/mapping/motor_babbling.hpp"
#include "selfsim/mapping/zone_file.hpp"
#include "selfsim/mocap/mocap_frame.hpp"
#include "selfsim/motor_system/pose_graph.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/robot/joint_state.hpp"
#include "selfsim/robot/model_cache.hpp"

namespace {

namespace mapping = selfsim::mapping;
namespace as = selfsim::action_system;
using selfsim::ComponentArgs;
using selfsim::Error;
using selfsim::ParamSpec;

// `pattern` with every "{key}" replaced by `value` (out: "mappings/{robot}_{zone}_{mapper}.yaml").
std::string fill(std::string pattern, const std::string& key, const std::string& value) {
  const std::string token = "{" + key + "}";
  for (std::size_t at = pattern.find(token); at != std::string::npos; at = pattern.find(token, at + value.size())) {
    pattern.replace(at, token.size(), value);
  }
  return pattern;
}

class BabblingComponent final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    return {
        ParamSpec::Path("graph", "",
                        "The pose graph: its babbling basis sets, wiggle_ZONE movements and held_out poses")
            .required(),
        ParamSpec::Path("zones_file", "", "The robot's body-map zones (e.g. robots/leo/body_zones.yaml)").required(),
        ParamSpec::StringList("zones", {"right_arm", "left_arm", "torso"}, "The zones to babble, in order"),
        ParamSpec::Int("poses", 0, "Babble at most this many basis poses per zone, drawn at random (0: all)")
            .range(0, 1000),
        ParamSpec::Bool("held_out", true, "Also sample each zone's held-out poses and score the map on them"),
        ParamSpec::Double("hold_s", 4.0, "How long each pose is held (s)").range(0.2, 60),
        ParamSpec::Double("window_s", 1.5, "The end of each hold that is sampled (s), once the person has settled")
            .range(0.1, 60),
        ParamSpec::Double("still_deg", 4.0, "A suit channel ranging more than this in the window drops the sample")
            .range(0.01, 90),
        ParamSpec::Int("retries", 1, "Times a dropped pose is tried again at the end of its zone").range(0, 10),
        ParamSpec::String("mapper", "rbf_residual", "The mapper fitted").one_of({"linear", "rbf", "rbf_residual"}),
        ParamSpec::String("kernel", "gaussian", "The radial basis function")
            .one_of({"gaussian", "multiquadric", "inverse_multiquadric", "thin_plate"}),
        ParamSpec::Double("width", 0.0, "Kernel width in reading units (0: chosen by leave-one-out)").at_least(0.0),
        ParamSpec::Double("regularisation", 1e-3, "Ridge, relative to the kernel matrix's diagonal").at_least(0.0),
        ParamSpec::String("out", "mappings/{robot}_{zone}_{mapper}.yaml",
                          "Where each zone's map is saved, relative to the config ({robot}, {zone}, {mapper}; "
                          "\"\": not saved)"),
        ParamSpec::String("input", "mocap", "Channel of the motion-capture MocapFrame readings"),
        ParamSpec::String("state", "robot.joint_state", "Channel of the robot's measured JointState"),
        ParamSpec::Bool("stop_at_end", false, "End the run when every zone is babbled")};
  }

  explicit BabblingComponent(const ComponentArgs& args)
      : args_(args),
        zone_names_(args.params.get_string_list("zones")),
        pose_limit_(static_cast<std::size_t>(args.params.get_int("poses"))),
        with_held_out_(args.params.get_bool("held_out")),
        mapper_kind_(args.params.get_string("mapper")),
        out_(args.params.get_string("out")),
        input_(args.params.get_string("input")),
        state_channel_(args.params.get_string("state")),
        stop_at_end_(args.params.get_bool("stop_at_end")) {
    const std::string who = "actions.motor_babbling '" + args.name + "'";
    (void)mapping::make_mapper(mapper_kind_);  // refuses an unknown kind now
    kernel_.type = mapping::parse_kernel_type(args.params.get_string("kernel"));
    kernel_.width = args.params.get_double("width");
    kernel_.regularisation = args.params.get_double("regularisation");
    kernel_.validate(who);
    options_.hold_s = args.params.get_double("hold_s");
    options_.window_s = args.params.get_double("window_s");
    options_.still_deg = args.params.get_double("still_deg");
    options_.retries = static_cast<int>(args.params.get_int("retries"));
    if (options_.window_s > options_.hold_s) {
      throw Error(who + ": window_s (" + std::to_string(options_.window_s) + " s) is longer than hold_s (" +
                  std::to_string(options_.hold_s) + " s): the window is the end of the hold");
    }
    if (zone_names_.empty()) throw Error(who + " needs at least one zone in 'zones'");
  }

  void configure(selfsim::Setup& setup) override {
    if (!babbling_) build(setup);
    port_ = setup.require<selfsim::segmentable_actions::MotionPort>();
    suit_ = setup.consume<selfsim::mocap::MocapFrame>(input_);
    state_ = setup.consume<selfsim::robot::JointState>(state_channel_);
  }

  void start() override { babbling_->set_port(port_.get().get()); }

  void tick(selfsim::TickContext& tick) override {
    for (const auto& frame : suit_.events()) babbling_->observe_suit(tick.t(), frame);
    if (const auto state = state_.latest()) babbling_->observe_robot(tick.t(), state->positions);
    if (!finished_) group_->update(as::ActionTick{tick.index(), tick.dt(), nullptr});
    for (auto& event : babbling_->take_events()) {
      // The next zone may already have started within the same update: find this one.
      const std::string done = event.type == "babbling_zone_finished" ? event.payload.value("zone", "") : "";
      tick.emit(event.type, std::move(event.payload));
      if (done.empty()) continue;
      const auto& results = babbling_->results();
      const auto it = std::find_if(results.rbegin(), results.rend(),
                                   [&](const mapping::ZoneBabbling& r) { return r.zone.layout.zone == done; });
      if (it != results.rend()) fit_zone(tick, *it);
    }
    if (babbling_->finished() && !finished_) {
      finished_ = true;
      if (stop_at_end_) tick.request_stop("motor babbling is done");
    }
  }

 private:
  void build(selfsim::Setup& setup) {
    const std::string who = "actions.motor_babbling '" + args_.name + "'";
    model_ = setup.services().get<selfsim::robot::RobotModelCache>()->load(args_.robot, args_.name);
    const std::string graph_file = args_.params.get_string("graph");
    const auto graph = selfsim::motor_system::PoseGraph::load(graph_file, *model_);
    const std::string zones_file = args_.params.get_string("zones_file");
    const auto zones = mapping::load_zones(zones_file);
    std::mt19937_64 random(args_.seed);
    std::vector<mapping::BabblingZone> plan;
    for (const auto& name : zone_names_) {
      mapping::BabblingZone z;
      z.zone = mapping::find_zone(zones, name, zones_file);
      if (z.zone.layout.robot != model_->name()) {
        throw Error(who + ": " + zones_file + " describes robot '" + z.zone.layout.robot +
                    "', but the run's robot is '" + model_->name() + "'");
      }
      const auto basis = graph.babbling().find(name);
      if (basis == graph.babbling().end()) {
        throw Error(who + ": the pose graph " + graph_file + " has no babbling basis set for zone '" + name + "'");
      }
      for (const std::size_t p : basis->second) z.poses.push_back(graph.poses()[p].name);
      std::shuffle(z.poses.begin(), z.poses.end(), random);  // the thesis picks them at random
      if (pose_limit_ > 0 && pose_limit_ < z.poses.size()) z.poses.resize(pose_limit_);
      if (graph.find_movement("wiggle_" + name)) z.wiggle = "wiggle_" + name;
      if (with_held_out_) {
        const auto held = graph.held_out().find(name);
        if (held == graph.held_out().end()) {
          throw Error(who + ": the pose graph " + graph_file + " has no held_out poses for zone '" + name +
                      "' (set held_out: false to babble without checking)");
        }
        for (const std::size_t p : held->second) z.held_out.push_back(graph.poses()[p].name);
      }
      plan.push_back(std::move(z));
    }
    auto babbling = std::make_unique<mapping::MotorBabbling>(*model_, std::move(plan), options_);
    babbling_ = babbling.get();
    group_ = std::make_unique<as::SimpleActionGroup>(args_.name);
    // Active from the first tick until every zone is babbled.
    const mapping::MotorBabbling* b = babbling_;
    group_->add(
        "motor_babbling", as::always(1.0), [b](const as::ActionTick&) { return b->finished() ? 1.0 : 0.0; },
        std::move(babbling));
  }

  void fit_zone(selfsim::TickContext& tick, const mapping::ZoneBabbling& result) {
    const std::string& zone = result.zone.layout.zone;
    nlohmann::json report{{"zone", zone},
                          {"mapper", mapper_kind_},
                          {"poses", result.basis.size()},
                          {"held_out", result.held_out.size()},
                          {"dropped", result.dropped_samples},
                          {"failed", result.failed_motions}};
    try {
      auto mapper = mapping::make_mapper(mapper_kind_);
      const mapping::FitReport fit = mapper->fit(result.zone.layout, result.basis, kernel_);
      report["width"] = fit.width_used;
      if (!out_.empty()) {
        std::filesystem::path file =
            fill(fill(fill(out_, "robot", model_->name()), "zone", zone), "mapper", mapper_kind_);
        if (file.is_relative() && !args_.config_dir.empty()) file = std::filesystem::path(args_.config_dir) / file;
        if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
        mapping::save_mapping(*mapper, file);
        report["file"] = file.string();
      }
      if (!result.held_out.empty()) {
        auto linear = mapping::make_mapper("linear");
        (void)linear->fit(result.zone.layout, result.basis, kernel_);
        const auto chosen =
            mapping::held_out_error(*mapper, result.zone, result.held_out, result.held_out_robot, *model_);
        const auto baseline =
            mapping::held_out_error(*linear, result.zone, result.held_out, result.held_out_robot, *model_);
        report["rms_deg"] = chosen.rms_deg;
        report["ee_cm"] = chosen.ee_cm;
        report["linear_rms_deg"] = baseline.rms_deg;
        report["linear_ee_cm"] = baseline.ee_cm;
      }
      tick.emit("calibration_result", report);
    } catch (const std::exception& e) {
      report["problem"] = e.what();
      tick.emit("calibration_failed", report);
    }
  }

  ComponentArgs args_;
  std::vector<std::string> zone_names_;
  std::size_t pose_limit_;
  bool with_held_out_;
  std::string mapper_kind_;
  mapping::Kernel kernel_;
  mapping::BabblingOptions options_;
  std::string out_, input_, state_channel_;
  bool stop_at_end_;
  std::shared_ptr<const selfsim::robot::RobotModel> model_;
  std::unique_ptr<as::SimpleActionGroup> group_;
  mapping::MotorBabbling* babbling_ = nullptr;  // owned by group_'s tuple
  bool finished_ = false;
  selfsim::Required<selfsim::segmentable_actions::MotionPort> port_;
  selfsim::Subscriber<selfsim::mocap::MocapFrame> suit_;
  selfsim::Subscriber<selfsim::robot::JointState> state_;
};

}  // namespace

void register_motor_babbling(selfsim::PluginRegistrar& registrar);
void register_motor_babbling(selfsim::PluginRegistrar& registrar) {
  registrar.add<BabblingComponent>("actions.motor_babbling",
                                   "Motor babbling: learns the body map zone by zone while the person imitates");
}
