#include "selfsim/guard/allowed_collisions.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "selfsim/config/yaml_reader.hpp"
#include "selfsim/guard/collision_guard.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::guard {
namespace {

std::pair<std::string, std::string> key(std::string_view a, std::string_view b) {
  if (b < a) std::swap(a, b);
  return {std::string(a), std::string(b)};
}

}  // namespace

void AllowedCollisions::add(std::string_view a, std::string_view b, std::string_view reason) {
  if (a == b) return;
  pairs_.emplace(key(a, b), std::string(reason));
}

void AllowedCollisions::merge(const AllowedCollisions& other) {
  for (const auto& [k, r] : other.pairs_) pairs_.emplace(k, r);
}

bool AllowedCollisions::contains(std::string_view a, std::string_view b) const { return pairs_.count(key(a, b)) > 0; }

std::string AllowedCollisions::reason(std::string_view a, std::string_view b) const {
  auto it = pairs_.find(key(a, b));
  return it == pairs_.end() ? std::string() : it->second;
}

std::vector<std::tuple<std::string, std::string, std::string>> AllowedCollisions::pairs() const {
  std::vector<std::tuple<std::string, std::string, std::string>> out;
  for (const auto& [k, r] : pairs_) out.emplace_back(k.first, k.second, r);
  return out;
}

void AllowedCollisions::check_links(const robot::RobotModel& model, const std::string& source) const {
  for (const auto& [k, r] : pairs_) {
    for (const auto* name : {&k.first, &k.second}) {
      if (!model.find_link(*name)) {
        try {
          (void)model.link_index(*name);
        } catch (const Error& e) {
          throw InputError({source}, std::string("the allowed pair (") + k.first + ", " + k.second + ", " + r +
                                         ") names an unknown link: " + e.what());
        }
      }
    }
  }
}

AllowedCollisions adjacent_pairs(const robot::RobotModel& model) {
  AllowedCollisions out;
  const auto& links = model.links();
  const auto& joints = model.joints();
  auto neighbours = [&](std::size_t l) {
    std::vector<std::size_t> n;
    if (links[l].parent_joint) n.push_back(joints[*links[l].parent_joint].parent_link);
    for (std::size_t j : links[l].child_joints) n.push_back(joints[j].child_link);
    return n;
  };
  for (std::size_t l = 0; l < links.size(); ++l) {
    if (links[l].collisions.empty()) continue;
    std::vector<char> seen(links.size(), 0);
    seen[l] = 1;
    std::vector<std::size_t> stack = neighbours(l);
    while (!stack.empty()) {
      const std::size_t n = stack.back();
      stack.pop_back();
      if (seen[n]) continue;
      seen[n] = 1;
      if (!links[n].collisions.empty()) {
        out.add(links[l].name, links[n].name, "adjacent");
        continue;
      }
      for (std::size_t m : neighbours(n)) stack.push_back(m);
    }
  }
  return out;
}

AllowedCollisions compute_allowed_collisions(const robot::RobotModel& model, const ComputeAllowedOptions& options) {
  AllowedCollisions adjacent = adjacent_pairs(model);
  GuardOptions go;
  go.margin = options.margin;
  CollisionGuard guard(model, adjacent, go);
  const auto& bodies = guard.bodies();
  std::map<std::pair<std::string, std::string>, std::size_t> counts;
  for (const auto& [a, b] : guard.checked_self_pairs()) counts[key(bodies[a].name, bodies[b].name)] = 0;

  std::set<std::pair<std::string, std::string>> at_neutral;
  for (const auto& c : guard.contacts(model.neutral_configuration(), options.margin)) {
    at_neutral.insert(key(bodies[c.body_a].name, bodies[c.body_b].name));
  }

  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto& lo = model.lower_limits();
  const auto& hi = model.upper_limits();
  Eigen::VectorXd q(static_cast<Eigen::Index>(model.dof()));
  for (std::size_t s = 0; s < options.samples; ++s) {
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      const double l = std::isfinite(lo[i]) ? lo[i] : -std::numbers::pi;
      const double h = std::isfinite(hi[i]) ? hi[i] : std::numbers::pi;
      q[i] = l + (h - l) * unit(rng);
    }
    std::set<std::pair<std::string, std::string>> seen;
    for (const auto& c : guard.contacts(q, options.margin)) {
      auto k = key(bodies[c.body_a].name, bodies[c.body_b].name);
      if (seen.insert(k).second) ++counts[k];
    }
  }
  AllowedCollisions out = adjacent;
  for (const auto& [k, n] : counts) {
    if (at_neutral.count(k)) {
      out.add(k.first, k.second, "default");
    } else if (options.samples > 0 && n == options.samples) {
      out.add(k.first, k.second, "always");
    } else if (options.samples > 0 && n == 0) {
      out.add(k.first, k.second, "never");
    }
  }
  return out;
}

std::string model_hash(const robot::RobotModel& model) {
  std::string text = model.name();
  if (!model.source_file().empty()) {
    std::ifstream in(model.source_file(), std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return std::string("fnv1a64:") + buf;
}

void save_allowed_collisions(const AllowedCollisions& allowed, const robot::RobotModel& model,
                             const ComputeAllowedOptions& options, const std::filesystem::path& file) {
  YAML::Emitter out;
  out << YAML::Comment(
      "Allowed-collision pairs for the collision guard. Generated by `selfsim guard allowed`; regenerate "
      "after changing the URDF.");
  out << YAML::BeginMap;
  out << YAML::Key << "robot" << YAML::Value << model.name();
  out << YAML::Key << "model_hash" << YAML::Value << model_hash(model);
  out << YAML::Key << "samples" << YAML::Value << options.samples;
  out << YAML::Key << "seed" << YAML::Value << options.seed;
  out << YAML::Key << "margin" << YAML::Value << options.margin;
  out << YAML::Key << "pairs" << YAML::Value << YAML::BeginSeq;
  for (const auto& [a, b, r] : allowed.pairs()) {
    out << YAML::Flow << YAML::BeginSeq << a << b << r << YAML::EndSeq;
  }
  out << YAML::EndSeq << YAML::EndMap;
  std::ofstream f(file);
  if (!f) throw Error("cannot write " + file.string());
  f << out.c_str() << "\n";
  if (!f) throw Error("cannot write " + file.string());
}

AllowedFile load_allowed_collisions(const std::filesystem::path& file) {
  YamlReader r(file.string());
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw InputError({file.string()}, "cannot read the allowed-collision file");
  } catch (const YAML::Exception& e) {
    throw InputError(r.at(e.mark), e.msg);
  }
  if (!root.IsMap()) r.stop(root, "an allowed-collision file is a map with 'pairs'");
  r.check_map(root, "the allowed-collision file", {"robot", "model_hash", "samples", "seed", "margin", "pairs"});
  AllowedFile out;
  const std::string what = "the allowed-collision file";
  if (auto robot = YamlReader::field(root, "robot"); robot.IsDefined()) r.string(robot, "robot", what, out.robot);
  if (auto hash = YamlReader::field(root, "model_hash"); hash.IsDefined()) {
    r.string(hash, "model_hash", what, out.model_hash);
  }
  const YAML::Node pairs = root["pairs"];
  if (!pairs || !pairs.IsSequence()) r.stop(pairs ? pairs : root, "'pairs' must be a list of [link, link, reason]");
  for (const auto& p : pairs) {
    if (!p.IsSequence() || p.size() < 2 || p.size() > 3) {
      r.problem(p, "each pair is [link, link] or [link, link, reason]");
      continue;
    }
    std::vector<std::string> names;
    for (const auto& item : p) {
      if (item.IsScalar()) {
        names.push_back(item.Scalar());
      } else {
        r.problem(item, "each entry of a pair must be a name (link, link, reason)" + YamlReader::found(item));
      }
    }
    if (names.size() == p.size()) out.allowed.add(names[0], names[1], names.size() == 3 ? names[2] : "config");
  }
  r.throw_if_problems();
  return out;
}

std::filesystem::path default_allowed_file(const std::filesystem::path& urdf_file) {
  return urdf_file.parent_path() / (urdf_file.stem().string() + ".allowed.yaml");
}

}  // namespace selfsim::guard
