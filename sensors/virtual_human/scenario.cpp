#include "scenario.hpp"

#include <fstream>
#include <sstream>

#include "selfsim/config/yaml_reader.hpp"

namespace selfsim::virtual_human {
namespace {

struct StepSchema {
  const char* key;
  StepKind kind;
  std::vector<std::string> options;
};

const std::vector<StepSchema>& schemas() {
  static const std::vector<StepSchema> s = {
      {"press", StepKind::Press, {"slip", "hold"}},
      {"press_air", StepKind::PressAir, {"hold"}},
      {"slide", StepKind::Slide, {"distance", "slip", "hold"}},
      {"wave", StepKind::Wave, {}},
      {"point", StepKind::Point, {"hold"}},
      {"pause", StepKind::Pause, {}},
      {"face", StepKind::Face, {"seconds", "intensity"}},
      {"imitate", StepKind::Imitate, {"delay", "distraction_rate"}},
  };
  return s;
}

std::vector<std::string> motion_keys() {
  std::vector<std::string> keys;
  for (const auto& s : schemas()) keys.push_back(s.key);
  return keys;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

void read_step(YamlReader& r, const YAML::Node& node, std::size_t index, std::vector<ScenarioStep>& out) {
  const std::string what = "step " + std::to_string(index + 1);
  if (!node.IsMap()) {
    r.problem(node, what + " must be a mapping such as {press: blue}; the motions are " + joined(motion_keys()));
    return;
  }
  const StepSchema* schema = nullptr;
  YAML::Node value;
  for (const auto& kv : node) {
    for (const auto& s : schemas()) {
      if (kv.first.Scalar() == s.key) {
        if (schema != nullptr) {
          r.problem(kv.first, what + " has two motions, '" + schema->key + "' and '" + s.key + "': one per step");
          return;
        }
        schema = &s;
        value = kv.second;
      }
    }
  }
  if (schema == nullptr) {
    std::string sentence = what + " names no motion";
    const std::string first = node.begin()->first.Scalar();
    if (auto near = nearest_name(first, motion_keys())) sentence += " ('" + first + "': did you mean '" + *near + "'?)";
    r.problem(node, sentence + "; the motions are " + joined(motion_keys()));
    return;
  }
  std::vector<std::string> known = schema->options;
  known.push_back(schema->key);
  if (!r.check_map(node, what + " (" + schema->key + ")", known)) return;

  ScenarioStep step;
  step.kind = schema->kind;
  step.where = r.at(node);
  const std::string key = schema->key;
  switch (step.kind) {
    case StepKind::Press:
    case StepKind::Slide:
    case StepKind::Point:
      r.identifier(value, key, what, step.object);
      break;
    case StepKind::PressAir:
      r.vec3(value, key, what, step.point);
      break;
    case StepKind::Wave: {
      double cycles = 0;
      if (r.number(value, key, what, cycles)) {
        if (cycles < 1 || cycles > 50 || cycles != std::floor(cycles)) {
          r.problem(value, "'wave' of " + what + " is the number of cycles, a whole number from 1 to 50, not " +
                               format_number(cycles));
        }
        step.cycles = static_cast<int>(cycles);
      }
      break;
    }
    case StepKind::Pause:
    case StepKind::Imitate:
      if (r.number(value, key, what, step.seconds) && !(step.seconds > 0)) {
        r.problem(value, "'" + key + "' of " + what + " is a duration in seconds and must be positive");
      }
      break;
    case StepKind::Face:
      r.identifier(value, key, what, step.expression);
      break;
  }
  r.number_at_least(node, "slip", what, step.slip, 0.0, false);
  r.number_at_least(node, "hold", what, step.hold, 0.0, false);
  r.number_at_least(node, "distance", what, step.distance, 0.0, true);
  if (step.distance > 0.5) r.problem(node["distance"], "'distance' of " + what + " must be at most 0.5 m");
  r.number_at_least(node, "seconds", what, step.seconds, 0.0, true);
  r.number_at_least(node, "delay", what, step.delay, 0.0, false);
  r.number_at_least(node, "distraction_rate", what, step.distraction_rate, 0.0, false);
  r.number_at_least(node, "intensity", what, step.intensity, 0.0, false);
  if (step.intensity > 1.0) r.problem(node["intensity"], "'intensity' of " + what + " must be in [0, 1]");
  out.push_back(step);
}

}  // namespace

const char* to_string(StepKind kind) {
  switch (kind) {
    case StepKind::Press:
      return "press";
    case StepKind::PressAir:
      return "press_air";
    case StepKind::Slide:
      return "slide";
    case StepKind::Wave:
      return "wave";
    case StepKind::Point:
      return "point";
    case StepKind::Pause:
      return "pause";
    case StepKind::Face:
      return "face";
    case StepKind::Imitate:
      return "imitate";
  }
  return "?";
}

Scenario Scenario::load(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(SourceLocation{file.string(), 0, 0}, "cannot open the scenario file");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), file.string(), file.parent_path());
}

Scenario Scenario::parse(const std::string& text, const std::string& source, const std::filesystem::path& folder) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(SourceLocation{source, e.mark.line + 1, e.mark.column + 1}, "malformed YAML: " + e.msg);
  }
  YamlReader r(source);
  Scenario s;
  s.file = source;
  if (r.check_map(root, "the scenario", {"description", "world", "steps", "repeat"})) {
    if (auto d = YamlReader::field(root, "description"); d.IsDefined())
      r.string(d, "description", "the scenario", s.description);
    if (auto w = YamlReader::field(root, "world"); w.IsDefined()) {
      std::string path;
      if (r.string(w, "world", "the scenario", path)) s.world = (folder / path).lexically_normal();
    }
    double repeat = 1;
    if (auto n = YamlReader::field(root, "repeat"); n.IsDefined() && r.number(n, "repeat", "the scenario", repeat)) {
      if (repeat < 1 || repeat != std::floor(repeat)) r.problem(n, "'repeat' must be a whole number of at least 1");
      s.repeat = static_cast<int>(repeat);
    }
    YAML::Node steps = YamlReader::field(root, "steps");
    if (!steps.IsDefined()) {
      r.problem(root, "the scenario has no 'steps'");
    } else if (!steps.IsSequence() || steps.size() == 0) {
      r.problem(steps, "'steps' must be a list of motions such as - {press: blue}");
    } else {
      for (std::size_t i = 0; i < steps.size(); ++i) read_step(r, steps[i], i, s.steps);
    }
  }
  if (!r.problems().empty()) {
    std::string all;
    for (const auto& p : r.problems()) all += (all.empty() ? "" : "\n") + p;
    throw InputError(SourceLocation{source, 0, 0}, "the scenario has " + std::to_string(r.problems().size()) +
                                                       (r.problems().size() == 1 ? " problem:\n" : " problems:\n") +
                                                       all);
  }
  return s;
}

bool Scenario::needs_robot() const {
  for (const auto& step : steps) {
    if (step.kind == StepKind::Imitate) return true;
  }
  return false;
}

void Scenario::check_names(const std::vector<std::string>& objects, const std::vector<std::string>& expressions) const {
  std::vector<std::string> problems;
  const auto unknown = [&](const ScenarioStep& step, const std::string& what, const std::string& name,
                           const std::vector<std::string>& known, const std::string& where_known) {
    std::string sentence =
        step.where.str() + ": " + to_string(step.kind) + " names " + what + " '" + name + "', which " + where_known;
    if (auto near = nearest_name(name, known)) sentence += " (did you mean '" + *near + "'?)";
    sentence += known.empty() ? "" : "; the known ones are " + joined(known);
    problems.push_back(sentence);
  };
  for (const auto& step : steps) {
    if ((step.kind == StepKind::Press || step.kind == StepKind::Slide || step.kind == StepKind::Point) &&
        std::find(objects.begin(), objects.end(), step.object) == objects.end()) {
      unknown(step, "the object", step.object, objects, "the world does not have");
    }
    if (step.kind == StepKind::Face &&
        std::find(expressions.begin(), expressions.end(), step.expression) == expressions.end()) {
      unknown(step, "the expression", step.expression, expressions, "the face does not know");
    }
  }
  if (!problems.empty()) {
    std::string all;
    for (const auto& p : problems) all += (all.empty() ? "" : "\n") + p;
    throw InputError(SourceLocation{file, 0, 0}, "the scenario has " + std::to_string(problems.size()) +
                                                     (problems.size() == 1 ? " problem:\n" : " problems:\n") + all);
  }
}

}  // namespace selfsim::virtual_human
