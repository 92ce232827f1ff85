// actions.yaml: action libraries written in YAML, so that users add actions without
// compiling. A library has conditions (evaluators built from belief predicates, an
// optional sub-context for their segments, an optional segment list) and segments (a
// motion with its target / position / parameter keys, a goal, preconditions with
// optional bindings, an extra Cannot Finish predicate, a context generator). See
// README.md for the schema and examples/buttons.yaml for the buttons domain.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <set>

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

// Where each node of a library read from a file was written: its path in the library
// (".segments.push_button.preconditions[0]", the form error messages use after the file
// name) -> line and column. Set while a file's library is parsed (SourceMarks below).
struct SourceMarks {
  std::string file;
  std::map<std::string, std::pair<int, int>> at;
};
thread_local const SourceMarks* current_marks = nullptr;

// "FILE:LINE:COLUMN: what (at PATH)" for a library read from a file, naming the nearest
// node that has a mark; "WHERE: what" otherwise (an inline library: its path).
[[noreturn]] void fail(const std::string& where, const std::string& what) {
  if (current_marks != nullptr && where.rfind(current_marks->file, 0) == 0) {
    const std::string path = where.substr(current_marks->file.size());
    for (std::string p = path;;) {
      if (auto it = current_marks->at.find(p); it != current_marks->at.end()) {
        throw sa::SegmentableActionsError(current_marks->file + ":" + std::to_string(it->second.first) + ":" +
                                          std::to_string(it->second.second) + ": " + what +
                                          (path.empty() ? "" : " (at " + path.substr(1) + ")"));
      }
      if (p.empty()) break;
      const auto cut = p.find_last_of(".[");
      p = cut == std::string::npos ? std::string() : p.substr(0, cut);
    }
  }
  throw sa::SegmentableActionsError(where + ": " + what);
}

// Installs the marks of a file's library for the errors raised while it is parsed.
class MarksScope {
 public:
  explicit MarksScope(const SourceMarks& marks) { current_marks = &marks; }
  ~MarksScope() { current_marks = nullptr; }
  MarksScope(const MarksScope&) = delete;
  MarksScope& operator=(const MarksScope&) = delete;
};

// --- YAML to JSON (the config hands inline libraries over as JSON already) ---------------

json to_json(const YAML::Node& node, SourceMarks* marks = nullptr, const std::string& path = {}) {
  if (marks != nullptr && !node.Mark().is_null())
    marks->at.emplace(path, std::pair{node.Mark().line + 1, node.Mark().column + 1});
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      json out = json::object();
      for (const auto& kv : node) {
        const std::string key = kv.first.as<std::string>();
        out[key] = to_json(kv.second, marks, path + "." + key);
      }
      return out;
    }
    case YAML::NodeType::Sequence: {
      json out = json::array();
      std::size_t i = 0;
      for (const auto& item : node) out.push_back(to_json(item, marks, path + "[" + std::to_string(i++) + "]"));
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

void check_keys(const json& node, const std::string& where, std::initializer_list<const char*> known) {
  if (!node.is_object()) fail(where, "expected a mapping, found " + node.dump());
  for (const auto& [key, value] : node.items()) {
    bool ok = false;
    std::string list;
    for (const char* k : known) {
      ok = ok || key == k;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    if (!ok) fail(where + "." + key, "unknown key '" + key + "' (known: " + list + ")");
  }
}

std::string string_at(const json& node, const char* key, const std::string& where, const std::string& fallback = {}) {
  if (!node.contains(key)) return fallback;
  if (!node[key].is_string()) fail(where + "." + key, "expected a string, found " + node[key].dump());
  return node[key].get<std::string>();
}

double number_at(const json& node, const char* key, const std::string& where, double fallback) {
  if (!node.contains(key)) return fallback;
  if (!node[key].is_number()) fail(where + "." + key, "expected a number, found " + node[key].dump());
  return node[key].get<double>();
}

std::vector<std::string> strings_at(const json& node, const char* key, const std::string& where) {
  std::vector<std::string> out;
  if (!node.contains(key)) return out;
  if (!node[key].is_array()) fail(where + "." + key, "expected a list, found " + node[key].dump());
  for (const auto& item : node[key]) {
    if (!item.is_string()) fail(where + "." + key, "expected names, found " + item.dump());
    out.push_back(item.get<std::string>());
  }
  return out;
}

// --- Belief predicates -------------------------------------------------------------------

using Predicate = std::function<bool(const Context&, const sa::WorldView&)>;

const sa::WorldObject* object_at(const Context& c, const sa::WorldView& w, const std::string& key) {
  std::optional<Value> v = c.find(key);
  const auto* ref = v ? std::get_if<ObjectRef>(&*v) : nullptr;
  return ref ? w.find(ref->id) : nullptr;
}

Predicate predicate(const json& node, const std::string& where) {
  if (!node.is_object()) fail(where, "expected a predicate mapping, found " + node.dump());
  if (node.contains("all") || node.contains("any")) {
    const bool all = node.contains("all");
    check_keys(node, where, {all ? "all" : "any"});
    const json& list = node[all ? "all" : "any"];
    if (!list.is_array()) fail(where, "expected a list of predicates");
    std::vector<Predicate> parts;
    for (std::size_t i = 0; i < list.size(); ++i) {
      parts.push_back(predicate(list[i], where + "." + (all ? "all" : "any") + "[" + std::to_string(i) + "]"));
    }
    return [parts, all](const Context& c, const sa::WorldView& w) {
      for (const auto& p : parts) {
        if (p(c, w) != all) return !all;
      }
      return all;
    };
  }
  if (node.contains("not")) {
    check_keys(node, where, {"not"});
    Predicate inner = predicate(node["not"], where + ".not");
    return [inner](const Context& c, const sa::WorldView& w) { return !inner(c, w); };
  }
  check_keys(node, where, {"object", "property", "equals", "class", "has", "lacks"});
  const std::string key = string_at(node, "object", where);
  if (key.empty()) fail(where, "a predicate needs 'object' (the context key of the object), 'all', 'any' or 'not'");
  if (node.contains("property")) {
    const std::string property = string_at(node, "property", where);
    const Value wanted = node.contains("equals") ? sa::value_from_json(node["equals"], where + ".equals") : Value{true};
    return [key, property, wanted](const Context& c, const sa::WorldView& w) {
      const sa::WorldObject* o = object_at(c, w, key);
      if (o == nullptr) return false;
      const Value* v = o->property(property);
      if (v == nullptr)
        return std::holds_alternative<bool>(wanted) && !std::get<bool>(wanted);  // a missing flag is false
      return *v == wanted;
    };
  }
  if (node.contains("class")) {
    const std::string object_class = string_at(node, "class", where);
    return [key, object_class](const Context& c, const sa::WorldView& w) {
      const sa::WorldObject* o = object_at(c, w, key);
      return o != nullptr && o->object_class == object_class;
    };
  }
  if (node.contains("has") || node.contains("lacks")) {
    const bool has = node.contains("has");
    const std::string relation = string_at(node, has ? "has" : "lacks", where);
    return [key, relation, has](const Context& c, const sa::WorldView& w) {
      const sa::WorldObject* o = object_at(c, w, key);
      return o != nullptr && o->relation(relation).has_value() == has;
    };
  }
  return [key](const Context& c, const sa::WorldView& w) { return object_at(c, w, key) != nullptr; };  // exists
}

// --- Bindings, generators, conditions, segments --------------------------------------------

std::vector<sa::Binding> bindings(const json& node, const std::string& where) {
  std::vector<sa::Binding> out;
  if (node.is_null()) return out;
  if (!node.is_object()) fail(where, "expected a mapping of key: binding");
  for (const auto& [key, b] : node.items()) {
    const std::string at = where + "." + key;
    if (b.is_string()) {
      out.push_back(sa::Binding::copy(key, b.get<std::string>()));
      continue;
    }
    check_keys(b, at, {"from", "relation", "value"});
    if (b.contains("value")) {
      out.push_back(sa::Binding::fixed(key, sa::value_from_json(b["value"], at + ".value")));
    } else if (b.contains("relation")) {
      out.push_back(sa::Binding::related(key, string_at(b, "from", at, key), string_at(b, "relation", at)));
    } else {
      out.push_back(sa::Binding::copy(key, string_at(b, "from", at, key)));
    }
  }
  return out;
}

std::shared_ptr<const sa::ContextGenerator> generator(const json& node, const std::string& where) {
  if (node.is_null()) return nullptr;
  check_keys(node, where, {"nearest_to_hand", "pointed_at", "within_reach", "radius", "max_angle", "key"});
  const std::string key = string_at(node, "key", where, "target");
  if (node.contains("nearest_to_hand")) {
    return std::make_shared<sa::NearestToHand>(string_at(node, "nearest_to_hand", where),
                                               number_at(node, "radius", where, 0.15), key);
  }
  if (node.contains("pointed_at")) {
    return std::make_shared<sa::PointedAt>(string_at(node, "pointed_at", where),
                                           number_at(node, "max_angle", where, 0.2), key);
  }
  if (node.contains("within_reach"))
    return std::make_shared<sa::WithinReach>(string_at(node, "within_reach", where), key);
  fail(where, "expected one of nearest_to_hand, pointed_at, within_reach");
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

sa::ActionLibrary parse_library(const json& doc, const std::string& where, const std::string& default_name) {
  check_keys(doc, where, {"library", "conditions", "segments"});
  sa::ActionLibrary library{string_at(doc, "library", where, default_name), {}, {}};
  if (doc.contains("conditions")) {
    if (!doc["conditions"].is_object()) fail(where + ".conditions", "expected a mapping of name: condition");
    for (const auto& [name, node] : doc["conditions"].items()) {
      const std::string at = where + ".conditions." + name;
      check_keys(node, at, {"parameters", "met", "segments", "sub_context"});
      if (!node.contains("met")) fail(at, "a condition needs 'met' (its evaluator)");
      sa::Condition::Spec spec{name, strings_at(node, "parameters", at), strings_at(node, "segments", at),
                               bindings(node.value("sub_context", json()), at + ".sub_context")};
      library.conditions.push_back(
          std::make_shared<YamlCondition>(std::move(spec), predicate(node["met"], at + ".met")));
    }
  }
  if (doc.contains("segments")) {
    if (!doc["segments"].is_object()) fail(where + ".segments", "expected a mapping of name: segment");
    for (const auto& [name, node] : doc["segments"].items()) {
      const std::string at = where + ".segments." + name;
      check_keys(node, at,
                 {"goal", "motion", "target", "target_class", "position", "parameters", "preconditions", "requires",
                  "context_generator", "timeout_ticks"});
      sa::MotionSpec motion;
      motion.motion = string_at(node, "motion", at);
      if (motion.motion.empty()) fail(at, "a segment needs 'motion'");
      motion.target_key =
          node.contains("target") && node["target"].is_null() ? "" : string_at(node, "target", at, "target");
      motion.target_class = string_at(node, "target_class", at);
      motion.position_key = string_at(node, "position", at);
      if (node.contains("parameters")) {
        if (!node["parameters"].is_object()) fail(at + ".parameters", "expected a mapping of parameter: context key");
        for (const auto& [param, key] : node["parameters"].items()) {
          if (!key.is_string()) fail(at + ".parameters." + param, "expected a context key");
          motion.parameter_keys.emplace_back(param, key.get<std::string>());
        }
      }
      if (node.contains("timeout_ticks"))
        motion.timeout_ticks = static_cast<std::uint64_t>(number_at(node, "timeout_ticks", at, 0));
      std::vector<sa::Precondition> preconditions;
      if (node.contains("preconditions")) {
        if (!node["preconditions"].is_array()) fail(at + ".preconditions", "expected a list");
        for (std::size_t i = 0; i < node["preconditions"].size(); ++i) {
          const json& p = node["preconditions"][i];
          const std::string pat = at + ".preconditions[" + std::to_string(i) + "]";
          if (p.is_string()) {
            preconditions.emplace_back(p.get<std::string>());
            continue;
          }
          check_keys(p, pat, {"condition", "with"});
          preconditions.emplace_back(string_at(p, "condition", pat), bindings(p.value("with", json()), pat + ".with"));
        }
      }
      Predicate requires_;
      std::string requires_text;
      if (node.contains("requires")) {
        requires_ = predicate(node["requires"], at + ".requires");
        requires_text = node["requires"].dump();
      }
      sa::ActionSegment::Spec spec{name,
                                   string_at(node, "goal", at),
                                   std::move(preconditions),
                                   {},
                                   generator(node.value("context_generator", json()), at + ".context_generator")};
      library.segments.push_back(std::make_shared<YamlSegment>(std::move(spec), std::move(motion), std::move(requires_),
                                                               std::move(requires_text)));
    }
  }
  return library;
}

sa::ActionLibrary load(const selfsim::ComponentArgs& args) {
  const std::string& file = args.params.get_string("file");
  const json& inline_library = args.params.get_json("library");
  const std::string component = "component '" + args.name + "'";
  if (file.empty() == (inline_library.is_null() || inline_library.empty())) {
    throw sa::SegmentableActionsError(component + ": give exactly one of 'file' (a YAML action library) and 'library'");
  }
  if (!inline_library.is_null() && !inline_library.empty())
    return parse_library(inline_library, component + ": library", args.name);
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw sa::SegmentableActionsError(component + ": cannot read action library " + file);
  } catch (const YAML::Exception& e) {
    throw sa::SegmentableActionsError(file + ":" + std::to_string(e.mark.line + 1) + ":" +
                                      std::to_string(e.mark.column + 1) + ": malformed YAML: " + e.msg);
  }
  SourceMarks marks{file, {}};
  const json library = to_json(doc, &marks);
  MarksScope scope(marks);
  return parse_library(library, file, std::filesystem::path(file).stem().string());
}

class YamlLibrary final : public sa::ActionLibraryComponent {
 public:
  explicit YamlLibrary(const selfsim::ComponentArgs& args) : ActionLibraryComponent(args, load(args)) {}
};

}  // namespace

SELFSIM_PLUGIN(actions_yaml, "1.0.0") {
  auto params = sa::ActionLibraryComponent::common_params();
  params.push_back(selfsim::ParamSpec::Path("file", "", "A YAML action library (relative to the config)"));
  params.push_back(selfsim::ParamSpec::Json("library", nullptr, "An action library written inline instead of 'file'"));
  registrar.add<YamlLibrary>("actions.yaml",
                             "An action library written in YAML: conditions and segments without compiling", params);
}
