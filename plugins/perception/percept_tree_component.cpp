// percept.tree: the Perception System as one component. Builds a percept tree from a
// YAML file (or an inline `tree` parameter) with the core's percept kinds and every kind
// a loaded plugin registered (perception_system::add_percept_kind), pushes every datum of its input
// channels through it, and posts one PerceptCollection per datum.
// Bad input (NaN/Inf, out of range) is dropped and counted, never passed on; a sensor
// that stops delivering is reported stale.
#include <memory>

#include "selfsim/perception_system/datum_check.hpp"
#include "selfsim/perception_system/percept_tree.hpp"
#include "selfsim/perception_system/sensor_watch.hpp"
#include "selfsim/plugin/plugin.hpp"

namespace {

namespace ps = selfsim::perception_system;
using selfsim::ComponentArgs;
using selfsim::ParamSpec;

// The kinds are taken from the registry once, here: a plugin loaded later adds its kinds
// to trees built after it, not to this one.
ps::PerceptTree build_tree(const ComponentArgs& args, const selfsim::Registry& registry) {
  const auto factory = ps::PerceptFactory::with_registered_kinds(registry);
  const std::string& file = args.params.get_string("file");
  const nlohmann::json& inline_tree = args.params.get_json("tree");
  const bool has_inline = !inline_tree.is_null();
  if (file.empty() == !has_inline) {
    throw selfsim::Error("percept.tree '" + args.name + "' needs exactly one of 'file' (a tree YAML) and 'tree'");
  }
  if (!file.empty()) return ps::load_percept_tree(file, factory);
  return ps::build_percept_tree(
      inline_tree, selfsim::SourceLocation{"parameter 'tree' of component '" + args.name + "'", 0, 0}, factory);
}

class PerceptTreeComponent final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    return {
        ParamSpec::Path("file", "", "Percept tree YAML (see plugins/perception/README.md); or give 'tree'"),
        ParamSpec::Json("tree", nullptr, "The tree inline: a list of percept nodes {kind, name, pass, children, ...}"),
        ParamSpec::StringList("inputs", {"percepts"}, "Channels of PerceptDatum events to read"),
        ParamSpec::String("output", "collections",
                          "Channel to post PerceptCollection events on; PerceptionStats on OUTPUT.stats"),
        ParamSpec::Double("stale_after_s", 1.0, "A sensor silent this long gets a sensor_stale event").range(1e-3, 1e6),
        ParamSpec::StringList("sensors", {},
                              "Sensors watched for staleness from the start (others from their first datum)"),
        ParamSpec::Double("max_abs_position", 100.0, "Readings farther than this (metres, any axis) are dropped")
            .at_least(0.0)};
  }

  PerceptTreeComponent(const ComponentArgs& args, const selfsim::Registry& registry)
      : tree_(build_tree(args, registry)),
        inputs_(args.params.get_string_list("inputs")),
        output_(args.params.get_string("output")),
        watch_(args.params.get_double("stale_after_s"), args.params.get_string_list("sensors")) {
    limits_.max_abs_position = args.params.get_double("max_abs_position");
    if (inputs_.empty()) throw selfsim::Error("percept.tree '" + args.name + "' needs at least one input channel");
  }

  void configure(selfsim::Setup& setup) override {
    for (const auto& input : inputs_) in_.push_back(setup.consume<ps::PerceptDatum>(input));
    out_ = setup.produce<ps::PerceptCollection>(output_);
    stats_out_ = setup.produce<ps::PerceptionStats>(output_ + ".stats");
  }

  void tick(selfsim::TickContext& tick) override {
    std::uint64_t dropped_now = 0;
    nlohmann::json reasons = nlohmann::json::object();
    for (const auto& in : in_) {
      for (const ps::PerceptDatum& datum : in.events()) {
        if (auto reason = ps::check_datum(datum, limits_)) {
          ++dropped_now;
          ++stats_.dropped;
          ++stats_.dropped_by_reason[*reason];
          ++stats_.dropped_by_sensor[datum.sensor];
          nlohmann::json& n = reasons[datum.sensor][*reason];
          n = n.is_number() ? n.get<std::uint64_t>() + 1 : std::uint64_t{1};
          continue;
        }
        ++stats_.accepted;
        watch_.note(datum.sensor, datum.t);
        tree_.evaluate(datum, scratch_);
        out_.post(scratch_);
      }
    }
    if (dropped_now > 0) {
      tick.emit("percept_dropped", {{"count", dropped_now}, {"total", stats_.dropped}, {"reasons", reasons}});
    }
    for (const auto& change : watch_.check(tick.t())) {
      tick.emit(change.stale ? "sensor_stale" : "sensor_recovered",
                {{"sensor", change.sensor}, {"last_seen", change.last_seen}, {"timeout_s", watch_.timeout()}});
    }
    stats_.stale_sensors = watch_.stale_sensors();
    stats_out_.publish(stats_);
  }

 private:
  ps::PerceptTree tree_;
  std::vector<std::string> inputs_;
  std::string output_;
  ps::SensorWatch watch_;
  ps::DatumLimits limits_;
  ps::PerceptionStats stats_;
  ps::PerceptCollection scratch_;
  std::vector<selfsim::Subscriber<ps::PerceptDatum>> in_;
  selfsim::Publisher<ps::PerceptCollection> out_;
  selfsim::Publisher<ps::PerceptionStats> stats_out_;
};

}  // namespace

SELFSIM_PLUGIN(perception, "0.1.0") {
  registrar.add<PerceptTreeComponent>(
      "percept.tree",
      "The Perception System: a tree of percepts (kinds visual, mocap, face, auditory, modality, object_class, "
      "colour, lit, position, hand, and every percept kind a loaded plugin registers) read from YAML; one "
      "PerceptCollection per datum");
}
