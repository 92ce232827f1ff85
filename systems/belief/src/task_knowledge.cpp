#include "selfsim/belief_system/task_knowledge.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "selfsim/config/yaml_reader.hpp"
#include "selfsim/util/error.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim::belief_system {

const ObjectKnowledge* TaskKnowledge::find(std::string_view colour) const {
  auto it = std::lower_bound(objects.begin(), objects.end(), colour,
                             [](const ObjectKnowledge& o, std::string_view key) { return o.colour < key; });
  return it != objects.end() && it->colour == colour ? &*it : nullptr;
}

namespace {

struct Read {
  ObjectKnowledge knowledge;
  YAML::Node locks, locked_by;  // where each relation was written (undefined: not written)
};

// The colour a relation names, checked against the listed ones; "" when it is wrong.
std::string related(YamlReader& r, const YAML::Node& node, const std::string& key, const std::string& colour,
                    const std::map<std::string, Read>& listed) {
  const std::string what = "colour '" + colour + "'";
  std::string other;
  if (!r.identifier(node, key, what, other)) return "";
  if (other == colour) {
    r.problem(node, "colour '" + colour + "' " + (key == "locks" ? "locks" : "is locked by") + " itself");
    return "";
  }
  if (listed.count(other) == 0) {
    std::vector<std::string> names;
    for (const auto& [name, read] : listed) names.push_back(name);
    std::string sentence = "'" + key + "' of " + what + " names colour '" + other + "', which is not in 'objects'";
    if (auto near = nearest_name(other, names)) sentence += " (did you mean '" + *near + "'?)";
    r.problem(node, sentence);
    return "";
  }
  return other;
}

std::optional<SlidingKnowledge> read_slides(YamlReader& r, const YAML::Node& node, const std::string& colour_what) {
  const std::string what = "'slides' of " + colour_what;
  if (!r.check_map(node, what, {"closed_at", "toward", "open_after"})) return std::nullopt;
  SlidingKnowledge k;
  bool ok = true;
  if (r.missing(node, "closed_at", what) || !r.vec3(node["closed_at"], "closed_at", what, k.closed_at)) ok = false;
  if (YamlReader::field(node, "toward") && r.vec3(node["toward"], "toward", what, k.toward)) {
    if (std::abs(k.toward.z()) > 1e-9 || k.toward.norm() < 1e-9) {
      r.problem(node["toward"], "'toward' of " + what + " must be a horizontal direction such as [0, 1, 0]");
      ok = false;
    } else {
      k.toward.normalize();
    }
  }
  if (r.missing(node, "open_after", what)) {
    ok = false;
  } else {
    r.number_at_least(node, "open_after", what, k.open_after, 0.0, true);
  }
  if (!ok) return std::nullopt;
  return k;
}

}  // namespace

TaskKnowledge load_task_knowledge(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError({file.string()}, "cannot read the task knowledge file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError({file.string()}, "cannot read the task knowledge file");
  return parse_task_knowledge(text.str(), file.string());
}

TaskKnowledge parse_task_knowledge(const std::string& yaml, const std::string& source_name) {
  YamlReader r(source_name);
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(r.at(e.mark), e.msg);
  }
  if (!root.IsMap()) r.stop(root, "a task knowledge file is a mapping with 'objects' (and 'description')");
  r.check_map(root, "a task knowledge file", {"description", "objects"});
  TaskKnowledge task;
  task.source = source_name;
  if (const YAML::Node d = YamlReader::field(root, "description")) {
    r.string(d, "description", "the task knowledge file", task.description);
  }
  const YAML::Node list = YamlReader::field(root, "objects");
  if (!list.IsMap() || list.size() == 0) {
    r.stop(list.IsDefined() ? list : root,
           "'objects' must be a mapping from colours to {class, locks}, e.g. red: {class: lock, locks: blue}");
  }

  // First every colour, so that relations may name colours listed after them.
  std::map<std::string, Read> listed;
  std::vector<std::pair<std::string, YAML::Node>> order;
  for (const auto& kv : list) {
    std::string colour;
    if (!r.identifier(kv.first, "objects", "the task knowledge file", colour)) continue;
    if (listed.count(colour)) {
      r.problem(kv.first, "colour '" + colour + "' is listed twice in 'objects'");
      continue;
    }
    Read read;
    read.knowledge.colour = colour;
    const std::string what = "colour '" + colour + "'";
    read.knowledge.name = colour;
    if (r.check_map(kv.second, what, {"class", "locks", "locked_by", "name", "slides"})) {
      if (!r.missing(kv.second, "class", what)) {
        r.identifier(kv.second["class"], "class", what, read.knowledge.object_class);
      }
      if (const YAML::Node n = YamlReader::field(kv.second, "name")) r.identifier(n, "name", what, read.knowledge.name);
      if (const YAML::Node s = YamlReader::field(kv.second, "slides")) read.knowledge.slides = read_slides(r, s, what);
      read.locks = YamlReader::field(kv.second, "locks");
      read.locked_by = YamlReader::field(kv.second, "locked_by");
    }
    order.emplace_back(colour, kv.first);
    listed.emplace(colour, std::move(read));
  }

  // Then the relations, filled on both ends.
  auto link = [&](const std::string& lock, const std::string& locked, const YAML::Node& where) {
    ObjectKnowledge& l = listed.at(lock).knowledge;
    ObjectKnowledge& b = listed.at(locked).knowledge;
    if (!l.locks.empty() && l.locks != locked) {
      r.problem(where, "colour '" + lock + "' would lock both '" + l.locks + "' and '" + locked +
                           "' (a lock locks one object)");
      return;
    }
    if (!b.locked_by.empty() && b.locked_by != lock) {
      r.problem(where, "colour '" + locked + "' would be locked by both '" + b.locked_by + "' and '" + lock +
                           "' (an object has one lock)");
      return;
    }
    l.locks = locked;
    b.locked_by = lock;
  };
  for (const auto& [colour, key] : order) {
    const Read& read = listed.at(colour);
    if (read.locks.IsDefined()) {
      const std::string other = related(r, read.locks, "locks", colour, listed);
      if (!other.empty()) link(colour, other, read.locks);
    }
    if (read.locked_by.IsDefined()) {
      const std::string other = related(r, read.locked_by, "locked_by", colour, listed);
      if (!other.empty()) link(other, colour, read.locked_by);
    }
  }
  std::map<std::string, std::string> named;  // name -> colour
  for (const auto& [colour, key] : order) {
    const std::string& name = listed.at(colour).knowledge.name;
    auto [it, fresh] = named.emplace(name, colour);
    if (!fresh) r.problem(key, "colours '" + it->second + "' and '" + colour + "' are both named '" + name + "'");
  }
  r.throw_if_problems();
  for (auto& [colour, read] : listed) task.objects.push_back(std::move(read.knowledge));  // ascending colour
  return task;
}

}  // namespace selfsim::belief_system
