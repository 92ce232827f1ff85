// belief.system: the Belief System as one component. Merges the perception collections
// of each tick into beliefs (core selfsim/belief_system), publishes a BeliefSnapshot on
// `output` every tick, emits belief_created / belief_changed / belief_culled, and shares
// its BeliefSystem (with each belief's history) as a service named after the component.
// With world_view it also shares the run's segmentable_actions::WorldView: a
// BeliefWorldView of its beliefs (with the task knowledge's classes and relations, and a
// history), whose human agent is the person's mapped right hand when human_effectors
// names a channel.
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "selfsim/belief_system/belief_system.hpp"
#include "selfsim/belief_system/belief_world_view.hpp"
#include "selfsim/belief_system/human_frame.hpp"
#include "selfsim/belief_system/task_knowledge.hpp"
#include "selfsim/mapping/other_body.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/util/nearest.hpp"

namespace {

namespace bs = selfsim::belief_system;
namespace ps = selfsim::perception_system;
namespace sa = selfsim::segmentable_actions;
using selfsim::ComponentArgs;
using selfsim::ParamSpec;

std::vector<std::unique_ptr<bs::MergeMetric>> make_metrics(const ComponentArgs& args) {
  static const std::vector<std::string> known = {"distance", "type", "id_hint"};
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const auto& pair : args.params.get_string_list("compatible_classes")) {
    const auto colon = pair.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == pair.size()) {
      throw selfsim::Error("belief.system '" + args.name + "': compatible_classes entry '" + pair +
                           "' must be CLASS:CLASS, e.g. button:lock");
    }
    pairs.emplace_back(pair.substr(0, colon), pair.substr(colon + 1));
  }
  std::vector<std::unique_ptr<bs::MergeMetric>> out;
  for (const auto& name : args.params.get_string_list("metrics")) {
    if (name == "distance")
      out.push_back(std::make_unique<bs::DistanceMetric>(args.params.get_double("max_distance")));
    else if (name == "type")
      out.push_back(std::make_unique<bs::TypeCompatibilityMetric>(pairs));
    else if (name == "id_hint")
      out.push_back(std::make_unique<bs::IdHintMetric>());
    else {
      std::string message = "belief.system '" + args.name + "': unknown merge metric '" + name + "'";
      if (auto near = selfsim::nearest_name(name, known))
        message += "; did you mean '" + *near + "'?";
      else
        message += "; metrics are distance, type, id_hint";
      throw selfsim::Error(message);
    }
  }
  return out;
}

bs::BeliefSystemOptions make_options(const selfsim::Params& p) {
  bs::BeliefSystemOptions o;
  o.cull_after_s = p.get_double("cull_after_s");
  o.history = static_cast<std::size_t>(p.get_int("history"));
  o.state_history_s = p.get_double("state_history_s");
  o.move_threshold = p.get_double("move_threshold");
  o.min_match = p.get_double("min_match");
  o.occlusion_radius = p.get_double("occlusion_radius");
  return o;
}

nlohmann::json default_human_frame() { return {{"position", {1.2, 0.0, 0.0}}, {"yaw", std::numbers::pi}}; }

bs::HumanFrame human_frame_from(const nlohmann::json& j, const std::string& component) {
  const std::string what = "belief.system '" + component + "': human_frame";
  if (!j.is_object()) throw selfsim::Error(what + " must be a mapping {position: [x, y, z], yaw: radians}");
  bs::HumanFrame frame;
  for (const auto& [key, value] : j.items()) {
    if (key == "position") {
      if (!value.is_array() || value.size() != 3 ||
          !std::all_of(value.begin(), value.end(), [](const auto& v) { return v.is_number(); })) {
        throw selfsim::Error(what + ": 'position' must be three numbers [x, y, z] (metres)");
      }
      frame.position = Eigen::Vector3d(value[0].get<double>(), value[1].get<double>(), value[2].get<double>());
    } else if (key == "yaw") {
      if (!value.is_number()) throw selfsim::Error(what + ": 'yaw' must be a number (radians)");
      frame.yaw = value.get<double>();
    } else {
      std::string sentence = what + " has an unknown key '" + key + "'";
      if (auto near = selfsim::nearest_name(key, {"position", "yaw"})) sentence += " (did you mean '" + *near + "'?)";
      throw selfsim::Error(sentence + "; its keys are position and yaw");
    }
  }
  if (!frame.position.allFinite() || !std::isfinite(frame.yaw)) {
    throw selfsim::Error(what + " must be finite numbers");
  }
  return frame;
}

std::shared_ptr<const bs::TaskKnowledge> task_from(const std::string& path) {
  if (path.empty()) return nullptr;
  return std::make_shared<const bs::TaskKnowledge>(bs::load_task_knowledge(path));
}

nlohmann::json state_json(const bs::BeliefState& s) {
  nlohmann::json j = {{"id", s.id}, {"class", s.object_class}, {"updates", s.updates}};
  if (s.position) j["position"] = {(*s.position)[0], (*s.position)[1], (*s.position)[2]};
  if (!s.colour_name.empty()) j["colour"] = s.colour_name;
  if (s.lit) j["lit"] = *s.lit;
  if (!s.agent.empty()) j["agent"] = s.agent;
  return j;
}

class BeliefSystemComponent final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    return {
        ParamSpec::String("input", "collections", "Channel of PerceptCollection events (from percept.tree)"),
        ParamSpec::String("output", "beliefs", "Channel to publish the BeliefSnapshot on, every tick"),
        ParamSpec::StringList("metrics", {"distance", "type", "id_hint"}, "Merge metrics: distance, type, id_hint"),
        ParamSpec::Double("max_distance", 0.15, "Distance metric: farther readings never merge (metres)")
            .range(1e-6, 1e6),
        ParamSpec::StringList("compatible_classes", {}, "Type metric: pairs of distinct classes that may merge, A:B"),
        ParamSpec::Double("cull_after_s", 1.0, "A belief not updated this long is culled").range(1e-6, 1e6),
        ParamSpec::Int("history", 64, "Collections kept per belief (ring buffer)").range(1, 1e6),
        ParamSpec::Double("state_history_s", 30.0,
                          "Seconds of each belief's merged state kept, to answer what it was at a past time")
            .range(3.0, 1e6),
        ParamSpec::Double("move_threshold", 0.05, "Metres a belief moves before belief_changed reports it")
            .at_least(0.0),
        ParamSpec::Double("min_match", 0.5, "Collections whose best percept match is lower are ignored").range(0, 1),
        ParamSpec::Double("occlusion_radius", 0.12,
                          "A belief within this many metres (x, y) of a hand is covered: not culled while covered")
            .range(0, 10),
        ParamSpec::Bool("world_view", false,
                        "Also share the run's segmentable_actions::WorldView (unnamed): the world as believed"),
        ParamSpec::Path("task_knowledge", "",
                        "world_view: the task knowledge file (configs/task/*.yaml): classes and locks by colour "
                        "(\"\": none)"),
        ParamSpec::Double("history_s", 10.0, "world_view: seconds of the past the view answers at(t) from")
            .range(0, 1e6),
        ParamSpec::String("human_effectors", "",
                          "Channel of mapping::OtherEffectors: the person's hands, whose right one is the human's "
                          "hand and both cover beliefs (\"\": the human's hand is a hand belief)"),
        ParamSpec::Json("human_frame", default_human_frame(),
                        "Where the person stands from the robot's base: {position: [x, y, z], yaw: radians}; "
                        "places the mapped effectors and is the human's base"),
        ParamSpec::Double("human_reach", 0.6, "world_view: how far (m) the human reaches from its base").range(0, 10)};
  }

  explicit BeliefSystemComponent(const ComponentArgs& args)
      : name_(args.name),
        input_(args.params.get_string("input")),
        output_(args.params.get_string("output")),
        effectors_channel_(args.params.get_string("human_effectors")),
        frame_(human_frame_from(args.params.get_json("human_frame"), args.name)),
        cull_after_s_(args.params.get_double("cull_after_s")),
        system_(std::make_shared<bs::BeliefSystem>(make_options(args.params), make_metrics(args))) {
    // Read even without world_view, so that a mistake in the file is never silent.
    auto task = task_from(args.params.get_string("task_knowledge"));
    if (args.params.get_bool("world_view")) {
      bs::BeliefWorldViewOptions o;
      o.human.base = frame_.position;
      o.human.reach = args.params.get_double("human_reach");
      o.history_s = args.params.get_double("history_s");
      o.task = std::move(task);
      view_ = std::make_shared<bs::BeliefWorldView>(std::move(o));
    }
  }

  void configure(selfsim::Setup& setup) override {
    in_ = setup.consume<ps::PerceptCollection>(input_);
    out_ = setup.produce<bs::BeliefSnapshot>(output_);
    if (!effectors_channel_.empty()) effectors_ = setup.consume<selfsim::mapping::OtherEffectors>(effectors_channel_);
    setup.provide<bs::BeliefSystem>(system_, name_);
    if (view_) {
      try {
        setup.provide<sa::WorldView>(view_);
      } catch (const selfsim::Error&) {
        throw selfsim::Error("belief.system '" + name_ +
                             "' cannot share its world view: another component already shares the "
                             "segmentable_actions::WorldView; set world_view: false on one of them");
      }
    }
  }

  void tick(selfsim::TickContext& tick) override {
    events_.clear();
    const std::optional<sa::AgentState> human = perceived_human(tick.t());
    system_->update(in_.events(), tick.t(), events_);
    for (const auto& e : events_) {
      nlohmann::json payload = state_json(e.state);
      switch (e.kind) {
        case bs::BeliefEvent::Kind::Created:
          tick.emit("belief_created", std::move(payload));
          break;
        case bs::BeliefEvent::Kind::Changed:
          payload["changed"] = e.changed;
          tick.emit("belief_changed", std::move(payload));
          break;
        case bs::BeliefEvent::Kind::Culled:
          payload["last_updated"] = e.state.updated_t;
          tick.emit("belief_culled", std::move(payload));
          break;
      }
    }
    system_->snapshot(tick.t(), snapshot_);
    out_.publish(snapshot_);
    if (view_) view_->update(snapshot_, human);
  }

 private:
  // The person from the mapped effectors, placed by human_frame, when they are fresh (a new
  // value within the last cull_after_s); their hands become the belief system's occluders.
  std::optional<sa::AgentState> perceived_human(double now) {
    if (!effectors_.valid() || !effectors_.has_value()) return std::nullopt;
    if (effectors_.version() != effectors_version_) {
      effectors_version_ = effectors_.version();
      effectors_seen_t_ = now;
    }
    const selfsim::mapping::OtherEffectors& e = *effectors_.latest();
    const Eigen::Vector3d right = frame_.to_world(e.right_hand);
    const Eigen::Vector3d left = frame_.to_world(e.left_hand);
    if (now - effectors_seen_t_ > cull_after_s_ || !right.allFinite()) {
      system_->set_occluders({});
      return std::nullopt;
    }
    system_->set_occluders({right, left});
    if (!view_) return std::nullopt;
    sa::AgentState a = view_->options().human;
    a.hand = right;
    return a;
  }

  std::string name_;
  std::string input_;
  std::string output_;
  std::string effectors_channel_;
  bs::HumanFrame frame_;
  double cull_after_s_;
  std::shared_ptr<bs::BeliefSystem> system_;
  std::shared_ptr<bs::BeliefWorldView> view_;
  selfsim::Subscriber<selfsim::mapping::OtherEffectors> effectors_;
  std::uint64_t effectors_version_ = 0;
  double effectors_seen_t_ = 0.0;
  std::vector<bs::BeliefEvent> events_;
  bs::BeliefSnapshot snapshot_;
  selfsim::Subscriber<ps::PerceptCollection> in_;
  selfsim::Publisher<bs::BeliefSnapshot> out_;
};

}  // namespace

SELFSIM_PLUGIN(belief, "0.1.0") {
  registrar.add<BeliefSystemComponent>(
      "belief.system",
      "The Belief System: merges percept collections into beliefs with histories; culls stale ones; with "
      "world_view, shares the world as believed with the action libraries");
}
