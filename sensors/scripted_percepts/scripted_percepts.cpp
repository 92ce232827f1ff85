// sensor.scripted_percepts: a test sensor that plays a small YAML scenario of objects
// (positions, classes, colours, lit changes at times), with gaps in which it delivers
// nothing (to go stale) and one-tick glitches (NaN or out-of-range readings), posting
// one PerceptDatum per visible object per tick. Deterministic; optional seeded noise.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <random>

#include "selfsim/perception_system/percept_datum.hpp"
#include "selfsim/plugin/plugin.hpp"

namespace {

namespace ps = selfsim::perception_system;
using selfsim::ComponentArgs;
using selfsim::InputError;
using selfsim::ParamSpec;
using selfsim::SourceLocation;

// A partial reading: what a change or a glitch sets.
struct Fields {
  std::optional<Eigen::Vector3d> position;
  std::optional<ps::Hsv> colour;
  std::optional<bool> lit;
  std::optional<std::string> object_class;
  std::optional<double> confidence;
  std::optional<bool> visible;
};

struct Object {
  std::string id;
  ps::PerceptDatum datum;
  double from = 0.0;
  double until = std::numeric_limits<double>::infinity();
  bool visible = true;
};

struct Timed {
  double t = 0.0;
  std::size_t object = 0;
  Fields fields;
  bool done = false;
};

class Scenario {
 public:
  explicit Scenario(const std::string& path) : file_(path) {
    YAML::Node root;
    try {
      root = YAML::LoadFile(path);
    } catch (const YAML::BadFile&) {
      throw InputError(SourceLocation{path, 0, 0}, "scenario file cannot be read");
    } catch (const YAML::Exception& e) {
      throw InputError(at(e.mark), "is not valid YAML: " + e.msg);
    }
    try {
      if (!root.IsMap()) throw InputError(at(root.Mark()), "a scenario is a mapping with 'objects'");
      for (const auto& kv : root) {
        const auto key = kv.first.as<std::string>();
        if (key != "objects" && key != "changes" && key != "glitches" && key != "gaps") {
          throw InputError(at(kv.first.Mark()), "unknown key '" + key + "'; expected objects, changes, glitches, gaps");
        }
      }
      for (const auto& o : root["objects"]) objects.push_back(object(o));
      for (const auto& c : root["changes"]) changes.push_back(timed(c));
      for (const auto& g : root["glitches"]) glitches.push_back(timed(g));
      for (const auto& g : root["gaps"]) gaps.emplace_back(number(g, "from"), number(g, "until"));
    } catch (const YAML::Exception& e) {
      throw InputError(at(e.mark), e.msg);
    }
  }

  std::vector<Object> objects;
  std::vector<Timed> changes;   // persistent, applied in order once their time comes
  std::vector<Timed> glitches;  // one reading each, then the object reads normally again
  std::vector<std::pair<double, double>> gaps;

 private:
  SourceLocation at(const YAML::Mark& m) const {
    return SourceLocation{file_, m.is_null() ? 0 : m.line + 1, m.is_null() ? 0 : m.column + 1};
  }
  double number(const YAML::Node& n, const char* key) const {
    if (!n[key]) throw InputError(at(n.Mark()), std::string("needs '") + key + "'");
    return n[key].as<double>();
  }
  Eigen::Vector3d vec(const YAML::Node& n, std::size_t size = 3) const {
    if (!n.IsSequence() || n.size() != size) {
      throw InputError(at(n.Mark()), "must be a list of " + std::to_string(size) + " numbers");
    }
    Eigen::Vector3d v;
    for (std::size_t i = 0; i < size; ++i) v[static_cast<Eigen::Index>(i)] = n[i].as<double>();
    return v;
  }
  Fields fields(const YAML::Node& n) const {
    Fields f;
    if (n["position"]) f.position = vec(n["position"]);
    if (n["colour"]) {
      const Eigen::Vector3d hsv = vec(n["colour"]);
      f.colour = ps::Hsv{hsv[0], hsv[1], hsv[2]};
    }
    if (n["lit"]) f.lit = n["lit"].as<bool>();
    if (n["class"]) f.object_class = n["class"].as<std::string>();
    if (n["confidence"]) f.confidence = n["confidence"].as<double>();
    if (n["visible"]) f.visible = n["visible"].as<bool>();
    return f;
  }
  std::size_t object_index(const YAML::Node& n) const {
    const auto id = n["object"] ? n["object"].as<std::string>() : std::string();
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (objects[i].id == id) return i;
    }
    throw InputError(at(n.Mark()), "names no object of the scenario ('" + id + "')");
  }
  Timed timed(const YAML::Node& n) const { return Timed{number(n, "t"), object_index(n), fields(n), false}; }
  Object object(const YAML::Node& n) const {
    Object o;
    if (!n["id"]) throw InputError(at(n.Mark()), "an object needs an 'id'");
    o.id = n["id"].as<std::string>();
    o.datum.id_hint = o.id;
    if (n["modality"]) {
      auto m = ps::modality_from_string(n["modality"].as<std::string>());
      if (!m)
        throw InputError(at(n["modality"].Mark()), "unknown modality; modalities are visual, mocap, face, auditory");
      o.datum.modality = *m;
    }
    if (n["from"]) o.from = n["from"].as<double>();
    if (n["until"]) o.until = n["until"].as<double>();
    apply(o, fields(n));
    return o;
  }

 public:
  static void apply(Object& o, const Fields& f) {
    if (f.position) o.datum.position = f.position;
    if (f.colour) o.datum.colour = f.colour;
    if (f.lit) o.datum.lit = f.lit;
    if (f.object_class) o.datum.object_class = *f.object_class;
    if (f.confidence) o.datum.confidence = *f.confidence;
    if (f.visible) o.visible = *f.visible;
  }

 private:
  std::string file_;
};

class ScriptedPercepts final : public selfsim::Component {
 public:
  explicit ScriptedPercepts(const ComponentArgs& args)
      : name_(args.name),
        channel_(args.params.get_string("channel")),
        scenario_(args.params.get_string("scenario")),
        noise_(0.0, args.params.get_double("noise")),
        noisy_(args.params.get_double("noise") > 0.0),
        rng_(args.seed) {
    for (auto& o : scenario_.objects) o.datum.sensor = name_;
  }

  void configure(selfsim::Setup& setup) override { out_ = setup.produce<ps::PerceptDatum>(channel_); }

  void tick(selfsim::TickContext& tick) override {
    const double t = tick.t();
    for (auto& c : scenario_.changes) {
      if (!c.done && c.t <= t) {
        Scenario::apply(scenario_.objects[c.object], c.fields);
        c.done = true;
      }
    }
    for (const auto& [from, until] : scenario_.gaps) {
      if (t >= from && t < until) return;
    }
    for (std::size_t i = 0; i < scenario_.objects.size(); ++i) {
      const Object& o = scenario_.objects[i];
      if (!o.visible || t < o.from || t >= o.until) continue;
      ps::PerceptDatum datum = o.datum;
      datum.t = t;
      if (noisy_ && datum.position) {
        for (int k = 0; k < 3; ++k) (*datum.position)[k] += noise_(rng_);
      }
      for (auto& g : scenario_.glitches) {
        if (!g.done && g.object == i && g.t <= t) {
          Object glitched{o.id, datum, o.from, o.until, true};
          Scenario::apply(glitched, g.fields);
          datum = glitched.datum;
          g.done = true;
        }
      }
      out_.post(std::move(datum));
    }
  }

 private:
  std::string name_;
  std::string channel_;
  Scenario scenario_;
  std::normal_distribution<double> noise_;
  bool noisy_;
  std::mt19937_64 rng_;
  selfsim::Publisher<ps::PerceptDatum> out_;
};

}  // namespace

SELFSIM_PLUGIN(scripted_percepts, "0.1.0") {
  registrar.add<ScriptedPercepts>(
      "sensor.scripted_percepts",
      "Plays a YAML scenario of objects (changes at times, gaps, NaN glitches) as PerceptDatum events",
      {ParamSpec::Path("scenario", "", "The scenario YAML (see sensors/scripted_percepts/README.md)").required(),
       ParamSpec::String("channel", "percepts", "Channel to post PerceptDatum events on"),
       ParamSpec::Double("noise", 0.0, "Standard deviation of seeded Gaussian noise on positions (metres)")
           .at_least(0.0)});
}
