// actions.yaml: action libraries written in YAML, so that users add actions without
// compiling. A library has conditions (evaluators built from belief predicates, an
// optional sub-context for their segments, an optional segment list) and segments (a
// motion with its target / position / parameter keys, a goal, preconditions with
// optional bindings, an extra Cannot Finish predicate, a context generator). See
// README.md for the schema and examples/buttons.yaml for the buttons domain.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <optional>

#include "selfsim/config/yaml_reader.hpp"
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/segmentable_actions/error.hpp"
#include "selfsim/segmentable_actions/json_value.hpp"
#include "selfsim/segmentable_actions/library_component.hpp"

namespace {

namespace sa = selfsim::segmentable_actions;
using nlohmann::json;
using selfsim::Context;
using selfsim::ObjectRef;
using selfsim::Value;
using selfsim::YamlReader;

// --- YAML and JSON (the config hands inline libraries over as JSON) ------------------------

// A YAML tree as JSON: a quoted scalar is a string, true/false a bool, then an integer, a
// number, or a string.
json to_json(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      json out = json::object();
      for (const auto& kv : node) out[kv.first.Scalar()] = to_json(kv.second);
      return out;
    }
    case YAML::NodeType::Sequence: {
      json out = json::array();
      for (const auto& item : node) out.push_back(to_json(item));
      return out;
    }
    case YAML::NodeType::Scalar: {
      const std::string text = node.Scalar();
      if (node.Tag() == "!") return text;  // quoted: always a string
      if (text == "true" || text == "false") return text == "true";
      long long i = 0;
      if (YAML::convert<long long>::decode(node, i)) return i;
      double d = 0;
      if (YAML::convert<double>::decode(node, d)) return d;
      return text;
    }
    default:
      return nullptr;
  }
}

// An inline library as a YAML tree that to_json() reads back the same (strings quoted).
YAML::Node to_yaml(const json& value) {
  if (value.is_object()) {
    YAML::Node out(YAML::NodeType::Map);
    for (const auto& [key, item] : value.items()) out[key] = to_yaml(item);
    return out;
  }
  if (value.is_array()) {
    YAML::Node out(YAML::NodeType::Sequence);
    for (const auto& item : value) out.push_back(to_yaml(item));
    return out;
  }
  if (value.is_null()) return YAML::Node(YAML::NodeType::Null);
  if (value.is_string()) {
    YAML::Node out(value.get<std::string>());
    out.SetTag("!");
    return out;
  }
  return YAML::Node(value.dump());  // a bool or a number
}

// --- Belief predicates, conditions and segments --------------------------------------------

using Predicate = std::function<bool(const Context&, const sa::WorldView&)>;

const sa::WorldObject* object_at(const Context& c, const sa::WorldView& w, const std::string& key) {
  std::optional<Value> v = c.find(key);
  const auto* ref = v ? std::get_if<ObjectRef>(&*v) : nullptr;
  return ref ? w.find(ref->id) : nullptr;
}

class YamlCondition final : public sa::Condition {
 public:
  YamlCondition(Spec spec, Predicate met) : Condition(std::move(spec)), met_(std::move(met)) {}
  bool is_met(const Context& c, const sa::WorldView& w) const override { return met_(c, w); }

 private:
  Predicate met_;
};

class YamlSegment final : public sa::MotionSegment {
 public:
  YamlSegment(Spec spec, sa::MotionSpec motion, Predicate requires_, std::string requires_text)
      : MotionSegment(std::move(spec), std::move(motion)),
        requires_(std::move(requires_)),
        text_(std::move(requires_text)) {}
  std::optional<std::string> cannot_finish(const Context& c, const sa::WorldView& w) const override {
    if (auto why = MotionSegment::cannot_finish(c, w)) return why;
    if (requires_ && !requires_(c, w)) return "its requirement " + text_ + " does not hold";
    return std::nullopt;
  }

 private:
  Predicate requires_;
  std::string text_;
};

// --- The reader ------------------------------------------------------------------------------

// Reads one action library's YAML tree, collecting every problem through a YamlReader and
// throwing them at once. Each node is known by its path in the library
// (".segments.push_button.preconditions[0]"). In a library read from a file a problem
// starts with the node's file:line:column and ends with its path; in an inline library
// (JSON from the config, without lines) it starts with the component and the path.
class LibraryReader {
 public:
  // A library read from `file`.
  static LibraryReader of_file(const std::string& file) { return LibraryReader(file, {}); }
  // An inline library, named in problems as `origin` ("component 'x': library").
  static LibraryReader of_inline(const std::string& origin) { return LibraryReader(origin, origin); }

  sa::ActionLibrary read(const YAML::Node& doc, const std::string& default_name) {
    sa::ActionLibrary library{default_name, {}, {}};
    if (!check_keys(doc, "", "the action library", {"library", "conditions", "segments"})) return library;
    library.name = text(doc, "library", "", default_name);
    if (const YAML::Node conditions = doc["conditions"]) {
      if (!conditions.IsMap()) {
        problem(conditions, ".conditions", "expected a mapping of name: condition");
      } else {
        for (const auto& [name, node] : by_name(conditions)) {
          if (auto c = condition(name, node, ".conditions." + name)) library.conditions.push_back(std::move(c));
        }
      }
    }
    if (const YAML::Node segments = doc["segments"]) {
      if (!segments.IsMap()) {
        problem(segments, ".segments", "expected a mapping of name: segment");
      } else {
        for (const auto& [name, node] : by_name(segments)) {
          if (auto s = segment(name, node, ".segments." + name)) library.segments.push_back(std::move(s));
        }
      }
    }
    if (!yaml_.problems().empty()) throw sa::SegmentableActionsError(yaml_.report());
    return library;
  }

 private:
  LibraryReader(const std::string& file, std::string origin) : yaml_(file), origin_(std::move(origin)) {}

  void problem(const YAML::Node& node, const std::string& path, const std::string& sentence) {
    if (!origin_.empty()) {
      yaml_.problem(selfsim::SourceLocation{origin_ + path, 0, 0}, sentence);
    } else {
      yaml_.problem(node, path.empty() ? sentence : sentence + " (at " + path.substr(1) + ")");
    }
  }

  // Whether `node` is a mapping; reports its unknown keys with the nearest known one.
  bool check_keys(const YAML::Node& node, const std::string& path, const std::string& what,
                  const std::vector<std::string>& known) {
    if (origin_.empty()) return yaml_.check_map(node, what, known);
    if (!node.IsMap()) {
      problem(node, path, what + " must be a mapping (key: value)");
      return false;
    }
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        problem(kv.first, path + "." + key, YamlReader::unknown_key(key, what, known));
      }
    }
    return true;
  }

  // A mapping's entries in name order (the order the library always had: a JSON object's).
  static std::vector<std::pair<std::string, YAML::Node>> by_name(const YAML::Node& map) {
    std::vector<std::pair<std::string, YAML::Node>> out;
    for (const auto& kv : map) out.emplace_back(kv.first.Scalar(), kv.second);
    std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    return out;
  }

  std::string text(const YAML::Node& map, const std::string& key, const std::string& path,
                   const std::string& fallback = {}) {
    const YAML::Node node = map[key];
    if (!node) return fallback;
    if (!node.IsScalar() || !to_json(node).is_string()) {
      problem(node, path + "." + key, "expected a string, found " + to_json(node).dump());
      return fallback;
    }
    return node.Scalar();
  }

  double number(const YAML::Node& map, const std::string& key, const std::string& path, double fallback) {
    const YAML::Node node = map[key];
    if (!node) return fallback;
    const json value = to_json(node);
    if (!value.is_number()) {
      problem(node, path + "." + key, "expected a number, found " + value.dump());
      return fallback;
    }
    return value.get<double>();
  }

  std::vector<std::string> names(const YAML::Node& map, const std::string& key, const std::string& path) {
    std::vector<std::string> out;
    const YAML::Node node = map[key];
    if (!node) return out;
    if (!node.IsSequence()) {
      problem(node, path + "." + key, "expected a list, found " + to_json(node).dump());
      return out;
    }
    for (const auto& item : node) {
      if (!item.IsScalar() || !to_json(item).is_string()) {
        problem(item, path + "." + key, "expected names, found " + to_json(item).dump());
        continue;
      }
      out.push_back(item.Scalar());
    }
    return out;
  }

  // A context value (a bool, number, string, "@object" or [x, y, z]).
  std::optional<Value> value(const YAML::Node& node, const std::string& path) {
    const json v = to_json(node);
    try {
      return sa::value_from_json(v, path);
    } catch (const sa::SegmentableActionsError&) {
      problem(node, path, v.dump() + " is not a context value (a bool, number, string, \"@object\" or [x, y, z])");
      return std::nullopt;
    }
  }

  // A belief predicate; an empty one when it has a problem (the library is then refused).
  Predicate predicate(const YAML::Node& node, const std::string& path) {
    if (!node.IsMap()) {
      problem(node, path, "expected a predicate mapping, found " + to_json(node).dump());
      return nullptr;
    }
    if (node["all"] || node["any"]) {
      const bool all = static_cast<bool>(node["all"]);
      const std::string key = all ? "all" : "any";
      check_keys(node, path, "a predicate", {key});
      const YAML::Node list = node[key];
      if (!list.IsSequence()) {
        problem(list, path, "expected a list of predicates");
        return nullptr;
      }
      std::vector<Predicate> parts;
      for (std::size_t i = 0; i < list.size(); ++i) {
        parts.push_back(predicate(list[i], path + "." + key + "[" + std::to_string(i) + "]"));
      }
      return [parts, all](const Context& c, const sa::WorldView& w) {
        for (const auto& p : parts) {
          if (p(c, w) != all) return !all;
        }
        return all;
      };
    }
    if (node["not"]) {
      check_keys(node, path, "a predicate", {"not"});
      Predicate inner = predicate(node["not"], path + ".not");
      return [inner](const Context& c, const sa::WorldView& w) { return !inner(c, w); };
    }
    check_keys(node, path, "a predicate", {"object", "property", "equals", "class", "has", "lacks"});
    const std::string key = text(node, "object", path);
    if (key.empty()) {
      problem(node, path, "a predicate needs 'object' (the context key of the object), 'all', 'any' or 'not'");
      return nullptr;
    }
    if (node["property"]) {
      const std::string property = text(node, "property", path);
      const std::optional<Value> equals = node["equals"] ? value(node["equals"], path + ".equals") : Value{true};
      if (!equals) return nullptr;
      return [key, property, wanted = *equals](const Context& c, const sa::WorldView& w) {
        const sa::WorldObject* o = object_at(c, w, key);
        if (o == nullptr) return false;
        const Value* v = o->property(property);
        if (v == nullptr)
          return std::holds_alternative<bool>(wanted) && !std::get<bool>(wanted);  // a missing flag is false
        return *v == wanted;
      };
    }
    if (node["class"]) {
      const std::string object_class = text(node, "class", path);
      return [key, object_class](const Context& c, const sa::WorldView& w) {
        const sa::WorldObject* o = object_at(c, w, key);
        return o != nullptr && o->object_class == object_class;
      };
    }
    if (node["has"] || node["lacks"]) {
      const bool has = static_cast<bool>(node["has"]);
      const std::string relation = text(node, has ? "has" : "lacks", path);
      return [key, relation, has](const Context& c, const sa::WorldView& w) {
        const sa::WorldObject* o = object_at(c, w, key);
        return o != nullptr && o->relation(relation).has_value() == has;
      };
    }
    return [key](const Context& c, const sa::WorldView& w) { return object_at(c, w, key) != nullptr; };  // exists
  }

  std::vector<sa::Binding> bindings(const YAML::Node& node, const std::string& path) {
    std::vector<sa::Binding> out;
    if (!node || node.IsNull()) return out;
    if (!node.IsMap()) {
      problem(node, path, "expected a mapping of key: binding");
      return out;
    }
    for (const auto& [key, b] : by_name(node)) {
      const std::string at = path + "." + key;
      if (b.IsScalar() && to_json(b).is_string()) {
        out.push_back(sa::Binding::copy(key, b.Scalar()));
        continue;
      }
      if (!check_keys(b, at, "binding '" + key + "'", {"from", "relation", "value"})) continue;
      if (b["value"]) {
        if (auto v = value(b["value"], at + ".value")) out.push_back(sa::Binding::fixed(key, std::move(*v)));
      } else if (b["relation"]) {
        out.push_back(sa::Binding::related(key, text(b, "from", at, key), text(b, "relation", at)));
      } else {
        out.push_back(sa::Binding::copy(key, text(b, "from", at, key)));
      }
    }
    return out;
  }

  std::shared_ptr<const sa::ContextGenerator> generator(const YAML::Node& node, const std::string& path) {
    if (!node || node.IsNull()) return nullptr;
    if (!check_keys(node, path, "the context generator",
                    {"nearest_to_hand", "pointed_at", "within_reach", "radius", "max_angle", "key"})) {
      return nullptr;
    }
    const std::string key = text(node, "key", path, "target");
    if (node["nearest_to_hand"]) {
      return std::make_shared<sa::NearestToHand>(text(node, "nearest_to_hand", path),
                                                 number(node, "radius", path, 0.15), key);
    }
    if (node["pointed_at"]) {
      return std::make_shared<sa::PointedAt>(text(node, "pointed_at", path), number(node, "max_angle", path, 0.2), key);
    }
    if (node["within_reach"]) return std::make_shared<sa::WithinReach>(text(node, "within_reach", path), key);
    problem(node, path, "expected one of nearest_to_hand, pointed_at, within_reach");
    return nullptr;
  }

  std::shared_ptr<const sa::Condition> condition(const std::string& name, const YAML::Node& node,
                                                 const std::string& at) {
    const std::size_t problems_before = yaml_.problems().size();
    if (!check_keys(node, at, "condition '" + name + "'", {"parameters", "met", "segments", "sub_context"})) {
      return nullptr;
    }
    if (!node["met"]) {
      problem(node, at, "a condition needs 'met' (its evaluator)");
      return nullptr;
    }
    sa::Condition::Spec spec{name, names(node, "parameters", at), names(node, "segments", at),
                             bindings(node["sub_context"], at + ".sub_context")};
    Predicate met = predicate(node["met"], at + ".met");
    if (yaml_.problems().size() != problems_before) return nullptr;
    try {
      return std::make_shared<YamlCondition>(std::move(spec), std::move(met));
    } catch (const sa::SegmentableActionsError& e) {
      problem(node, at, e.what());
      return nullptr;
    }
  }

  std::shared_ptr<const sa::ActionSegment> segment(const std::string& name, const YAML::Node& node,
                                                   const std::string& at) {
    const std::size_t problems_before = yaml_.problems().size();
    if (!check_keys(node, at, "segment '" + name + "'",
                    {"goal", "motion", "target", "target_class", "position", "parameters", "preconditions", "requires",
                     "context_generator", "timeout_ticks"})) {
      return nullptr;
    }
    sa::MotionSpec motion;
    motion.motion = text(node, "motion", at);
    if (motion.motion.empty() && !node["motion"]) problem(node, at, "a segment needs 'motion'");
    motion.target_key = node["target"] && node["target"].IsNull() ? "" : text(node, "target", at, "target");
    motion.target_class = text(node, "target_class", at);
    motion.position_key = text(node, "position", at);
    if (const YAML::Node parameters = node["parameters"]) {
      if (!parameters.IsMap()) {
        problem(parameters, at + ".parameters", "expected a mapping of parameter: context key");
      } else {
        for (const auto& [parameter, key] : by_name(parameters)) {
          if (!key.IsScalar() || !to_json(key).is_string()) {
            problem(key, at + ".parameters." + parameter, "expected a context key");
            continue;
          }
          motion.parameter_keys.emplace_back(parameter, key.Scalar());
        }
      }
    }
    if (node["timeout_ticks"]) motion.timeout_ticks = static_cast<std::uint64_t>(number(node, "timeout_ticks", at, 0));
    std::vector<sa::Precondition> preconditions;
    if (const YAML::Node list = node["preconditions"]) {
      if (!list.IsSequence()) {
        problem(list, at + ".preconditions", "expected a list");
      } else {
        for (std::size_t i = 0; i < list.size(); ++i) {
          const YAML::Node p = list[i];
          const std::string pat = at + ".preconditions[" + std::to_string(i) + "]";
          if (p.IsScalar() && to_json(p).is_string()) {
            preconditions.emplace_back(p.Scalar());
            continue;
          }
          if (!check_keys(p, pat, "precondition " + std::to_string(i + 1) + " of segment '" + name + "'",
                          {"condition", "with"})) {
            continue;
          }
          preconditions.emplace_back(text(p, "condition", pat), bindings(p["with"], pat + ".with"));
        }
      }
    }
    Predicate requires_;
    std::string requires_text;
    if (node["requires"]) {
      requires_ = predicate(node["requires"], at + ".requires");
      requires_text = to_json(node["requires"]).dump();
    }
    sa::ActionSegment::Spec spec{name,
                                 text(node, "goal", at),
                                 std::move(preconditions),
                                 {},
                                 generator(node["context_generator"], at + ".context_generator")};
    if (yaml_.problems().size() != problems_before) return nullptr;
    try {
      return std::make_shared<YamlSegment>(std::move(spec), std::move(motion), std::move(requires_),
                                           std::move(requires_text));
    } catch (const sa::SegmentableActionsError& e) {
      problem(node, at, e.what());
      return nullptr;
    }
  }

  YamlReader yaml_;
  std::string origin_;  // an inline library's name in problems; empty for a file
};

sa::ActionLibrary load(const selfsim::ComponentArgs& args) {
  const std::string& file = args.params.get_string("file");
  const json& inline_library = args.params.get_json("library");
  const std::string component = "component '" + args.name + "'";
  if (file.empty() == (inline_library.is_null() || inline_library.empty())) {
    throw sa::SegmentableActionsError(component + ": give exactly one of 'file' (a YAML action library) and 'library'");
  }
  if (!inline_library.is_null() && !inline_library.empty()) {
    return LibraryReader::of_inline(component + ": library").read(to_yaml(inline_library), args.name);
  }
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw sa::SegmentableActionsError(component + ": cannot read action library " + file);
  } catch (const YAML::Exception& e) {
    throw sa::SegmentableActionsError(YamlReader(file).at(e.mark).str() + ": malformed YAML: " + e.msg);
  }
  return LibraryReader::of_file(file).read(doc, std::filesystem::path(file).stem().string());
}

class YamlLibrary final : public sa::ActionLibraryComponent {
 public:
  static std::vector<selfsim::ParamSpec> params() {
    auto list = sa::ActionLibraryComponent::common_params();
    list.push_back(selfsim::ParamSpec::Path("file", "", "A YAML action library (relative to the config)"));
    list.push_back(selfsim::ParamSpec::Json("library", nullptr, "An action library written inline instead of 'file'"));
    return list;
  }

  explicit YamlLibrary(const selfsim::ComponentArgs& args) : ActionLibraryComponent(args, load(args)) {}
};

}  // namespace

SELFSIM_PLUGIN(actions_yaml, "1.0.0") {
  registrar.add<YamlLibrary>("actions.yaml",
                             "An action library written in YAML: conditions and segments without compiling");
}
