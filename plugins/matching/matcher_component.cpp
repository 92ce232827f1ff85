// matcher.movement_axis and matcher.dtw (stage match): which of the robot's own movements the
// person is performing. Each follows a segmenter's chunks (`input`, segmentation::MotionChunk
// events) with a matching::Recognizer, against the robot's own movements built once from
// the run's pose graph (the PoseGraphService motor.pose_graph shares) and cut with the
// segmenter's own options (the PauseOptions it shares under its output channel's name).
// Decisions go out on `output` (a matching::ChunkVerdict) and as events.
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "selfsim/matching/recognizer.hpp"
#include "selfsim/motor_system/pose_graph_service.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/segmentation/pause_segmenter.hpp"

// The cache is a service (Services::get), matched by its type's name across plugins: it is
// declared in a named namespace, so that no other plugin's type can share its name.
namespace selfsim::matching_plugin {

// The robot's own movements, built once per pose graph and options for every matcher of a
// run (a run comparing two matchers builds them once).
class OwnMovementsCache {
 public:
  std::shared_ptr<const matching::OwnMovements> get(const selfsim::motor_system::PoseGraphService& service,
                                                    const matching::OwnMovementOptions& options) {
    std::ostringstream key;
    key << service.graph.get() << '|' << options.rate_hz << '|' << options.speed << '|' << options.blend_samples << '|'
        << options.max_run << '|' << options.cut_pause_s << '|' << options.links.right_hand << '|'
        << options.links.left_hand << '|' << options.links.head << '|' << options.segmenter.min_speed << '|'
        << options.segmenter.window_s << '|' << options.segmenter.start_s << '|' << options.segmenter.min_extent;
    for (const auto& m : options.movements) key << "|+" << m;
    for (const auto& m : options.exclude) key << "|-" << m;
    std::lock_guard lock(mutex_);
    auto& entry = built_[key.str()];
    if (!entry) {
      entry = std::make_shared<const matching::OwnMovements>(
          matching::OwnMovements::build(*service.graph, service.model, options));
    }
    return entry;
  }

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const matching::OwnMovements>> built_;
};

}  // namespace selfsim::matching_plugin

namespace {

namespace matching = selfsim::matching;
namespace seg = selfsim::segmentation;
using selfsim::ComponentArgs;
using selfsim::ParamSpec;
using selfsim::matching_plugin::OwnMovementsCache;

nlohmann::json parameters_json(const selfsim::motor_system::PoseParameters& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : p) j[k] = v;
  return j;
}

nlohmann::json verdict_json(const matching::ChunkVerdict& v, const std::string& matcher) {
  return {{"chunk", v.chunk},
          {"matcher", matcher},
          {"movement", v.movement},
          {"parameters", parameters_json(v.parameters)},
          {"part", v.part},
          {"last_part", v.last_part},
          {"parts", v.parts},
          {"votes", v.votes},
          {"observations", v.observations},
          {"margin", v.margin},
          {"score", v.score},
          {"start", v.start},
          {"decided_at", v.decided_at},
          {"fraction_seen", v.fraction_seen}};
}

template <bool kAxis>
class MatcherComponent final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    const matching::OwnMovementOptions own;
    const matching::MatcherOptions m;
    std::vector<ParamSpec> p{
        ParamSpec::String("input", "human.motion", "Channel of the segmenter's chunks (MotionChunk)"),
        ParamSpec::String("output", "human.recognition", "Channel the decisions go out on (ChunkVerdict)"),
        ParamSpec::StringList("movements", {}, "The robot's movements to recognise ([]: every one but `exclude`)"),
        ParamSpec::StringList("exclude", own.exclude,
                              "Movements left out when `movements` is empty (a trailing * matches a prefix)"),
        ParamSpec::Int("blend_samples", static_cast<std::int64_t>(own.blend_samples),
                       "Grid points per blend parameter of a blended movement")
            .range(2, 50),
        ParamSpec::Int("max_run", static_cast<std::int64_t>(own.max_run),
                       "Longest run of consecutive parts of a movement made a model")
            .range(1, 100),
        ParamSpec::Double("cut_pause_s", own.cut_pause_s, "The robot's own trajectories are cut at stops this long (s)")
            .range(1e-3, 10.0),
        ParamSpec::Double("rate_hz", own.rate_hz, "Samples per second of the robot's own trajectories")
            .range(1.0, 10000.0),
        ParamSpec::String("right_hand_link", "right_hand", "The robot's link for the right hand (as the body map's)"),
        ParamSpec::String("left_hand_link", "left_hand", "The robot's link for the left hand (as the body map's)"),
        ParamSpec::String("head_link", "head", "The robot's link for the head (as the body map's)")};
    if constexpr (kAxis) {
      p.push_back(ParamSpec::Int("min_observations", static_cast<std::int64_t>(m.min_observations),
                                 "Observations before a majority declares a match")
                      .range(1, 1e6));
      p.push_back(
          ParamSpec::Double("majority", m.majority, "Share of the votes that declares a match").range(0.501, 1.0));
      p.push_back(ParamSpec::Double("max_distance", m.max_distance,
                                    "A chunk farther than this (m) from every model votes \"none\"")
                      .range(0.0, 1e6));
    } else {
      p.push_back(ParamSpec::Int("template_points", static_cast<std::int64_t>(m.template_points),
                                 "Points each of the robot's trajectories is resampled to")
                      .range(3, 1000));
      p.push_back(
          ParamSpec::Double("confidence", m.confidence, "Posterior that declares a match early").range(0.501, 0.9999));
      p.push_back(ParamSpec::Double("cost_scale", m.cost_scale, "Temperature of the posterior (m)").range(1e-6, 10.0));
      p.push_back(ParamSpec::Double("unknown_cost", m.unknown_cost, "Score of \"not one of mine\" (m of mean distance)")
                      .range(1e-6, 10.0));
      p.push_back(ParamSpec::Int("min_observations", static_cast<std::int64_t>(m.min_dtw_observations),
                                 "Observations before an early decision")
                      .range(1, 1e6));
      p.push_back(
          ParamSpec::Double("beam", m.beam, "Models this much (m) worse than the best are dropped").range(1e-6, 10.0));
      p.push_back(ParamSpec::Double("place_tolerance", m.place_tolerance,
                                    "How far (m) a position may be off a model's before it costs")
                      .range(0.0, 10.0));
      p.push_back(ParamSpec::Double("place_weight", m.place_weight, "Weight of the position beyond place_tolerance")
                      .range(0.0, 100.0));
      p.push_back(ParamSpec::Double("idle_weight", m.idle_weight,
                                    "Weight of an effector the model hardly moves (1: as the one it moves most)")
                      .range(0.0, 1.0));
    }
    return p;
  }

  explicit MatcherComponent(const ComponentArgs& args)
      : args_(args), input_(args.params.get_string("input")), output_(args.params.get_string("output")) {
    own_.movements = args.params.get_string_list("movements");
    own_.exclude = args.params.get_string_list("exclude");
    own_.blend_samples = static_cast<std::size_t>(args.params.get_int("blend_samples"));
    own_.max_run = static_cast<std::size_t>(args.params.get_int("max_run"));
    own_.cut_pause_s = args.params.get_double("cut_pause_s");
    own_.rate_hz = args.params.get_double("rate_hz");
    own_.links = {args.params.get_string("right_hand_link"), args.params.get_string("left_hand_link"),
                  args.params.get_string("head_link")};
    if constexpr (kAxis) {
      options_.min_observations = static_cast<std::size_t>(args.params.get_int("min_observations"));
      options_.majority = args.params.get_double("majority");
      options_.max_distance = args.params.get_double("max_distance");
    } else {
      options_.template_points = static_cast<std::size_t>(args.params.get_int("template_points"));
      options_.confidence = args.params.get_double("confidence");
      options_.cost_scale = args.params.get_double("cost_scale");
      options_.unknown_cost = args.params.get_double("unknown_cost");
      options_.min_dtw_observations = static_cast<std::size_t>(args.params.get_int("min_observations"));
      options_.beam = args.params.get_double("beam");
      options_.place_tolerance = args.params.get_double("place_tolerance");
      options_.place_weight = args.params.get_double("place_weight");
      options_.idle_weight = args.params.get_double("idle_weight");
    }
  }

  void configure(selfsim::Setup& setup) override {
    in_ = setup.consume<seg::MotionChunk>(input_);
    out_ = setup.produce<matching::ChunkVerdict>(output_);
    graph_ = setup.require<selfsim::motor_system::PoseGraphService>();
    segmenter_ = setup.require<seg::PauseOptions>(input_);
    cache_ = setup.services().get<OwnMovementsCache>();
  }

  void start() override {
    const auto graph = graph_.get();
    own_.segmenter = *segmenter_.get();
    own_.speed = graph->speed;
    try {
      auto movements = cache_->get(*graph, own_);
      recognizer_ = std::make_unique<matching::Recognizer>(
          matching::make_matcher(kAxis ? "movement_axis" : "dtw", movements, options_));
      if (movements->parts().empty()) {
        throw selfsim::Error("none of the pose graph's movements moves the robot's hands or head");
      }
    } catch (const selfsim::Error& e) {
      throw selfsim::Error(args_.type + " '" + args_.name + "' with the pose graph " + graph->file + ": " + e.what());
    }
  }

  void tick(selfsim::TickContext& tick) override {
    for (const auto& chunk : in_.events()) {
      const auto step = recognizer_->follow(chunk, chunk.end);
      if (step.began) leader_.reset(), leader_known_ = false;
      if (step.observed && !step.state.decided) candidate(tick, chunk, step.state);
      if (step.decided) decide(tick, *step.decided);
      if (step.verdict) end(tick, *step.verdict);
    }
  }

 private:
  [[nodiscard]] std::string kind() const { return kAxis ? "movement_axis" : "dtw"; }

  // motion_candidate when the movement leading changes.
  void candidate(selfsim::TickContext& tick, const seg::MotionChunk& chunk, const matching::MatchState& state) {
    std::optional<std::string> leader;
    if (state.candidate) leader = recognizer_->matcher().repertoire().parts()[*state.candidate].movement;
    if (leader_known_ && leader == leader_) return;
    leader_ = leader;
    leader_known_ = true;
    tick.emit("motion_candidate", {{"chunk", chunk.id},
                                   {"matcher", kind()},
                                   {"movement", leader ? nlohmann::json(*leader) : nlohmann::json(nullptr)},
                                   {"observations", state.observations},
                                   {"votes", state.votes},
                                   {"score", state.score}});
  }

  void decide(selfsim::TickContext& tick, const matching::ChunkVerdict& v) {
    decided_ = true;
    if (!v.model) return;
    out_.publish(v);
    out_.post(v);
    tick.emit("motion_recognized", verdict_json(v, kind()));
  }

  void end(selfsim::TickContext& tick, const matching::ChunkVerdict& v) {
    if (!decided_) {
      if (v.model) {
        decide(tick, v);
      } else {
        out_.publish(v);
        out_.post(v);
        tick.emit("motion_unknown", {{"chunk", v.chunk},
                                     {"matcher", kind()},
                                     {"start", v.start},
                                     {"end", v.end},
                                     {"observations", v.observations},
                                     {"votes", v.votes},
                                     {"margin", v.margin}});
      }
    }
    tick.emit("motion_judged",
              {{"chunk", v.chunk},
               {"matcher", kind()},
               {"start", v.start},
               {"end", v.end},
               {"decided", v.movement.empty() ? nlohmann::json(nullptr) : nlohmann::json(v.movement)},
               {"final", v.final_movement.empty() ? nlohmann::json(nullptr) : nlohmann::json(v.final_movement)}});
    decided_ = false;
  }

  ComponentArgs args_;
  std::string input_, output_;
  matching::OwnMovementOptions own_;
  matching::MatcherOptions options_;
  selfsim::Subscriber<seg::MotionChunk> in_;
  selfsim::Publisher<matching::ChunkVerdict> out_;
  selfsim::Required<selfsim::motor_system::PoseGraphService> graph_;
  selfsim::Required<seg::PauseOptions> segmenter_;
  std::shared_ptr<OwnMovementsCache> cache_;
  std::unique_ptr<matching::Recognizer> recognizer_;
  std::optional<std::string> leader_;
  bool leader_known_ = false;
  bool decided_ = false;
};

}  // namespace

SELFSIM_PLUGIN(matching, "0.1.0") {
  registrar.add<MatcherComponent<true>>(
      "matcher.movement_axis",
      "The thesis's matcher: Movement Axis Models, a vote per tick, a 2/3 majority (thesis 3.2.5)");
  registrar.add<MatcherComponent<false>>(
      "matcher.dtw", "Open-end dynamic time warping with a posterior over the robot's movements, deciding early");
}
