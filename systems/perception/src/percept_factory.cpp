#include "selfsim/perception_system/percept_factory.hpp"

#include <limits>

#include "selfsim/perception_system/percept_kind.hpp"
#include "selfsim/perception_system/percepts.hpp"
#include "selfsim/registry/registry.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim::perception_system {

void PerceptFactory::add(const std::string& kind, std::string summary, Builder build) {
  if (kind.empty()) throw Error("a percept kind needs a name");
  if (!build) throw Error("percept kind '" + kind + "' has no builder");
  if (!kinds_.emplace(kind, Kind{std::move(summary), std::move(build)}).second) {
    throw Error("percept kind '" + kind + "' is already defined");
  }
}

std::vector<std::string> PerceptFactory::kinds() const {
  std::vector<std::string> out;
  for (const auto& [name, kind] : kinds_) out.push_back(name);
  return out;
}

const PerceptFactory::Kind* PerceptFactory::find(const std::string& kind) const {
  auto it = kinds_.find(kind);
  return it == kinds_.end() ? nullptr : &it->second;
}

std::string PerceptFactory::describe() const {
  std::string out;
  for (const auto& [name, kind] : kinds_) out += name + ": " + kind.summary + "\n";
  return out;
}

std::unique_ptr<Percept> PerceptFactory::build(const std::string& kind, const std::string& name,
                                               const PerceptParams& params) const {
  const Kind* k = find(kind);
  if (!k) {
    std::string message = "unknown percept kind '" + kind + "'";
    const std::string role = "percept.";
    if (kind.starts_with(role) && has(kind.substr(role.size()))) {
      message += "; a tree names a kind without its role: write 'kind: " + kind.substr(role.size()) + "'";
    } else if (auto near = nearest_name(kind, kinds()))
      message += "; did you mean '" + *near + "'?";
    else {
      message += "; kinds are ";
      bool first = true;
      for (const auto& [n, unused] : kinds_) {
        message += (first ? "" : ", ") + n;
        first = false;
      }
    }
    throw InputError(params.node_location(), message);
  }
  auto percept = k->build(name, params);
  params.check_all_used();
  return percept;
}

namespace {

Modality modality_param(const PerceptParams& p) {
  const std::string name = p.text("modality", "visual");
  auto m = modality_from_string(name);
  if (!m) p.fail("modality", "unknown modality '" + name + "'; modalities are visual, mocap, face, auditory, other");
  return *m;
}

std::pair<double, double> unit_interval(const PerceptParams& p, const std::string& key) {
  auto r = p.interval(key, {0.0, 1.0});
  if (r.first < 0.0 || r.second > 1.0 || r.first > r.second) {
    p.fail(key, "'" + key + "' must be [lo, hi] with 0 <= lo <= hi <= 1");
  }
  return r;
}

}  // namespace

PerceptFactory PerceptFactory::with_standard_kinds() {
  PerceptFactory f;
  for (Modality m : {Modality::Visual, Modality::Mocap, Modality::Face, Modality::Auditory}) {
    f.add(to_string(m), std::string("modality gate: 1 for ") + to_string(m) + " data, else 0",
          [m](const std::string& name, const PerceptParams&) { return std::make_unique<ModalityPercept>(name, m); });
  }
  f.add("modality", "modality gate {modality: visual|mocap|face|auditory|other}",
        [](const std::string& name, const PerceptParams& p) {
          return std::make_unique<ModalityPercept>(name, modality_param(p));
        });
  f.add("object_class", "the sensor's class label {class: button|lock|hand|door|key|block|...}; extracts it",
        [](const std::string& name, const PerceptParams& p) {
          std::string c = p.text("class", name);
          if (c.empty()) p.fail("class", "'class' must not be empty");
          return std::make_unique<ObjectClassPercept>(name, std::move(c));
        });
  f.add("colour", "HSV ranges {h: [lo, hi] degrees (may wrap), s: [lo, hi], v: [lo, hi], softness: degrees}",
        [](const std::string& name, const PerceptParams& p) {
          HsvRange r;
          r.h = p.interval("h", {0.0, 360.0});
          if (r.h.first < 0.0 || r.h.first > 360.0 || r.h.second < 0.0 || r.h.second > 360.0) {
            p.fail("h", "'h' must be two hues in [0, 360]");
          }
          r.s = unit_interval(p, "s");
          r.v = unit_interval(p, "v");
          r.softness = p.number("softness", 0.0);
          if (r.softness < 0.0) p.fail("softness", "'softness' must be >= 0");
          return std::make_unique<ColourPercept>(name, r);
        });
  f.add("lit", "the lit flag {state: lit|unlit}; extracts it", [](const std::string& name, const PerceptParams& p) {
    const std::string state = p.text("state", "lit");
    if (state != "lit" && state != "unlit") p.fail("state", "'state' must be lit or unlit, not '" + state + "'");
    return std::make_unique<LitPercept>(name, state == "lit");
  });
  f.add("position", "has a position {min: [x,y,z], max: [x,y,z] optional box}; extracts it",
        [](const std::string& name, const PerceptParams& p) {
          std::optional<Eigen::AlignedBox3d> region;
          if (p.has("min") || p.has("max")) {
            const double inf = std::numeric_limits<double>::infinity();
            Eigen::Vector3d lo = p.vec3("min", Eigen::Vector3d::Constant(-inf));
            Eigen::Vector3d hi = p.vec3("max", Eigen::Vector3d::Constant(inf));
            if ((lo.array() > hi.array()).any()) p.fail("min", "'min' must not exceed 'max' on any axis");
            region = Eigen::AlignedBox3d(lo, hi);
          }
          return std::make_unique<PositionPercept>(name, region);
        });
  f.add("hand", "a datum labelled hand {agent: human|robot}; extracts class, agent, position",
        [](const std::string& name, const PerceptParams& p) {
          const std::string agent = p.text("agent", "human");
          if (agent != "human" && agent != "robot")
            p.fail("agent", "'agent' must be human or robot, not '" + agent + "'");
          return std::make_unique<HandPercept>(name, agent);
        });
  return f;
}

bool PerceptFactory::is_standard_kind(const std::string& kind) {
  static const PerceptFactory standard = with_standard_kinds();
  return standard.has(kind);
}

namespace {

// A percept a plugin's builder made. Its code (vtable, destructor) is the plugin's, so it
// holds the registered kind, and through it the plugin's library, for as long as it lives.
class PluginPercept final : public Percept {
 public:
  PluginPercept(std::shared_ptr<const RegisteredExtension> kind, std::unique_ptr<Percept> made)
      : Percept(made->name()), kind_(std::move(kind)), made_(std::move(made)) {}

  [[nodiscard]] double evaluate(const PerceptDatum& datum, PerceptCollection& out) const override {
    return made_->evaluate(datum, out);
  }

 private:
  std::shared_ptr<const RegisteredExtension> kind_;  // declared first: outlives made_
  std::unique_ptr<Percept> made_;
};

std::string kind_origin(const RegisteredExtension& kind) {
  return "percept kind '" + kind.info.short_name() + "' (" + kind.info.name + " from plugin '" + kind.plugin.name +
         "')";
}

}  // namespace

PerceptFactory PerceptFactory::with_registered_kinds(const Registry& registry) {
  PerceptFactory f = with_standard_kinds();
  for (const auto& registered : registry.extensions(kPerceptKindPoint)) {
    (void)percept_kind_builder(*registered);  // refuses an extension of this point with another factory type
    f.add(registered->info.short_name(), registered->info.summary,
          [registered](const std::string& name, const PerceptParams& params) -> std::unique_ptr<Percept> {
            std::unique_ptr<Percept> made;
            try {
              made = percept_kind_builder(*registered)(name, params);
            } catch (const InputError&) {
              throw;
            } catch (const std::exception& e) {
              throw InputError(params.node_location(),
                               kind_origin(*registered) + " could not build '" + name + "': " + e.what());
            } catch (...) {
              throw InputError(params.node_location(), kind_origin(*registered) + " could not build '" + name +
                                                           "': its builder threw a non-standard exception");
            }
            if (!made) {
              throw InputError(params.node_location(), kind_origin(*registered) + " could not build '" + name +
                                                           "': its builder returned nothing");
            }
            return std::make_unique<PluginPercept>(registered, std::move(made));
          });
  }
  return f;
}

}  // namespace selfsim::perception_system
