// A test plugin for percept.tree with a percept kind from a plugin: percept.pressure (the
// kind), sensor.pressure_pad (posts one PerceptDatum per tick with a scripted pressure
// reading) and belief.collection_probe (emits one `collection_seen` event per
// PerceptCollection it reads, with every percept's match and the extracted values).
#include <algorithm>
#include <memory>
#include <string>

#include "selfsim/perception_system/percept_datum.hpp"
#include "selfsim/perception_system/percept_kind.hpp"
#include "selfsim/plugin/plugin.hpp"

namespace {

namespace ps = selfsim::perception_system;
using selfsim::ComponentArgs;
using selfsim::ParamSpec;

// The datum's value "pressure" over `full`, clamped to [0, 1]; extracts the value.
class PressurePercept final : public ps::Percept {
 public:
  PressurePercept(std::string name, double full) : Percept(std::move(name)), full_(full) {}

  [[nodiscard]] double evaluate(const ps::PerceptDatum& datum, ps::PerceptCollection& out) const override {
    auto it = datum.values.find("pressure");
    if (it == datum.values.end()) return 0.0;
    out.values["pressure"] = it->second;
    return std::clamp(it->second / full_, 0.0, 1.0);
  }

 private:
  double full_;
};

class PressurePad final : public selfsim::Component {
 public:
  explicit PressurePad(const ComponentArgs& args)
      : name_(args.name), channel_(args.params.get_string("channel")), readings_(args.params.get_json("readings")) {
    const bool numbers = readings_.is_array() && std::all_of(readings_.begin(), readings_.end(),
                                                             [](const nlohmann::json& r) { return r.is_number(); });
    if (!numbers) throw selfsim::Error("sensor.pressure_pad '" + name_ + "' needs 'readings' as a list of numbers");
  }
  void configure(selfsim::Setup& setup) override { out_ = setup.produce<ps::PerceptDatum>(channel_); }
  void tick(selfsim::TickContext& tick) override {
    if (tick.index() >= readings_.size()) return;
    ps::PerceptDatum datum;
    datum.modality = ps::Modality::Other;
    datum.sensor = name_;
    datum.t = tick.t();
    datum.object_class = "pad";
    datum.values["pressure"] = readings_[tick.index()].get<double>();
    out_.post(std::move(datum));
  }

 private:
  std::string name_;
  std::string channel_;
  nlohmann::json readings_;
  selfsim::Publisher<ps::PerceptDatum> out_;
};

class CollectionProbe final : public selfsim::Component {
 public:
  explicit CollectionProbe(const ComponentArgs& args) : input_(args.params.get_string("input")) {}
  void configure(selfsim::Setup& setup) override { in_ = setup.consume<ps::PerceptCollection>(input_); }
  void tick(selfsim::TickContext& tick) override {
    for (const ps::PerceptCollection& c : in_.events()) {
      nlohmann::json matches = nlohmann::json::object();
      for (const auto& e : c.evaluations) matches[e.percept] = e.match;
      nlohmann::json values = nlohmann::json::object();
      for (const auto& [name, value] : c.values) values[name] = value;
      tick.emit("collection_seen", {{"sensor", c.sensor}, {"matches", matches}, {"values", values}});
    }
  }

 private:
  std::string input_;
  selfsim::Subscriber<ps::PerceptCollection> in_;
};

}  // namespace

SELFSIM_PLUGIN(perception_test_pressure, "1.0.0") {
  selfsim::perception_system::add_percept_kind(registrar, "percept.pressure",
                                               "pad pressure over a full scale {full: newtons > 0, default 10}",
                                               [](const std::string& name, const ps::PerceptParams& p) {
                                                 const double full = p.number("full", 10.0);
                                                 if (full <= 0.0) p.fail("full", "'full' must be > 0");
                                                 return std::make_unique<PressurePercept>(name, full);
                                               });
  registrar.add<PressurePad>(
      "sensor.pressure_pad", "One PerceptDatum per tick with the next scripted pressure reading",
      {ParamSpec::Json("readings", nlohmann::json::array(), "Pressure readings (newtons), one per tick"),
       ParamSpec::String("channel", "percepts", "Channel to post PerceptDatum events on")});
  registrar.add<CollectionProbe>("belief.collection_probe", "Emits collection_seen for each PerceptCollection",
                                 {ParamSpec::String("input", "collections", "Channel of PerceptCollection events")});
}
