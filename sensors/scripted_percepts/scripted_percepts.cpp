// sensor.scripted_percepts: a test sensor that plays a small YAML scenario of objects
// (positions, classes, colours, lit changes at times), with gaps in which it delivers
// nothing (to go stale) and one-tick glitches (NaN or out-of-range readings), posting
// one PerceptDatum per visible object per tick. Deterministic; optional seeded noise.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <random>

#include "selfsim/config/yaml_reader.hpp"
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

// The scenario file. Every problem in it is collected with its file:line:column
// (YamlReader) and thrown at once as one InputError.
class Scenario {
 public:
  explicit Scenario(const std::string& path) : r_(path) {
    YAML::Node root;
    try {
      root = YAML::LoadFile(path);
    } catch (const YAML::BadFile&) {
      throw InputError(SourceLocation{path, 0, 0}, "scenario file cannot be read");
    } catch (const YAML::Exception& e) {
      throw InputError(r_.at(e.mark), "is not valid YAML: " + e.msg);
    }
    if (!root.IsMap()) r_.stop(root, "a scenario is a mapping with 'objects'");
    r_.check_map(root, "the scenario", {"objects", "changes", "glitches", "gaps"});
    const auto objects_list = list(root, "objects");
    for (std::size_t i = 0; i < objects_list.size(); ++i) {
      if (auto o = object(objects_list[i], i)) objects.push_back(std::move(*o));
    }
    const auto changes_list = list(root, "changes");
    for (std::size_t i = 0; i < changes_list.size(); ++i) {
      if (auto c = timed(changes_list[i], "change " + std::to_string(i + 1))) changes.push_back(std::move(*c));
    }
    const auto glitches_list = list(root, "glitches");
    for (std::size_t i = 0; i < glitches_list.size(); ++i) {
      if (auto g = timed(glitches_list[i], "glitch " + std::to_string(i + 1))) glitches.push_back(std::move(*g));
    }
    const auto gaps_list = list(root, "gaps");
    for (std::size_t i = 0; i < gaps_list.size(); ++i) {
      const std::string what = "gap " + std::to_string(i + 1);
      if (!r_.check_map(gaps_list[i], what, {"from", "until"})) continue;
      const auto from = number(gaps_list[i], "from", what, true);
      const auto until = number(gaps_list[i], "until", what, true);
      if (from && until) gaps.emplace_back(*from, *until);
    }
    r_.throw_if_problems();
  }

  std::vector<Object> objects;
  std::vector<Timed> changes;   // persistent, applied in order once their time comes
  std::vector<Timed> glitches;  // one reading each, then the object reads normally again
  std::vector<std::pair<double, double>> gaps;

 private:
  // The entries of an optional top-level list.
  std::vector<YAML::Node> list(const YAML::Node& root, const std::string& key) {
    std::vector<YAML::Node> out;
    const YAML::Node node = selfsim::YamlReader::field(root, key);
    if (!node.IsDefined()) return out;
    if (!node.IsSequence()) {
      r_.problem(node, "'" + key + "' must be a list" + selfsim::YamlReader::found(node));
      return out;
    }
    for (const auto& item : node) out.push_back(item);
    return out;
  }
  // A number, NaN and infinities included: a glitch is a bad reading on purpose.
  std::optional<double> number(const YAML::Node& map, const std::string& key, const std::string& what,
                               bool required = false) {
    const YAML::Node node = selfsim::YamlReader::field(map, key);
    if (!node.IsDefined()) {
      if (required) r_.problem(map, what + " needs '" + key + "'");
      return std::nullopt;
    }
    double value = 0.0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, value)) {
      r_.problem(node, "'" + key + "' of " + what + " must be a number" + selfsim::YamlReader::found(node));
      return std::nullopt;
    }
    return value;
  }
  std::optional<Eigen::Vector3d> triple(const YAML::Node& map, const std::string& key, const std::string& what,
                                        const std::string& form) {
    const YAML::Node node = selfsim::YamlReader::field(map, key);
    if (!node.IsDefined()) return std::nullopt;
    Eigen::Vector3d v;
    bool ok = node.IsSequence() && node.size() == 3;
    for (std::size_t i = 0; ok && i < 3; ++i) {
      ok = node[i].IsScalar() && YAML::convert<double>::decode(node[i], v[static_cast<Eigen::Index>(i)]);
    }
    if (!ok) {
      r_.problem(node,
                 "'" + key + "' of " + what + " must be three numbers " + form + selfsim::YamlReader::found(node));
      return std::nullopt;
    }
    return v;
  }
  std::optional<bool> flag(const YAML::Node& map, const std::string& key, const std::string& what) {
    const YAML::Node node = selfsim::YamlReader::field(map, key);
    if (!node.IsDefined()) return std::nullopt;
    bool value = false;
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value)) {
      r_.problem(node, "'" + key + "' of " + what + " must be true or false" + selfsim::YamlReader::found(node));
      return std::nullopt;
    }
    return value;
  }
  std::optional<std::string> text(const YAML::Node& map, const std::string& key, const std::string& what) {
    const YAML::Node node = selfsim::YamlReader::field(map, key);
    std::string value;
    if (!node.IsDefined() || !r_.string(node, key, what, value)) return std::nullopt;
    return value;
  }
  Fields fields(const YAML::Node& n, const std::string& what) {
    Fields f;
    f.position = triple(n, "position", what, "[x, y, z]");
    if (const auto hsv = triple(n, "colour", what, "[h, s, v]")) f.colour = ps::Hsv{(*hsv)[0], (*hsv)[1], (*hsv)[2]};
    f.lit = flag(n, "lit", what);
    f.object_class = text(n, "class", what);
    f.confidence = number(n, "confidence", what);
    f.visible = flag(n, "visible", what);
    return f;
  }
  std::optional<std::size_t> object_index(const YAML::Node& n, const std::string& what) {
    const auto id = text(n, "object", what);
    if (!id) {
      if (!selfsim::YamlReader::field(n, "object").IsDefined()) {
        r_.problem(n, what + " needs 'object' (an object's id)");
      }
      return std::nullopt;
    }
    std::vector<std::string> ids;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (objects[i].id == *id) return i;
      ids.push_back(objects[i].id);
    }
    std::string sentence = what + " names no object of the scenario ('" + *id + "')";
    if (auto near = selfsim::nearest_name(*id, ids)) sentence += " (did you mean '" + *near + "'?)";
    r_.problem(n["object"], sentence);
    return std::nullopt;
  }
  std::optional<Timed> timed(const YAML::Node& n, const std::string& what) {
    if (!r_.check_map(n, what, {"t", "object", "position", "colour", "lit", "class", "confidence", "visible"})) {
      return std::nullopt;
    }
    const auto t = number(n, "t", what, true);
    const auto index = object_index(n, what);
    Fields f = fields(n, what);
    if (!t || !index) return std::nullopt;
    return Timed{*t, *index, std::move(f), false};
  }
  std::optional<Object> object(const YAML::Node& n, std::size_t index) {
    std::string what = "object " + std::to_string(index + 1);
    if (!n.IsMap()) {
      r_.problem(n, what + " must be a mapping (key: value)");
      return std::nullopt;
    }
    const auto id = text(n, "id", what);
    if (id) what = "object '" + *id + "'";
    r_.check_map(n, what,
                 {"id", "class", "position", "colour", "lit", "confidence", "modality", "from", "until", "visible"});
    if (!id) {
      if (!selfsim::YamlReader::field(n, "id").IsDefined()) r_.problem(n, "an object needs an 'id'");
      return std::nullopt;
    }
    Object o;
    o.id = *id;
    o.datum.id_hint = o.id;
    if (const auto name = text(n, "modality", what)) {
      if (auto m = ps::modality_from_string(*name)) {
        o.datum.modality = *m;
      } else {
        r_.problem(n["modality"], "unknown modality '" + *name + "' of " + what +
                                      "; modalities are visual, mocap, face, auditory, other");
      }
    }
    if (const auto from = number(n, "from", what)) o.from = *from;
    if (const auto until = number(n, "until", what)) o.until = *until;
    apply(o, fields(n, what));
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
  selfsim::YamlReader r_;
};

class ScriptedPercepts final : public selfsim::Component {
 public:
  static std::vector<ParamSpec> params() {
    return {ParamSpec::Path("scenario", "", "The scenario YAML (see sensors/scripted_percepts/README.md)").required(),
            ParamSpec::String("channel", "percepts", "Channel to post PerceptDatum events on"),
            ParamSpec::Double("noise", 0.0, "Standard deviation of seeded Gaussian noise on positions (metres)")
                .at_least(0.0)};
  }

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
      "Plays a YAML scenario of objects (changes at times, gaps, NaN glitches) as PerceptDatum events");
}
