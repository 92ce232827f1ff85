// WorldFile: a virtual world as its world file (configs/worlds/*.yaml) describes it: the
// table, the buttons (with their locks), the sliding doors, the human's parts and the
// robot's initial joints. The loader checks the file's structure, types and sizes and the
// relations between buttons; every problem is a sentence starting with file:line:column (unknown
// keys name the nearest known one). Whether objects overlap is checked by the scene
// (BulletScene), which has the geometry; each object keeps where it was written for that.
//
// The format is documented in plugins/virtual_world/README.md and at the head of
// configs/worlds/buttons.yaml.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <variant>
#include <vector>

#include "selfsim/robot/geometry.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim::world {

// The shapes a human part may have (the guard's primitives).
using PartShape = std::variant<robot::Box, robot::Cylinder, robot::Sphere>;

// An axis-aligned box whose top face is the table top.
struct TableSpec {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // m, base frame
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  double margin = 0.01;  // the guard's margin for it
  SourceLocation where;

  [[nodiscard]] double top() const { return center.z() + size.z() / 2; }
};

// A push button standing on the table: a housing with a cap on top that a press pushes
// down. Heights are measured from the button's base.
struct ButtonSpec {
  std::string id;
  std::string color;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // centre of its bottom face
  double radius = 0.025;
  double height = 0.03;          // the cap's top at rest, above the base
  double cap_height = 0.012;     // the cap's thickness
  double travel = 0.010;         // how far the cap can be pushed down
  double press_depth = 0.006;    // pushed this far, a press toggles the button
  double release_depth = 0.003;  // back above this depth, the button is re-armed
  double margin = 0.01;
  bool on = false;        // its state at the start
  std::string locks;      // the button it locks while on ("": none)
  std::string locked_by;  // the button that locks it ("": none)
  SourceLocation where;

  [[nodiscard]] Eigen::Vector3d rest_top() const { return base + Eigen::Vector3d(0, 0, height); }
};

// A sliding door standing on the table: an upright box panel (world axes) that slides
// along `direction` (a horizontal world axis, unit) between closed (offset 0) and `travel`.
struct DoorSpec {
  std::string id;
  std::string color;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // centre of the panel's base when closed
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // the panel's box (m)
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();
  double travel = 0.12;   // how far it can slide open
  double open_at = 0.06;  // slid this far, it is open
  double margin = 0.01;
  double offset = 0.0;  // its slide at the start, in [0, travel]
  SourceLocation where;

  // The centre of the panel's box when it has slid `slide` from closed.
  [[nodiscard]] Eigen::Vector3d center(double slide) const {
    return base + slide * direction + Eigen::Vector3d(0, 0, size.z() / 2);
  }
  // The box the panel sweeps over its whole travel (world axes): its centre and size.
  [[nodiscard]] Eigen::Vector3d swept_center() const { return center(travel / 2); }
  [[nodiscard]] Eigen::Vector3d swept_size() const { return size + travel * direction.cwiseAbs(); }
};

struct HumanPartSpec {
  std::string name;
  PartShape shape = robot::Sphere{};
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // the shape's frame (its centre)
  double margin = 0.05;
  SourceLocation where;
};

struct InitialJoint {
  std::string joint;
  double value = 0.0;
  SourceLocation where;
};

struct WorldFile {
  std::string path;
  std::string description;
  TableSpec table;
  std::vector<ButtonSpec> buttons;          // ascending id
  std::vector<DoorSpec> doors;              // ascending id
  std::vector<HumanPartSpec> human;         // in the file's order
  std::vector<InitialJoint> robot_initial;  // in the file's order
  SourceLocation robot_where;               // the robot: block, or the file if none
};

// Reads a world file. Throws WorldError (selfsim/world/virtual_world.hpp) listing every
// problem found, one sentence per line.
[[nodiscard]] WorldFile load_world_file(const std::string& path);
// The same from text; `path` names it in errors.
[[nodiscard]] WorldFile parse_world_file(const std::string& text, const std::string& path);

}  // namespace selfsim::world
