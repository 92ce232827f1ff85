#include "world_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "selfsim/config/yaml_reader.hpp"
#include "selfsim/util/nearest.hpp"
#include "selfsim/world/virtual_world.hpp"

namespace selfsim::world {
namespace {

using Reader = selfsim::YamlReader;
using selfsim::format_number;

// URDF's convention: fixed axes x, y, z, i.e. R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rotation_from_rpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// How errors name an entry of a list: by its name if it has one, else by its number.
std::string named(const YAML::Node& node, const std::string& key, const std::string& kind, std::size_t index) {
  if (node.IsMap()) {
    if (YAML::Node id = node[key]; id && id.IsScalar() && !id.Scalar().empty()) return kind + " '" + id.Scalar() + "'";
  }
  return kind + " " + std::to_string(index + 1);
}

TableSpec read_table(Reader& r, const YAML::Node& node) {
  TableSpec t;
  t.where = r.at(node);
  const std::string what = "the table";
  if (!r.check_map(node, what, {"position", "size", "margin"})) return t;
  r.optional_vec3(node, "position", what, t.center, true);
  YAML::Node size = Reader::field(node, "size");
  if (!size.IsDefined()) {
    r.missing(node, "size", what);
  } else if (Eigen::Vector3d s; r.vec3(size, "size", what, s)) {
    if (!(s.minCoeff() > 0.0)) {
      r.problem(size, "'size' of the table must be positive in x, y and z, not [" + format_number(s.x()) + ", " +
                          format_number(s.y()) + ", " + format_number(s.z()) + "]");
    } else {
      t.size = s;
    }
  }
  r.number_at_least(node, "margin", what, t.margin, 0.0, false);
  return t;
}

ButtonSpec read_button(Reader& r, const YAML::Node& node, std::size_t index) {
  ButtonSpec b;
  b.where = r.at(node);
  std::string what = named(node, "id", "button", index);
  if (!r.check_map(node, what,
                   {"id", "color", "position", "radius", "height", "cap_height", "travel", "press_depth",
                    "release_depth", "margin", "on", "locks", "locked_by"})) {
    return b;
  }
  if (YAML::Node id = Reader::field(node, "id"); !id.IsDefined()) {
    r.missing(node, "id", what);
  } else {
    r.identifier(id, "id", what, b.id);
  }
  if (YAML::Node color = Reader::field(node, "color"); !color.IsDefined()) {
    r.missing(node, "color", what);
  } else {
    r.string(color, "color", what, b.color);
  }
  r.optional_vec3(node, "position", what, b.base, true);
  r.number_at_least(node, "radius", what, b.radius, 0.0, true);
  r.number_at_least(node, "height", what, b.height, 0.0, true);
  r.number_at_least(node, "cap_height", what, b.cap_height, 0.0, true);
  r.number_at_least(node, "travel", what, b.travel, 0.0, true);
  r.number_at_least(node, "press_depth", what, b.press_depth, 0.0, true);
  r.number_at_least(node, "release_depth", what, b.release_depth, 0.0, false);
  r.number_at_least(node, "margin", what, b.margin, 0.0, false);
  r.boolean(node, "on", what, b.on);
  if (YAML::Node locks = Reader::field(node, "locks"); locks.IsDefined()) r.identifier(locks, "locks", what, b.locks);
  if (YAML::Node by = Reader::field(node, "locked_by"); by.IsDefined())
    r.identifier(by, "locked_by", what, b.locked_by);

  if (b.cap_height >= b.height) {
    r.problem(node, what + ": 'cap_height' (" + format_number(b.cap_height) + ") must be less than 'height' (" +
                        format_number(b.height) + "), to leave room for the housing under the cap");
  }
  if (b.travel >= b.height) {
    r.problem(node, what + ": 'travel' (" + format_number(b.travel) + ") must be less than 'height' (" +
                        format_number(b.height) + ")");
  }
  if (b.press_depth > b.travel) {
    r.problem(node, what + ": 'press_depth' (" + format_number(b.press_depth) + ") exceeds 'travel' (" +
                        format_number(b.travel) + "), so it could never be pressed");
  }
  if (b.release_depth >= b.press_depth) {
    r.problem(node, what + ": 'release_depth' (" + format_number(b.release_depth) +
                        ") must be less than 'press_depth' (" + format_number(b.press_depth) + ")");
  }
  return b;
}

DoorSpec read_door(Reader& r, const YAML::Node& node, std::size_t index) {
  DoorSpec d;
  d.where = r.at(node);
  std::string what = named(node, "id", "door", index);
  if (!r.check_map(node, what,
                   {"id", "color", "position", "size", "direction", "travel", "open_at", "margin", "offset"})) {
    return d;
  }
  if (YAML::Node id = Reader::field(node, "id"); !id.IsDefined()) {
    r.missing(node, "id", what);
  } else {
    r.identifier(id, "id", what, d.id);
  }
  if (YAML::Node color = Reader::field(node, "color"); !color.IsDefined()) {
    r.missing(node, "color", what);
  } else {
    r.string(color, "color", what, d.color);
  }
  r.optional_vec3(node, "position", what, d.base, true);
  YAML::Node size = Reader::field(node, "size");
  if (!size.IsDefined()) {
    r.missing(node, "size", what);
  } else if (Eigen::Vector3d s; r.vec3(size, "size", what, s)) {
    if (!(s.minCoeff() > 0.0))
      r.problem(size, "'size' of " + what + " must be positive in x, y and z, not [" + format_number(s.x()) + ", " +
                          format_number(s.y()) + ", " + format_number(s.z()) + "]");
    else
      d.size = s;
  }
  if (YAML::Node direction = Reader::field(node, "direction"); direction.IsDefined()) {
    if (Eigen::Vector3d v; r.vec3(direction, "direction", what, v)) {
      const std::string written =
          "[" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) + "]";
      if (v.z() != 0.0 || v.head<2>().norm() == 0.0) {
        r.problem(direction,
                  "'direction' of " + what + " must be horizontal and not zero ([dx, dy, 0]), not " + written);
      } else if (v.x() != 0.0 && v.y() != 0.0) {
        r.problem(direction, "'direction' of " + what +
                                 " must be along x or y ([1, 0, 0], [-1, 0, 0], [0, 1, 0] or [0, -1, 0]), not " +
                                 written + ": for now a door's panel is a box along the world's axes and stays so");
      } else {
        d.direction = v.normalized();
      }
    }
  }
  r.number_at_least(node, "travel", what, d.travel, 0.0, true);
  r.number_at_least(node, "open_at", what, d.open_at, 0.0, true);
  r.number_at_least(node, "margin", what, d.margin, 0.0, false);
  r.number_at_least(node, "offset", what, d.offset, 0.0, false);
  if (d.open_at > d.travel) {
    r.problem(node, what + ": 'open_at' (" + format_number(d.open_at) + ") exceeds 'travel' (" +
                        format_number(d.travel) + "), so it could never open");
  }
  if (d.offset > d.travel) {
    r.problem(node, what + ": 'offset' (" + format_number(d.offset) + ") exceeds 'travel' (" + format_number(d.travel) +
                        "); a door slides between 0 (closed) and its travel");
  }
  return d;
}

HumanPartSpec read_part(Reader& r, const YAML::Node& node, std::size_t index) {
  HumanPartSpec p;
  p.where = r.at(node);
  const std::string what = named(node, "name", "human part", index);
  if (!r.check_map(node, what,
                   {"name", "shape", "size", "radius", "length", "position", "rpy", "from", "to", "margin"})) {
    return p;
  }
  if (YAML::Node name = Reader::field(node, "name"); !name.IsDefined()) {
    r.missing(node, "name", what);
  } else {
    r.identifier(name, "name", what, p.name);
  }
  r.number_at_least(node, "margin", what, p.margin, 0.0, false);

  // Keys that only some shapes take: refused on the others rather than ignored.
  auto refuse = [&](const std::string& key, const std::string& shape) {
    if (YAML::Node n = Reader::field(node, key); n.IsDefined()) {
      r.problem(n, "'" + key + "' does not apply to " + what + ", a " + shape);
    }
  };
  std::string shape;
  YAML::Node shape_node = Reader::field(node, "shape");
  if (!shape_node.IsDefined()) {
    r.missing(node, "shape", what);
    return p;
  }
  if (!r.string(shape_node, "shape", what, shape)) return p;
  const std::vector<std::string> shapes = {"box", "cylinder", "sphere"};
  if (std::find(shapes.begin(), shapes.end(), shape) == shapes.end()) {
    std::string sentence = "unknown shape '" + shape + "' of " + what;
    if (auto near = nearest_name(shape, shapes))
      sentence += " (did you mean '" + *near + "'?)";
    else
      sentence += "; the shapes are box, cylinder, sphere";
    r.problem(shape_node, sentence);
    return p;
  }

  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  const bool has_from = Reader::field(node, "from").IsDefined() || Reader::field(node, "to").IsDefined();
  if (shape == "cylinder" && has_from) {
    // A cylinder given by the two ends of its axis.
    refuse("position", "cylinder given by 'from' and 'to'");
    refuse("rpy", "cylinder given by 'from' and 'to'");
    refuse("length", "cylinder given by 'from' and 'to'");
    Eigen::Vector3d from = Eigen::Vector3d::Zero(), to = Eigen::Vector3d::Zero();
    r.optional_vec3(node, "from", what, from, true);
    r.optional_vec3(node, "to", what, to, true);
    robot::Cylinder cyl;
    r.number_at_least(node, "radius", what, cyl.radius, 0.0, true, true);
    const Eigen::Vector3d axis = to - from;
    cyl.length = axis.norm();
    if (!(cyl.length > 0.0)) {
      r.problem(node, what + ": 'from' and 'to' are the same point, so the cylinder has no length");
      cyl.length = 0.0;
    } else {
      p.pose.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
    }
    p.pose.translation() = (from + to) / 2;
    p.shape = cyl;
    return p;
  }
  refuse("from", shape);
  refuse("to", shape);
  r.optional_vec3(node, "position", what, position, true);
  r.optional_vec3(node, "rpy", what, rpy, false);
  p.pose.linear() = rotation_from_rpy(rpy);
  p.pose.translation() = position;
  if (shape == "box") {
    refuse("radius", shape);
    refuse("length", shape);
    robot::Box box;
    YAML::Node size = Reader::field(node, "size");
    if (!size.IsDefined()) {
      r.missing(node, "size", what);
    } else if (Eigen::Vector3d s; r.vec3(size, "size", what, s)) {
      if (!(s.minCoeff() > 0.0))
        r.problem(size, "'size' of " + what + " must be positive in x, y and z");
      else
        box.size = s;
    }
    p.shape = box;
  } else if (shape == "cylinder") {
    refuse("size", shape);
    robot::Cylinder cyl;
    r.number_at_least(node, "radius", what, cyl.radius, 0.0, true, true);
    r.number_at_least(node, "length", what, cyl.length, 0.0, true, true);
    p.shape = cyl;
  } else {
    refuse("size", shape);
    refuse("length", shape);
    robot::Sphere sphere;
    r.number_at_least(node, "radius", what, sphere.radius, 0.0, true, true);
    p.shape = sphere;
  }
  return p;
}

void read_robot(Reader& r, const YAML::Node& node, WorldFile& world) {
  world.robot_where = r.at(node);
  if (!r.check_map(node, "the robot block", {"initial"})) return;
  YAML::Node initial = Reader::field(node, "initial");
  if (!initial.IsDefined()) return;
  if (!initial.IsMap()) {
    r.problem(initial, "'initial' of the robot block must map joint names to positions (joint: value)");
    return;
  }
  std::set<std::string> seen;
  for (const auto& kv : initial) {
    InitialJoint j;
    j.joint = kv.first.Scalar();
    j.where = r.at(kv.first);
    if (!seen.insert(j.joint).second) {
      r.problem(kv.first, "joint '" + j.joint + "' is given twice in the robot's initial joints");
      continue;
    }
    if (r.number(kv.second, j.joint, "the robot's initial joints", j.value)) world.robot_initial.push_back(j);
  }
}

// Names must be unique and must not collide with the guard obstacle names the world
// makes ("table", "human_PART").
void check_names(Reader& r, const WorldFile& world) {
  std::map<std::string, SourceLocation> ids;  // buttons' and doors' ids: the guard's obstacles' names
  auto check_id = [&](const std::string& kind, const std::string& id, const SourceLocation& where) {
    if (id.empty()) return;
    if (id == "table" || id.rfind("human_", 0) == 0) {
      r.problem(where, kind + " id '" + id + "' is reserved (the table is 'table', human parts are 'human_PART')");
    }
    auto [it, fresh] = ids.emplace(id, where);
    if (!fresh) r.problem(where, kind + " id '" + id + "' is also used at " + it->second.str());
  };
  for (const auto& b : world.buttons) check_id("button", b.id, b.where);
  for (const auto& d : world.doors) check_id("door", d.id, d.where);
  std::map<std::string, const HumanPartSpec*> names;
  for (const auto& p : world.human) {
    if (p.name.empty()) continue;
    auto [it, fresh] = names.emplace(p.name, &p);
    if (!fresh) r.problem(p.where, "human part '" + p.name + "' is also defined at " + it->second->where.str());
  }
}

// Makes `locks` and `locked_by` agree: a lock written on either side is set on both.
void resolve_locks(Reader& r, WorldFile& world) {
  std::vector<std::string> ids;
  for (const auto& b : world.buttons) ids.push_back(b.id);
  auto find = [&](const std::string& id) -> ButtonSpec* {
    for (auto& b : world.buttons) {
      if (b.id == id) return &b;
    }
    return nullptr;
  };
  auto unknown = [&](const ButtonSpec& b, const std::string& key, const std::string& id) {
    std::string sentence = "button '" + b.id + "' has " + key + " '" + id + "', which is no button of this world";
    if (auto near = nearest_name(id, ids)) sentence += " (did you mean '" + *near + "'?)";
    r.problem(b.where, sentence);
  };
  std::map<std::string, std::string> locked_by;  // locked button -> its lock
  std::map<std::string, std::string> locks;      // lock -> the button it locks
  for (auto& b : world.buttons) {
    if (!b.locks.empty()) {
      if (b.locks == b.id) {
        r.problem(b.where, "button '" + b.id + "' cannot lock itself");
      } else if (!find(b.locks)) {
        unknown(b, "locks", b.locks);
      } else {
        locks[b.id] = b.locks;
        auto [it, fresh] = locked_by.emplace(b.locks, b.id);
        if (!fresh && it->second != b.id) {
          r.problem(b.where, "button '" + b.locks + "' is locked by both '" + it->second + "' and '" + b.id + "'");
        }
      }
    }
    if (!b.locked_by.empty()) {
      if (b.locked_by == b.id) {
        r.problem(b.where, "button '" + b.id + "' cannot be locked by itself");
      } else if (!find(b.locked_by)) {
        unknown(b, "locked_by", b.locked_by);
      } else {
        auto [it, fresh] = locked_by.emplace(b.id, b.locked_by);
        if (!fresh && it->second != b.locked_by) {
          r.problem(b.where, "button '" + b.id + "' is locked by both '" + it->second + "' and '" + b.locked_by + "'");
        }
        auto [jt, fresh_lock] = locks.emplace(b.locked_by, b.id);
        if (!fresh_lock && jt->second != b.id) {
          r.problem(b.where, "button '" + b.locked_by + "' would lock both '" + jt->second + "' and '" + b.id +
                                 "' (a button locks at most one other)");
        }
      }
    }
  }
  if (!r.problems().empty()) return;
  for (auto& b : world.buttons) {
    if (auto it = locked_by.find(b.id); it != locked_by.end()) b.locked_by = it->second;
    if (auto it = locks.find(b.id); it != locks.end()) b.locks = it->second;
  }
}

}  // namespace

WorldFile parse_world_file(const std::string& text, const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw WorldError(SourceLocation{path, e.mark.line + 1, e.mark.column + 1}.str() +
                     ": the world file is not valid YAML: " + e.msg);
  }
  Reader r(path);
  WorldFile world;
  world.path = path;
  world.robot_where = SourceLocation{path, 0, 0};
  if (!root.IsMap()) {
    throw WorldError(path +
                     ": a world file is a mapping with table, buttons, doors, human and robot (see "
                     "configs/worlds/buttons.yaml)");
  }
  r.check_map(root, "the world file", {"description", "table", "buttons", "doors", "human", "robot"});
  if (YAML::Node d = Reader::field(root, "description"); d.IsDefined()) {
    r.string(d, "description", "the world file", world.description);
  }
  if (YAML::Node table = Reader::field(root, "table"); table.IsDefined()) {
    world.table = read_table(r, table);
  } else {
    r.problem(SourceLocation{path, 1, 1}, "the world file has no 'table'");
  }
  if (YAML::Node buttons = Reader::field(root, "buttons"); buttons.IsDefined()) {
    if (!buttons.IsSequence()) {
      r.problem(buttons, "'buttons' must be a list of buttons");
    } else {
      for (std::size_t i = 0; i < buttons.size(); ++i) world.buttons.push_back(read_button(r, buttons[i], i));
    }
  }
  if (YAML::Node doors = Reader::field(root, "doors"); doors.IsDefined()) {
    if (!doors.IsSequence()) {
      r.problem(doors, "'doors' must be a list of doors");
    } else {
      for (std::size_t i = 0; i < doors.size(); ++i) world.doors.push_back(read_door(r, doors[i], i));
    }
  }
  if (YAML::Node human = Reader::field(root, "human"); human.IsDefined()) {
    if (!human.IsSequence()) {
      r.problem(human, "'human' must be a list of parts");
    } else {
      for (std::size_t i = 0; i < human.size(); ++i) world.human.push_back(read_part(r, human[i], i));
    }
  }
  if (YAML::Node robot = Reader::field(root, "robot"); robot.IsDefined()) read_robot(r, robot, world);
  if (r.problems().empty()) check_names(r, world);
  if (r.problems().empty()) resolve_locks(r, world);
  if (!r.problems().empty()) {
    std::string text_out;
    for (const auto& p : r.problems()) text_out += (text_out.empty() ? "" : "\n") + p;
    throw WorldError(text_out);
  }
  std::sort(world.buttons.begin(), world.buttons.end(),
            [](const ButtonSpec& a, const ButtonSpec& b) { return a.id < b.id; });
  std::sort(world.doors.begin(), world.doors.end(), [](const DoorSpec& a, const DoorSpec& b) { return a.id < b.id; });
  return world;
}

WorldFile load_world_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw WorldError("cannot open the world file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return parse_world_file(text.str(), path);
}

}  // namespace selfsim::world
