// actions.face_babbling: the face's motor babbling as a component (stage act). It runs the
// FaceBabbling Action Tuple: region by region it wiggles, babbles the pose graph's basis
// set of the region `rounds` times in a random order through the run's MotionPort (so
// through the guard) while the person imitates, and collects the region's face-tracker
// points: the contingency detector's samples (the person answered the robot and settled)
// and the end of every hold. When a region is done it fits a FaceNetwork to the
// contingent samples (or, with `contingency: false`, to every end of hold), saves it as a
// face map file (for mapper.face_nn to load) and reports the fit (`face_calibration_result`).
// Progress: `babbling_pose` events, one per step.
#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "selfsim/action_system/action_group.hpp"
#include "selfsim/action_system/action_tuple.hpp"
#include "selfsim/mapping/face_babbling.hpp"
#include "selfsim/mapping/face_map.hpp"
#include "selfsim/mocap/face_frame.hpp"
#include "selfsim/motor_system/pose_graph.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/robot/joint_state.hpp"
#include "selfsim/robot/model_cache.hpp"

namespace {

namespace mapping = selfsim::mapping;
namespace as = selfsim::action_system;
using nlohmann::json;
using selfsim::ComponentArgs;
using selfsim::Error;
using selfsim::ParamSpec;

std::string fill(std::string pattern, const std::string& key, const std::string& value) {
  const std::string token = "{" + key + "}";
  for (std::size_t at = pattern.find(token); at != std::string::npos; at = pattern.find(token, at + value.size())) {
    pattern.replace(at, token.size(), value);
  }
  return pattern;
}

// The face tracker's points of each of Leo's face regions (the person's own sides).
json default_points() {
  return {
      {"right_eye_brow",
       {"right_brow_inner", "right_brow_middle", "right_brow_outer", "right_upper_lid", "right_lower_lid"}},
      {"left_eye_brow", {"left_brow_inner", "left_brow_middle", "left_brow_outer", "left_upper_lid", "left_lower_lid"}},
      {"mouth", {"left_mouth_corner", "right_mouth_corner", "upper_lip", "lower_lip"}}};
}

class FaceBabblingComponent final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    return {
        ParamSpec::Path("graph", "", "The pose graph: its babbling basis sets and wiggle_REGION movements").required(),
        ParamSpec::StringList("regions", {"right_eye_brow", "left_eye_brow", "mouth"},
                              "The face regions to babble, in order (each a babbling basis set of the graph)"),
        ParamSpec::Json("points", default_points(),
                        "The face tracker's points of each region: {REGION: [POINT, ...]} (normalised for the "
                        "face's scale, translation and rotation)"),
        ParamSpec::Int("rounds", 3, "Times each basis pose of a region is babbled (in a random order)").range(1, 100),
        ParamSpec::Double("hold_s", 4.0, "How long each pose is held (s)").range(0.5, 60),
        ParamSpec::Double("window_s", 1.0, "The end of each hold an end-of-hold sample is the median of (s)")
            .range(0.1, 60),
        ParamSpec::Bool("contingency", true,
                        "Train on the contingency detector's samples only (false: on the end of every hold)"),
        ParamSpec::Double("response_window_s", 2.0, "An answer starts at most this long after the robot's movement (s)")
            .range(0.1, 30),
        ParamSpec::Double("threshold_sd", 0.5, "A feature moved: beyond this many of its standard deviations")
            .range(0.01, 10),
        ParamSpec::Double("stillness_s", 0.8, "The stillness before an answer and the settling after it (s)")
            .range(0.1, 10),
        ParamSpec::Double("max_movement_s", 3.0, "An answer that has not settled by then is constant motion (s)")
            .range(0.1, 30),
        ParamSpec::Int("hidden", 7, "Hidden tanh nodes of each region's network").range(1, 100),
        ParamSpec::String("out", "mappings/{robot}_{region}_face_nn.yaml",
                          "Where each region's map is saved, relative to the config ({robot}, {region}; \"\": not "
                          "saved)"),
        ParamSpec::String("input", "face", "Channel of the face tracker's FaceFrame readings"),
        ParamSpec::String("state", "robot.joint_state", "Channel of the robot's measured JointState"),
        ParamSpec::Bool("stop_at_end", false, "End the run when every region is babbled")};
  }

  explicit FaceBabblingComponent(const ComponentArgs& args)
      : args_(args),
        region_names_(args.params.get_string_list("regions")),
        rounds_(static_cast<std::size_t>(args.params.get_int("rounds"))),
        contingency_(args.params.get_bool("contingency")),
        hidden_(static_cast<int>(args.params.get_int("hidden"))),
        out_(args.params.get_string("out")),
        input_(args.params.get_string("input")),
        state_channel_(args.params.get_string("state")),
        stop_at_end_(args.params.get_bool("stop_at_end")) {
    const std::string who = "actions.face_babbling '" + args.name + "'";
    options_.hold_s = args.params.get_double("hold_s");
    options_.window_s = args.params.get_double("window_s");
    options_.detector.response_window_s = args.params.get_double("response_window_s");
    options_.detector.threshold_sd = args.params.get_double("threshold_sd");
    options_.detector.stillness_s = args.params.get_double("stillness_s");
    options_.detector.max_movement_s = args.params.get_double("max_movement_s");
    if (options_.window_s > options_.hold_s) {
      throw Error(who + ": window_s (" + std::to_string(options_.window_s) + " s) is longer than hold_s (" +
                  std::to_string(options_.hold_s) + " s): the window is the end of the hold");
    }
    if (region_names_.empty()) throw Error(who + " needs at least one region in 'regions'");
    const json points = args.params.get_json("points");
    if (!points.is_object()) throw Error(who + ": 'points' must be a mapping {REGION: [POINT, ...]}");
    for (const auto& region : region_names_) {
      if (!points.contains(region) || !points[region].is_array() || points[region].empty()) {
        throw Error(who + ": 'points' gives region '" + region + "' no list of face tracker points");
      }
      for (const auto& p : points[region]) {
        if (!p.is_string()) throw Error(who + ": the points of region '" + region + "' must be names");
        points_[region].push_back(p.get<std::string>());
      }
    }
  }

  void configure(selfsim::Setup& setup) override {
    if (!babbling_) build(setup);
    port_ = setup.require<selfsim::segmentable_actions::MotionPort>();
    face_ = setup.consume<selfsim::mocap::FaceFrame>(input_);
    state_ = setup.consume<selfsim::robot::JointState>(state_channel_);
  }

  void start() override { babbling_->set_port(port_.get().get()); }

  void tick(selfsim::TickContext& tick) override {
    for (const auto& frame : face_.events()) babbling_->observe_face(tick.t(), frame);
    if (const auto state = state_.latest()) babbling_->observe_robot(tick.t(), state->positions);
    if (!finished_) group_->update(as::ActionTick{tick.index(), tick.dt(), nullptr});
    for (auto& event : babbling_->take_events()) {
      const std::string done = event.type == "face_babbling_region_finished" ? event.payload.value("region", "") : "";
      tick.emit(event.type, std::move(event.payload));
      if (done.empty()) continue;
      const auto& results = babbling_->results();
      const auto it = std::find_if(results.rbegin(), results.rend(),
                                   [&](const mapping::FaceRegionBabbling& r) { return r.plan.region == done; });
      if (it != results.rend()) fit_region(tick, *it);
    }
    if (babbling_->finished() && !finished_) {
      finished_ = true;
      if (stop_at_end_) tick.request_stop("face babbling is done");
    }
  }

 private:
  void build(selfsim::Setup& setup) {
    const std::string who = "actions.face_babbling '" + args_.name + "'";
    model_ = setup.services().get<selfsim::robot::RobotModelCache>()->load(args_.robot, args_.name);
    const std::string graph_file = args_.params.get_string("graph");
    const auto graph = selfsim::motor_system::PoseGraph::load(graph_file, *model_);
    const Eigen::VectorXd& rest = graph.poses()[graph.rest()].configuration;
    const auto dof_names = model_->dof_names();
    std::mt19937_64 random(args_.seed);
    std::vector<mapping::FaceRegionPlan> plan;
    for (const auto& name : region_names_) {
      mapping::FaceRegionPlan r;
      r.region = name;
      r.points = points_.at(name);
      const auto basis = graph.babbling().find(name);
      if (basis == graph.babbling().end()) {
        throw Error(who + ": the pose graph " + graph_file + " has no babbling basis set for region '" + name + "'");
      }
      // The region's joints: those its basis poses move away from the rest pose.
      for (std::size_t d = 0; d < dof_names.size(); ++d) {
        const auto k = static_cast<Eigen::Index>(d);
        const bool moved = std::any_of(basis->second.begin(), basis->second.end(), [&](std::size_t p) {
          const auto& c = graph.poses()[p].configuration;
          return c.size() == rest.size() && std::abs(c[k] - rest[k]) > 1e-9;
        });
        if (moved) r.joints.push_back(dof_names[d]);
      }
      for (std::size_t round = 0; round < rounds_; ++round) {
        std::vector<std::string> once;
        for (const std::size_t p : basis->second) once.push_back(graph.poses()[p].name);
        std::shuffle(once.begin(), once.end(), random);  // the thesis picks them at random
        r.poses.insert(r.poses.end(), once.begin(), once.end());
      }
      if (graph.find_movement("wiggle_" + name)) r.wiggle = "wiggle_" + name;
      plan.push_back(std::move(r));
    }
    auto babbling = std::make_unique<mapping::FaceBabbling>(*model_, std::move(plan), options_);
    babbling_ = babbling.get();
    group_ = std::make_unique<as::SimpleActionGroup>(args_.name);
    const mapping::FaceBabbling* b = babbling_;
    group_->add(
        "face_babbling", as::always(1.0), [b](const as::ActionTick&) { return b->finished() ? 1.0 : 0.0; },
        std::move(babbling));
  }

  void fit_region(selfsim::TickContext& tick, const mapping::FaceRegionBabbling& result) {
    const std::string& region = result.plan.region;
    const auto& samples = contingency_ ? result.contingent : result.held;
    json report{{"region", region},
                {"contingency", contingency_},
                {"samples", samples.size()},
                {"contingent", result.contingent.size()},
                {"held", result.held.size()},
                {"not_contingent", result.not_contingent},
                {"frames_refused", result.frames_refused},
                {"failed", result.failed_motions}};
    try {
      if (samples.size() < 2) {
        throw Error("region '" + region + "' gave " + std::to_string(samples.size()) + " " +
                    (contingency_ ? "contingent samples (the person hardly imitated it)" : "held samples") +
                    ", and a face map needs at least 2");
      }
      const auto inputs = static_cast<Eigen::Index>(samples.front().features.size());
      const auto outputs = static_cast<Eigen::Index>(samples.front().joints.size());
      Eigen::MatrixXd x(inputs, static_cast<Eigen::Index>(samples.size()));
      Eigen::MatrixXd y(outputs, x.cols());
      for (std::size_t i = 0; i < samples.size(); ++i) {
        x.col(static_cast<Eigen::Index>(i)) = samples[i].features;
        y.col(static_cast<Eigen::Index>(i)) = samples[i].joints;
      }
      mapping::FaceRegionMap map;
      map.robot = model_->name();
      map.region = region;
      map.points = result.plan.points;
      map.joints = result.plan.joints;
      mapping::FaceNetworkOptions fit_options;
      fit_options.hidden = hidden_;
      fit_options.seed = args_.seed;
      const auto fit = map.network.fit(x, y, fit_options);
      map.samples = fit.samples;
      map.training_rms = fit.rms;
      report["training_rms"] = fit.rms;
      if (!out_.empty()) {
        std::filesystem::path file = fill(fill(out_, "robot", model_->name()), "region", region);
        if (file.is_relative() && !args_.config_dir.empty()) file = std::filesystem::path(args_.config_dir) / file;
        if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
        mapping::save_face_map(map, file);
        report["file"] = file.string();
      }
      tick.emit("face_calibration_result", report);
    } catch (const std::exception& e) {
      report["problem"] = e.what();
      tick.emit("face_calibration_failed", report);
    }
  }

  ComponentArgs args_;
  std::vector<std::string> region_names_;
  std::map<std::string, std::vector<std::string>> points_;
  std::size_t rounds_;
  bool contingency_;
  int hidden_;
  mapping::FaceBabblingOptions options_;
  std::string out_, input_, state_channel_;
  bool stop_at_end_;
  std::shared_ptr<const selfsim::robot::RobotModel> model_;
  std::unique_ptr<as::SimpleActionGroup> group_;
  mapping::FaceBabbling* babbling_ = nullptr;  // owned by group_'s tuple
  bool finished_ = false;
  selfsim::Required<selfsim::segmentable_actions::MotionPort> port_;
  selfsim::Subscriber<selfsim::mocap::FaceFrame> face_;
  selfsim::Subscriber<selfsim::robot::JointState> state_;
};

}  // namespace

void register_face_babbling(selfsim::PluginRegistrar& registrar);
void register_face_babbling(selfsim::PluginRegistrar& registrar) {
  registrar.add<FaceBabblingComponent>(
      "actions.face_babbling",
      "Face babbling: learns a face map per region while the person imitates, keeping contingent answers");
}
