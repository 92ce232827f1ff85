#include "selfsim/perception_system/percept_tree.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "selfsim/config/yaml_reader.hpp"

namespace selfsim::perception_system {

int PerceptTree::add(std::unique_ptr<Percept> percept, int parent, double pass_threshold) {
  if (!percept) throw Error("a percept tree node needs a percept");
  if (!(pass_threshold >= 0.0 && pass_threshold <= 1.0)) {
    throw Error("percept '" + percept->name() + "': pass threshold must be in [0, 1]");
  }
  if (parent != kRoot && (parent < 0 || static_cast<std::size_t>(parent) >= nodes_.size())) {
    throw Error("percept '" + percept->name() + "': parent index " + std::to_string(parent) + " is not in the tree");
  }
  for (const auto& n : nodes_) {
    if (n.percept->name() == percept->name()) {
      throw Error("the percept tree already has a percept named '" + percept->name() + "'");
    }
  }
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(Node{std::move(percept), pass_threshold, {}});
  (parent == kRoot ? roots_ : nodes_[static_cast<std::size_t>(parent)].children).push_back(index);
  return index;
}

void PerceptTree::visit(int index, const PerceptDatum& datum, PerceptCollection& out) const {
  const Node& node = nodes_[static_cast<std::size_t>(index)];
  double m = node.percept->evaluate(datum, out);
  m = std::isfinite(m) ? std::clamp(m, 0.0, 1.0) : 0.0;
  out.evaluations.push_back({node.percept->name(), m});
  if (m < node.pass || m <= 0.0) return;
  for (int child : node.children) visit(child, datum, out);
}

void PerceptTree::evaluate(const PerceptDatum& datum, PerceptCollection& out) const {
  out.sensor = datum.sensor;
  out.modality = datum.modality;
  out.t = datum.t;
  out.evaluations.clear();
  out.position.reset();
  out.object_class.clear();
  out.colour.reset();
  out.colour_name.clear();
  out.colour_match = 0.0;
  out.lit.reset();
  out.agent.clear();
  out.id_hint = datum.id_hint;
  out.confidence = datum.confidence;
  out.values = datum.values;
  for (int root : roots_) visit(root, datum, out);
}

PerceptCollection PerceptTree::evaluate(const PerceptDatum& datum) const {
  PerceptCollection out;
  evaluate(datum, out);
  return out;
}

std::string PerceptTree::outline() const {
  std::string out;
  auto walk = [&](auto&& self, int index, int depth) -> void {
    const Node& n = nodes_[static_cast<std::size_t>(index)];
    out += std::string(static_cast<std::size_t>(depth) * 2, ' ') + n.percept->name() + "\n";
    for (int c : n.children) self(self, c, depth + 1);
  };
  for (int r : roots_) walk(walk, r, 0);
  return out;
}

namespace {

nlohmann::json yaml_to_json(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Sequence: {
      auto out = nlohmann::json::array();
      for (const auto& item : node) out.push_back(yaml_to_json(item));
      return out;
    }
    case YAML::NodeType::Map: {
      auto out = nlohmann::json::object();
      for (const auto& kv : node) out[kv.first.Scalar()] = yaml_to_json(kv.second);
      return out;
    }
    case YAML::NodeType::Scalar: {
      if (node.Tag() == "!") return node.Scalar();  // quoted: a string
      bool b = false;
      if (YAML::convert<bool>::decode(node, b)) return b;
      double d = 0.0;
      if (YAML::convert<double>::decode(node, d)) return d;
      return node.Scalar();
    }
    default:
      return nullptr;
  }
}

class TreeBuilder {
 public:
  explicit TreeBuilder(const PerceptFactory& factory) : factory_(factory) {}

  // YAML: a node mapping. Its problems, and those its percept's kind finds in its
  // parameters, go to `r`; a node that cannot be built still has its children checked.
  void add_yaml(YamlReader& r, const YAML::Node& node, int parent) {
    if (!node.IsMap()) {
      r.problem(node, "a percept must be a mapping with a 'kind'");
      return;
    }
    const SourceLocation where = r.at(node);
    std::string kind, name;
    double pass = 0.5;
    YAML::Node children;
    auto params = nlohmann::json::object();
    std::map<std::string, SourceLocation> locations;
    bool readable = true;
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      const SourceLocation key_at = r.at(kv.first);
      if (key == "kind" || key == "name") {
        if (!kv.second.IsScalar()) {
          r.problem(key_at, "'" + key + "' must be a string");
          readable = false;
          continue;
        }
        (key == "kind" ? kind : name) = kv.second.Scalar();
      } else if (key == "pass") {
        double d = 0.0;
        if (!kv.second.IsScalar() || !YAML::convert<double>::decode(kv.second, d) || !(d >= 0.0 && d <= 1.0)) {
          r.problem(key_at, "'pass' must be a number in [0, 1]");
          continue;
        }
        pass = d;
      } else if (key == "children") {
        if (!kv.second.IsSequence()) {
          r.problem(key_at, "'children' must be a list of percepts");
          continue;
        }
        children = kv.second;
      } else {
        params[key] = yaml_to_json(kv.second);
        locations[key] = key_at;
      }
    }
    int index = PerceptTree::kRoot;
    if (readable) {
      try {
        index = add(kind, name, pass, PerceptParams(params, locations, where), where, parent);
      } catch (const InputError& e) {
        r.problem(e.where(), e.message());  // at the parameter, or at the node
      }
    }
    if (children) {
      for (const auto& child : children) add_yaml(r, child, index);
    }
  }

  // JSON: the same structure, located by its path.
  void add_json(const nlohmann::json& node, const SourceLocation& base, const std::string& path, int parent_index) {
    const SourceLocation& where = base;
    if (!node.is_object()) throw InputError(where, path + ": a percept must be a mapping with a 'kind'");
    std::string kind, name;
    double pass = 0.5;
    const nlohmann::json* children = nullptr;
    auto params = nlohmann::json::object();
    std::map<std::string, SourceLocation> locations;
    for (const auto& [key, value] : node.items()) {
      if (key == "kind" || key == "name") {
        if (!value.is_string()) throw InputError(where, path + "." + key + ": must be a string");
        (key == "kind" ? kind : name) = value.get<std::string>();
      } else if (key == "pass") {
        if (!value.is_number() || !(value.get<double>() >= 0.0 && value.get<double>() <= 1.0)) {
          throw InputError(where, path + ".pass: must be a number in [0, 1]");
        }
        pass = value.get<double>();
      } else if (key == "children") {
        if (!value.is_array()) throw InputError(where, path + ".children: must be a list of percepts");
        children = &value;
      } else {
        params[key] = value;
      }
    }
    int index = 0;
    try {
      index = add(kind, name, pass, PerceptParams(params, locations, where), where, parent_index);
    } catch (const InputError& e) {
      throw InputError(where, path + ": " + e.message());
    }
    if (children) {
      for (std::size_t i = 0; i < children->size(); ++i) {
        add_json((*children)[i], base, path + ".children[" + std::to_string(i) + "]", index);
      }
    }
  }

  [[nodiscard]] PerceptTree take() { return std::move(tree_); }

 private:
  int add(const std::string& kind, std::string name, double pass, const PerceptParams& params,
          const SourceLocation& where, int parent) {
    if (kind.empty()) throw InputError(where, "a percept needs a 'kind'");
    if (name.empty()) name = kind;
    auto percept = factory_.build(kind, name, params);
    try {
      return tree_.add(std::move(percept), parent, pass);
    } catch (const InputError&) {
      throw;
    } catch (const Error& e) {
      throw InputError(where, e.what());
    }
  }

  const PerceptFactory& factory_;
  PerceptTree tree_;
};

}  // namespace

PerceptTree parse_percept_tree(const std::string& text, const std::string& file, const PerceptFactory& factory) {
  YamlReader r(file);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(r.at(e.mark), "is not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) r.stop(root, "a percept tree file needs a top-level 'percepts' list");
  r.check_map(root, "the percept tree file", {"percepts"});
  const YAML::Node list = root["percepts"];
  if (!list) r.stop(root, "a percept tree file needs a top-level 'percepts' list");
  if (!list.IsSequence()) r.stop(list, "'percepts' must be a list of percepts");
  TreeBuilder builder(factory);
  try {
    for (const auto& node : list) builder.add_yaml(r, node, PerceptTree::kRoot);
  } catch (const YAML::Exception& e) {
    r.problem(r.at(e.mark), e.msg);
  }
  r.throw_if_problems();
  return builder.take();
}

PerceptTree load_percept_tree(const std::string& path, const PerceptFactory& factory) {
  std::ifstream in(path);
  if (!in) throw InputError(SourceLocation{path, 0, 0}, "percept tree file cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  return parse_percept_tree(text.str(), path, factory);
}

PerceptTree build_percept_tree(const nlohmann::json& tree, const SourceLocation& where, const PerceptFactory& factory) {
  const nlohmann::json* list = &tree;
  if (tree.is_object()) {
    auto it = tree.find("percepts");
    if (it == tree.end()) throw InputError(where, "a percept tree needs a 'percepts' list");
    list = &*it;
  }
  if (!list->is_array()) throw InputError(where, "'percepts' must be a list of percepts");
  TreeBuilder builder(factory);
  for (std::size_t i = 0; i < list->size(); ++i) {
    builder.add_json((*list)[i], where, "percepts[" + std::to_string(i) + "]", PerceptTree::kRoot);
  }
  return builder.take();
}

}  // namespace selfsim::perception_system
