#include "selfsim/robot/robot_info.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace selfsim::robot {
namespace {

std::string number(double value, int precision = 4) {
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
  return buffer;
}

std::string vec(const Eigen::Vector3d& v) { return number(v.x()) + " " + number(v.y()) + " " + number(v.z()); }

nlohmann::json limit_json(double value) {
  if (!std::isfinite(value)) return nullptr;
  return value;
}

nlohmann::json vec_json(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json pose_json(const Eigen::Isometry3d& pose) {
  // URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
  const Eigen::Matrix3d& r = pose.linear();
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0)) + 0.0;  // no -0
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return {{"xyz", vec_json(pose.translation())}, {"rpy", nlohmann::json::array({roll, pitch, yaw})}};
}

std::string describe(const Geometry& g) {
  return std::visit(
      [](const auto& s) -> std::string {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Box>) {
          return "box " + vec(s.size);
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          return "cylinder r " + number(s.radius) + " l " + number(s.length);
        } else if constexpr (std::is_same_v<T, Sphere>) {
          return "sphere r " + number(s.radius);
        } else {
          return "mesh " + s.path.filename().string() + " (" + std::to_string(s.mesh ? s.mesh->vertices.size() : 0) +
                 " vertices)";
        }
      },
      g.shape);
}

nlohmann::json geometry_json(const Geometry& g) {
  nlohmann::json out = {{"type", std::string(g.kind())}, {"origin", pose_json(g.origin)}};
  if (!g.name.empty()) out["name"] = g.name;
  std::visit(
      [&](const auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Box>) {
          out["size"] = vec_json(s.size);
        } else if constexpr (std::is_same_v<T, Cylinder>) {
          out["radius"] = s.radius;
          out["length"] = s.length;
        } else if constexpr (std::is_same_v<T, Sphere>) {
          out["radius"] = s.radius;
        } else {
          out["uri"] = s.uri;
          out["path"] = s.path.string();
          out["scale"] = vec_json(s.scale);
          out["vertices"] = s.mesh ? s.mesh->vertices.size() : 0;
          out["triangles"] = s.mesh ? s.mesh->triangles.size() : 0;
        }
      },
      g.shape);
  if (g.color) out["color"] = {(*g.color)[0], (*g.color)[1], (*g.color)[2], (*g.color)[3]};
  return out;
}

std::string list(const std::vector<Geometry>& geometries) {
  if (geometries.empty()) return "-";
  std::string out;
  for (const auto& g : geometries) out += (out.empty() ? "" : ", ") + describe(g);
  return out;
}

std::string pad(std::string text, std::size_t width) {
  if (text.size() < width) text.append(width - text.size(), ' ');
  return text;
}

}  // namespace

std::string robot_info_text(const RobotModel& model) {
  std::size_t fixed = 0, mimic = 0;
  for (const Joint& j : model.joints()) {
    if (!j.is_moving()) ++fixed;
    if (j.mimic) ++mimic;
  }
  std::ostringstream out;
  out << "robot '" << model.name() << "'";
  if (!model.source_file().empty()) out << " from " << model.source_file().string();
  out << "\n";
  out << "  " << model.links().size() << " links, " << model.joints().size() << " joints, " << model.dof()
      << " degrees of freedom (" << fixed << " fixed, " << mimic << " mimic joints)\n";
  out << "  root link: " << model.links()[model.root_link()].name << "\n";

  std::size_t name_width = 5;
  for (const Joint& j : model.joints()) name_width = std::max(name_width, j.name.size());
  std::size_t link_width = 4;
  for (const Link& l : model.links()) link_width = std::max(link_width, l.name.size());

  out << "\njoints (dof: index in the joint vector; rad, m, rad/s, m/s):\n";
  out << "  " << pad("dof", 4) << pad("name", name_width + 2) << pad("type", 12) << pad("lower", 9) << pad("upper", 9)
      << pad("velocity", 10) << pad("effort", 8) << "parent -> child\n";
  for (const Joint& j : model.joints()) {
    std::string index = j.dof ? std::to_string(*j.dof) : "-";
    std::string type = to_string(j.type);
    out << "  " << pad(index, 4) << pad(j.name, name_width + 2) << pad(type, 12);
    if (j.is_moving()) {
      out << pad(number(j.limits.lower), 9) << pad(number(j.limits.upper), 9) << pad(number(j.limits.velocity), 10)
          << pad(number(j.limits.effort), 8);
    } else {
      out << pad("", 36);
    }
    out << model.links()[j.parent_link].name << " -> " << model.links()[j.child_link].name;
    if (j.mimic) {
      out << "  (mimics " << model.joints()[j.mimic->joint].name << " x " << number(j.mimic->multiplier);
      if (j.mimic->offset != 0) out << " + " << number(j.mimic->offset);
      out << ")";
    }
    out << "\n";
  }

  out << "\nlinks (collision | visual):\n";
  for (std::size_t i : model.links_in_tree_order()) {
    const Link& l = model.links()[i];
    out << "  " << pad(l.name, link_width + 2) << list(l.collisions) << " | " << list(l.visuals) << "\n";
  }

  const auto meshes = model.meshes();
  out << "\nmeshes (" << meshes.size() << "):\n";
  for (const MeshShape* m : meshes) {
    out << "  " << m->path.string();
    if (m->scale != Eigen::Vector3d::Ones()) out << " (scale " << vec(m->scale) << ")";
    out << ": " << m->mesh->vertices.size() << " vertices, " << m->mesh->triangles.size() << " triangles\n";
  }
  return out.str();
}

nlohmann::json robot_info_json(const RobotModel& model) {
  nlohmann::json joints = nlohmann::json::array();
  for (const Joint& j : model.joints()) {
    nlohmann::json joint = {{"name", j.name},
                            {"type", to_string(j.type)},
                            {"parent", model.links()[j.parent_link].name},
                            {"child", model.links()[j.child_link].name},
                            {"origin", pose_json(j.origin)},
                            {"dof_index", j.dof ? nlohmann::json(*j.dof) : nlohmann::json(nullptr)},
                            {"mimic", nullptr},
                            {"limits", nullptr}};
    if (j.is_moving()) {
      joint["axis"] = vec_json(j.axis);
      joint["limits"] = {{"lower", limit_json(j.limits.lower)},
                         {"upper", limit_json(j.limits.upper)},
                         {"velocity", limit_json(j.limits.velocity)},
                         {"effort", limit_json(j.limits.effort)}};
    }
    if (j.mimic) {
      joint["mimic"] = {{"joint", model.joints()[j.mimic->joint].name},
                        {"multiplier", j.mimic->multiplier},
                        {"offset", j.mimic->offset}};
    }
    joints.push_back(std::move(joint));
  }
  nlohmann::json links = nlohmann::json::array();
  for (const Link& l : model.links()) {
    nlohmann::json collision = nlohmann::json::array(), visual = nlohmann::json::array();
    for (const auto& g : l.collisions) collision.push_back(geometry_json(g));
    for (const auto& g : l.visuals) visual.push_back(geometry_json(g));
    links.push_back({{"name", l.name},
                     {"parent_joint",
                      l.parent_joint ? nlohmann::json(model.joints()[*l.parent_joint].name) : nlohmann::json(nullptr)},
                     {"collision", std::move(collision)},
                     {"visual", std::move(visual)}});
  }
  nlohmann::json meshes = nlohmann::json::array();
  for (const MeshShape* m : model.meshes()) {
    meshes.push_back({{"uri", m->uri},
                      {"path", m->path.string()},
                      {"scale", vec_json(m->scale)},
                      {"vertices", m->mesh->vertices.size()},
                      {"triangles", m->mesh->triangles.size()}});
  }
  return {{"name", model.name()},
          {"file", model.source_file().string()},
          {"root_link", model.links()[model.root_link()].name},
          {"dof", model.dof()},
          {"dof_names", model.dof_names()},
          {"joints", std::move(joints)},
          {"links", std::move(links)},
          {"meshes", std::move(meshes)}};
}

}  // namespace selfsim::robot
