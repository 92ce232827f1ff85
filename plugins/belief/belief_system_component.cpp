// belief.system: the Belief System as one component. Merges the perception collections
// of each tick into beliefs (core selfsim/belief_system), publishes a BeliefSnapshot on
// `output` every tick, emits belief_created / belief_changed / belief_culled, and shares
// its BeliefSystem (with each belief's history) as a service named after the component.
#include <memory>

#include "selfsim/belief_system/belief_system.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/util/nearest.hpp"

namespace {

namespace bs = selfsim::belief_system;
namespace ps = selfsim::perception_system;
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
  o.move_threshold = p.get_double("move_threshold");
  o.min_match = p.get_double("min_match");
  return o;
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
        ParamSpec::Double("move_threshold", 0.05, "Metres a belief moves before belief_changed reports it")
            .at_least(0.0),
        ParamSpec::Double("min_match", 0.5, "Collections whose best percept match is lower are ignored").range(0, 1)};
  }

  explicit BeliefSystemComponent(const ComponentArgs& args)
      : name_(args.name),
        input_(args.params.get_string("input")),
        output_(args.params.get_string("output")),
        system_(std::make_shared<bs::BeliefSystem>(make_options(args.params), make_metrics(args))) {}

  void configure(selfsim::Setup& setup) override {
    in_ = setup.consume<ps::PerceptCollection>(input_);
    out_ = setup.produce<bs::BeliefSnapshot>(output_);
    setup.provide<bs::BeliefSystem>(system_, name_);
  }

  void tick(selfsim::TickContext& tick) override {
    events_.clear();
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
  }

 private:
  std::string name_;
  std::string input_;
  std::string output_;
  std::shared_ptr<bs::BeliefSystem> system_;
  std::vector<bs::BeliefEvent> events_;
  bs::BeliefSnapshot snapshot_;
  selfsim::Subscriber<ps::PerceptCollection> in_;
  selfsim::Publisher<bs::BeliefSnapshot> out_;
};

}  // namespace

SELFSIM_PLUGIN(belief, "0.1.0") {
  registrar.add<BeliefSystemComponent>(
      "belief.system", "The Belief System: merges percept collections into beliefs with histories; culls stale ones");
}
