// PoseGraph: the YAML reader and the two views.
#include "selfsim/motor_system/pose_graph.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include "selfsim/config/yaml_reader.hpp"
#include "selfsim/motor_system/error.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim::motor_system {

const char* to_string(Interpolation interpolation) noexcept {
  switch (interpolation) {
    case Interpolation::MinimumJerk:
      return "minimum_jerk";
    case Interpolation::Smooth:
      return "smooth";
    case Interpolation::Linear:
      return "linear";
  }
  return "?";
}

double interpolate(Interpolation interpolation, double tau) noexcept {
  tau = std::clamp(tau, 0.0, 1.0);
  switch (interpolation) {
    case Interpolation::MinimumJerk:
      return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
    case Interpolation::Smooth:
      return tau * tau * (3.0 - 2.0 * tau);
    case Interpolation::Linear:
      return tau;
  }
  return tau;
}

double peak_speed_factor(Interpolation interpolation) noexcept {
  switch (interpolation) {
    case Interpolation::MinimumJerk:
      return 1.875;
    case Interpolation::Smooth:
      return 1.5;
    case Interpolation::Linear:
      return 1.0;
  }
  return 1.0;
}

std::optional<std::size_t> PoseGraph::find_pose(std::string_view name) const {
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    if (poses_[i].name == name) return i;
  }
  return std::nullopt;
}

std::optional<std::size_t> PoseGraph::find_movement(std::string_view name) const {
  for (std::size_t i = 0; i < movements_.size(); ++i) {
    if (movements_[i].name == name) return i;
  }
  return std::nullopt;
}

std::vector<std::string> PoseGraph::pose_names() const {
  std::vector<std::string> out;
  for (const auto& p : poses_) out.push_back(p.name);
  return out;
}

std::vector<std::string> PoseGraph::movement_names() const {
  std::vector<std::string> out;
  for (const auto& m : movements_) out.push_back(m.name);
  return out;
}

const std::vector<std::size_t>& PoseGraph::pose_successors(std::size_t pose) const { return pose_successors_.at(pose); }
const std::vector<std::size_t>& PoseGraph::movement_successors(std::size_t movement) const {
  return movement_successors_.at(movement);
}
const std::vector<std::size_t>& PoseGraph::movements_through(std::size_t pose) const {
  return movements_through_.at(pose);
}

std::string PoseGraph::configuration(std::size_t pose, const PoseParameters& parameters,
                                     Eigen::Ref<Eigen::VectorXd> out) const {
  const Pose& p = poses_.at(pose);
  if (!p.blended()) {
    out = p.configuration;
    return {};
  }
  const auto& ranges = p.blend->ranges();
  Eigen::VectorXd values(static_cast<Eigen::Index>(ranges.size()));
  for (std::size_t k = 0; k < ranges.size(); ++k) {
    auto it = parameters.find(ranges[k].name);
    if (it == parameters.end()) {
      return "blended pose '" + p.name + "' needs parameter '" + ranges[k].name + "'";
    }
    values[static_cast<Eigen::Index>(k)] = it->second;
  }
  if (std::string problem = p.blend->check(values); !problem.empty()) return problem;
  p.blend->evaluate(values, out);
  return {};
}

void PoseGraph::build_views() {
  const std::size_t n = poses_.size();
  std::vector<std::set<std::size_t>> succ(n);
  std::vector<std::set<std::size_t>> through(n);
  std::set<std::size_t> entries, exits;
  for (std::size_t m = 0; m < movements_.size(); ++m) {
    const auto& steps = movements_[m].steps;
    for (std::size_t s = 0; s < steps.size(); ++s) {
      through[steps[s].pose].insert(m);
      if (s > 0) succ[steps[s - 1].pose].insert(steps[s].pose);
    }
    entries.insert(steps.front().pose);
    exits.insert(steps.back().pose);
  }
  exits.insert(rest_);
  for (std::size_t from : exits) {
    for (std::size_t to : entries) {
      if (from != to) succ[from].insert(to);
    }
  }
  pose_successors_.assign(n, {});
  movements_through_.assign(n, {});
  for (std::size_t i = 0; i < n; ++i) {
    pose_successors_[i].assign(succ[i].begin(), succ[i].end());
    movements_through_[i].assign(through[i].begin(), through[i].end());
  }
  movement_successors_.assign(movements_.size(), {});
  for (std::size_t a = 0; a < movements_.size(); ++a) {
    const std::size_t last = movements_[a].steps.back().pose;
    for (std::size_t b = 0; b < movements_.size(); ++b) {
      const std::size_t first = movements_[b].steps.front().pose;
      const auto& s = pose_successors_[last];
      if (last == first || std::binary_search(s.begin(), s.end(), first)) movement_successors_[a].push_back(b);
    }
  }
}

// ---------------------------------------------------------------------------------------
// The reader. It collects every problem of a file with its file:line:column (YamlReader)
// and throws them at once as one InputError; a mistake that leaves nothing to check (the
// file is not a mapping, it has no poses, the rest pose is unknown) stops it there.

class PoseGraphReader {
 public:
  PoseGraphReader(std::string source, const robot::RobotModel& model) : r_(std::move(source)), model_(model) {}

  PoseGraph read(const YAML::Node& root) {
    PoseGraph g;
    g.dof_ = model_.dof();
    if (!root.IsMap()) r_.stop(root, "a pose graph file must be a mapping with poses and movements");
    check_keys(root, {"robot", "rest", "poses", "blended", "babbling", "held_out", "movements"}, "the pose graph");
    const YAML::Node poses = root["poses"];
    if (!poses || !poses.IsMap() || poses.size() == 0) {
      r_.stop(root, "the pose graph needs a 'poses' mapping with at least one pose");
    }
    // Fixed poses may build on one another ('base'), so read them in dependency order.
    for (const auto& kv : poses) declare(kv.first, g);
    // Joints a pose does not name keep the rest pose's values, so the rest pose comes first.
    rest_name_ = "rest";
    if (root["rest"]) {
      const auto name = scalar(root["rest"], "rest");
      if (!name) r_.throw_if_problems();
      rest_name_ = *name;
    }
    if (!pose_ref(root["rest"] ? root["rest"] : poses, rest_name_, g)) r_.throw_if_problems();
    resolve(rest_name_, poses, g);
    for (const auto& kv : poses) {
      if (g.find_pose(kv.first.Scalar())) resolve(kv.first.Scalar(), poses, g);
    }
    if (const YAML::Node blended = root["blended"]) {
      if (!blended.IsMap()) {
        r_.problem(blended, "'blended' must be a mapping from names to blended poses");
      } else {
        for (const auto& kv : blended) {
          if (declare(kv.first, g)) read_blend(kv.first.Scalar(), kv.second, g);
        }
      }
    }
    g.rest_ = *g.find_pose(rest_name_);
    if (const YAML::Node babbling = root["babbling"]) read_zone_poses(babbling, "babbling", g.babbling_, g);
    if (const YAML::Node held_out = root["held_out"]) read_zone_poses(held_out, "held_out", g.held_out_, g);
    const YAML::Node movements = root["movements"];
    if (!movements || !movements.IsMap() || movements.size() == 0) {
      r_.problem(root, "the pose graph needs a 'movements' mapping with at least one movement");
    } else {
      for (const auto& kv : movements) read_movement(kv.first, kv.second, g);
    }
    r_.throw_if_problems();
    g.build_views();
    return g;
  }

 private:
  void check_keys(const YAML::Node& map, const std::vector<std::string>& known, const std::string& what) {
    (void)r_.check_map(map, what, known);
  }

  std::optional<std::string> scalar(const YAML::Node& node, const std::string& what) {
    if (!node.IsScalar()) {
      r_.problem(node, "'" + what + "' must be a name");
      return std::nullopt;
    }
    return node.Scalar();
  }

  std::optional<double> number(const YAML::Node& node, const std::string& what) {
    double v = 0.0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || !std::isfinite(v)) {
      r_.problem(node, what + " must be a finite number");
      return std::nullopt;
    }
    return v;
  }

  // Whether the name is new (a pose named twice is reported and read once).
  bool declare(const YAML::Node& key, PoseGraph& g) {
    const std::string name = key.Scalar();
    if (name.empty()) {
      r_.problem(key, "a pose needs a name");
      return false;
    }
    if (g.find_pose(name)) {
      r_.problem(key, "pose '" + name + "' is defined twice");
      return false;
    }
    Pose p;
    p.name = name;
    g.poses_.push_back(std::move(p));
    marks_[name] = key;
    return true;
  }

  std::optional<std::size_t> pose_ref(const YAML::Node& at, const std::string& name, const PoseGraph& g) {
    if (auto i = g.find_pose(name)) return *i;
    std::string message = "unknown pose '" + name + "'";
    if (auto near = nearest_name(name, g.pose_names())) message += " (did you mean '" + *near + "'?)";
    r_.problem(at, message);
    return std::nullopt;
  }

  // A pose reference written as a name.
  std::optional<std::size_t> named_pose(const YAML::Node& node, const std::string& what, const PoseGraph& g) {
    const auto name = scalar(node, what);
    return name ? pose_ref(node, *name, g) : std::nullopt;
  }

  // Joint values over a base configuration; checks names and limits. A joint in error
  // keeps its base value.
  Eigen::VectorXd joints(const YAML::Node& map, Eigen::VectorXd base, const std::string& owner) {
    if (!map.IsMap()) {
      r_.problem(map, owner + ": joint values must be a mapping from joint names to positions");
      return base;
    }
    for (const auto& kv : map) {
      const std::string joint = kv.first.Scalar();
      const auto dof = model_.find_dof(joint);
      if (!dof) {
        // A fixed or mimic joint is a joint of the robot, however close its name is to another's.
        if (model_.find_joint(joint)) {
          r_.problem(kv.first, owner + ": joint '" + joint + "' does not move on its own (fixed or mimic)");
          continue;
        }
        std::string message = owner + ": unknown joint '" + joint + "' (robot " + model_.name() + ")";
        if (auto near = nearest_name(joint, model_.dof_names())) message += " (did you mean '" + *near + "'?)";
        r_.problem(kv.first, message);
        continue;
      }
      const auto v = number(kv.second, owner + ": " + joint);
      if (!v) continue;
      const auto k = static_cast<Eigen::Index>(*dof);
      if (*v < model_.lower_limits()[k] || *v > model_.upper_limits()[k]) {
        std::ostringstream m;
        m << owner << ": " << joint << " = " << *v << " is outside its limits [" << model_.lower_limits()[k] << ", "
          << model_.upper_limits()[k] << "]";
        r_.problem(kv.second, m.str());
        continue;
      }
      base[k] = *v;
    }
    return base;
  }

  void resolve(const std::string& name, const YAML::Node& poses, PoseGraph& g) {
    const std::size_t index = *g.find_pose(name);
    if (static_cast<std::size_t>(g.poses_[index].configuration.size()) == g.dof_) return;
    if (resolving_.count(name)) {
      r_.problem(marks_[name], "pose '" + name + "' is its own base (a cycle of 'base')");
      return;
    }
    resolving_.insert(name);
    const YAML::Node node = poses[name];
    Eigen::VectorXd base = name == rest_name_ ? model_.neutral_configuration() : rest_configuration(g);
    YAML::Node values = node;
    if (node.IsNull()) values = YAML::Node(YAML::NodeType::Map);
    if (node.IsMap() && (node["joints"] || node["base"])) {
      check_keys(node, {"base", "joints"}, "pose '" + name + "'");
      if (node["base"]) {
        if (name == rest_name_) {
          // Every other pose starts from the rest pose, so the rest pose cannot start from one.
          r_.problem(node["base"], "the rest pose '" + name + "' cannot have a base: the other poses start from it");
        } else if (const auto b = named_pose(node["base"], "base", g)) {
          resolve(g.poses_[*b].name, poses, g);
          // A base in a cycle has no configuration yet (the cycle is reported): start from the rest pose.
          if (static_cast<std::size_t>(g.poses_[*b].configuration.size()) == g.dof_) base = g.poses_[*b].configuration;
        }
      }
      values = node["joints"] ? node["joints"] : YAML::Node(YAML::NodeType::Map);
    }
    g.poses_[index].configuration = joints(values, base, "pose '" + name + "'");
    resolving_.erase(name);
  }

  // Builds the blend only when the whole of it reads without a problem, so that one
  // mistake is not reported again as a blend that cannot blend.
  void read_blend(const std::string& name, const YAML::Node& node, PoseGraph& g) {
    const std::string owner = "blended pose '" + name + "'";
    if (!node.IsMap()) {
      r_.problem(node, owner + " must be a mapping with parameters and examples");
      return;
    }
    const std::size_t problems_before = r_.problems().size();
    check_keys(node, {"parameters", "examples", "base"}, owner);
    const YAML::Node params = node["parameters"];
    if (!params || !params.IsMap() || params.size() == 0) {
      r_.problem(node, owner + " needs 'parameters': a mapping from each parameter to its range [lower, upper]");
      return;
    }
    std::vector<ParameterRange> ranges;
    for (const auto& kv : params) {
      const YAML::Node& range_node = kv.second;
      const std::string parameter = kv.first.Scalar();
      if (!range_node.IsSequence() || range_node.size() != 2) {
        r_.problem(range_node, owner + ": the range of '" + parameter + "' must be [lower, upper]");
        continue;
      }
      const auto lower = number(range_node[0], "a range bound");
      const auto upper = number(range_node[1], "a range bound");
      if (!lower || !upper) continue;
      if (!(*upper > *lower)) {
        r_.problem(range_node, owner + ": the range of '" + parameter + "' is empty (lower >= upper)");
        continue;
      }
      ranges.push_back(ParameterRange{parameter, *lower, *upper});
    }
    if (ranges.size() != params.size()) return;  // the examples' 'at' lists could not be checked
    Eigen::VectorXd base = rest_configuration(g);
    if (node["base"]) {
      if (const auto b = named_pose(node["base"], "base", g)) {
        if (g.poses_[*b].blended()) {
          r_.problem(node["base"], owner + ": its base must be a fixed pose");
        } else if (static_cast<std::size_t>(g.poses_[*b].configuration.size()) == g.dof_) {
          base = g.poses_[*b].configuration;
        }
      }
    }
    const YAML::Node examples = node["examples"];
    if (!examples || !examples.IsSequence() || examples.size() == 0) {
      r_.problem(node, owner + " needs a list of 'examples'");
      return;
    }
    std::vector<BlendExample> list;
    for (std::size_t i = 0; i < examples.size(); ++i) {
      const YAML::Node e = examples[i];
      const std::string where = owner + ", example " + std::to_string(i + 1);
      if (!e.IsMap()) {
        r_.problem(e, where + " must be a mapping with 'at' and 'joints'");
        continue;
      }
      check_keys(e, {"at", "joints"}, where);
      BlendExample ex;
      const YAML::Node at = e["at"];
      if (!at || !at.IsSequence() || at.size() != ranges.size()) {
        r_.problem(e, where + ": 'at' must list " + std::to_string(ranges.size()) + " parameter values");
      } else {
        ex.parameters.resize(static_cast<Eigen::Index>(ranges.size()));
        for (std::size_t k = 0; k < ranges.size(); ++k) {
          const auto v = number(at[k], where + ": " + ranges[k].name);
          if (!v) continue;
          if (*v < ranges[k].lower || *v > ranges[k].upper) {
            r_.problem(at[k], where + ": " + ranges[k].name + " is outside its range");
            continue;
          }
          ex.parameters[static_cast<Eigen::Index>(k)] = *v;
        }
      }
      if (!e["joints"]) {
        r_.problem(e, where + " needs 'joints'");
        continue;
      }
      ex.configuration = joints(e["joints"], base, where);
      list.push_back(std::move(ex));
    }
    if (r_.problems().size() != problems_before) return;
    try {
      g.poses_[*g.find_pose(name)].blend.emplace(name, std::move(ranges), std::move(list));
    } catch (const MotorError& e) {
      r_.problem(node, e.what());
    }
  }

  // `babbling` or `held_out`: ZONE: [POSE, ...] of fixed poses.
  void read_zone_poses(const YAML::Node& node, const std::string& key,
                       std::map<std::string, std::vector<std::size_t>, std::less<>>& into, PoseGraph& g) {
    if (!node.IsMap()) {
      r_.problem(node, "'" + key + "' must be a mapping from zones to lists of poses");
      return;
    }
    const std::string what = key == "babbling" ? "babbling" : "held-out";
    for (const auto& kv : node) {
      const std::string zone = kv.first.Scalar();
      if (!kv.second.IsSequence() || kv.second.size() == 0) {
        r_.problem(kv.second, what + " zone '" + zone + "' needs a list of poses");
        continue;
      }
      auto& list = into[zone];
      for (const auto& item : kv.second) {
        const auto p = named_pose(item, "a " + what + " pose", g);
        if (!p) continue;
        if (g.poses_[*p].blended()) {
          r_.problem(item, what + " pose '" + g.poses_[*p].name + "' must be a fixed pose");
          continue;
        }
        if (key == "held_out") {
          const auto& basis = g.babbling_[zone];
          if (std::find(basis.begin(), basis.end(), *p) != basis.end()) {
            r_.problem(item, "held-out pose '" + g.poses_[*p].name + "' is in zone '" + zone +
                                 "''s babbling basis set: a map cannot be checked on a pose it was fitted to");
            continue;
          }
        }
        g.poses_[*p].zone = zone;
        list.push_back(*p);
      }
    }
  }

  void read_movement(const YAML::Node& key, const YAML::Node& node, PoseGraph& g) {
    Movement m;
    m.name = key.Scalar();
    const std::string owner = "movement '" + m.name + "'";
    if (g.find_movement(m.name)) {
      r_.problem(key, owner + " is defined twice");
      return;
    }
    if (!node.IsMap()) {
      // A null node marks the next token: report it at the movement's name.
      r_.problem(node.IsNull() ? key : node, owner + " must be a mapping with a 'path'");
      return;
    }
    check_keys(node, {"zone", "doc", "contacts", "path"}, owner);
    if (node["zone"]) m.zone = scalar(node["zone"], "zone").value_or("");
    if (node["doc"]) m.doc = scalar(node["doc"], "doc").value_or("");
    if (const YAML::Node contacts = node["contacts"]) {
      if (!contacts.IsSequence()) r_.problem(contacts, owner + ": 'contacts' must be a list of link names");
      for (std::size_t i = 0; contacts.IsSequence() && i < contacts.size(); ++i) {
        const YAML::Node c = contacts[i];
        const auto link = scalar(c, "a contact link");
        if (!link) continue;
        if (!model_.find_link(*link)) {
          std::vector<std::string> links;
          for (const auto& l : model_.links()) links.push_back(l.name);
          std::string message = owner + ": unknown link '" + *link + "' in contacts";
          if (auto near = nearest_name(*link, links)) message += " (did you mean '" + *near + "'?)";
          r_.problem(c, message);
          continue;
        }
        m.contacts.push_back(*link);
      }
    }
    const YAML::Node path = node["path"];
    if (!path || !path.IsSequence() || path.size() == 0) {
      r_.problem(path ? path : node, owner + " has no path: give 'path', a list of steps");
      return;
    }
    for (std::size_t i = 0; i < path.size(); ++i) {
      const YAML::Node s = path[i];
      const std::string where = owner + ", step " + std::to_string(i + 1);
      MovementStep step;
      std::optional<std::size_t> pose;
      if (s.IsScalar()) {
        pose = pose_ref(s, s.Scalar(), g);
      } else if (s.IsMap()) {
        check_keys(s, {"pose", "duration", "hold", "interpolation"}, where);
        if (!s["pose"]) {
          r_.problem(s, where + " needs a 'pose'");
        } else {
          pose = named_pose(s["pose"], "pose", g);
        }
        if (s["duration"]) {
          if (const auto d = number(s["duration"], where + ": duration")) {
            if (*d > 0.0)
              step.duration = *d;
            else
              r_.problem(s["duration"], where + ": duration must be positive");
          }
        }
        if (s["hold"]) {
          if (const auto h = number(s["hold"], where + ": hold")) {
            if (*h >= 0.0)
              step.hold = *h;
            else
              r_.problem(s["hold"], where + ": hold must not be negative");
          }
        }
        if (s["interpolation"]) {
          const std::string kind = scalar(s["interpolation"], "interpolation").value_or("");
          if (kind == "minimum_jerk")
            step.interpolation = Interpolation::MinimumJerk;
          else if (kind == "smooth")
            step.interpolation = Interpolation::Smooth;
          else if (kind == "linear")
            step.interpolation = Interpolation::Linear;
          else if (s["interpolation"].IsScalar()) {
            r_.problem(s["interpolation"],
                       where + ": unknown interpolation '" + kind + "' (minimum_jerk, smooth or linear)");
          }
        }
      } else {
        r_.problem(s, where + " must be a pose name or a mapping with 'pose'");
      }
      if (!pose) continue;
      step.pose = *pose;
      const Pose& p = g.poses_[step.pose];
      if (p.blended()) {
        for (const auto& range : p.blend->ranges()) {
          if (std::find(m.parameters.begin(), m.parameters.end(), range.name) == m.parameters.end()) {
            m.parameters.push_back(range.name);
          }
        }
      }
      m.steps.push_back(step);
    }
    g.movements_.push_back(std::move(m));
  }

  const Eigen::VectorXd& rest_configuration(const PoseGraph& g) const {
    return g.poses_[*g.find_pose(rest_name_)].configuration;
  }

  YamlReader r_;
  std::string rest_name_;
  const robot::RobotModel& model_;
  std::map<std::string, YAML::Node> marks_;
  std::set<std::string> resolving_;
};

PoseGraph PoseGraph::parse(const std::string& yaml, const std::string& source, const robot::RobotModel& model) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(YamlReader(source).at(e.mark), "malformed YAML: " + e.msg);
  }
  return PoseGraphReader(source, model).read(root);
}

PoseGraph PoseGraph::load(const std::filesystem::path& file, const robot::RobotModel& model) {
  std::ifstream in(file);
  if (!in) throw Error("cannot read the pose graph file " + file.string());
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), file.string(), model);
}

}  // namespace selfsim::motor_system
