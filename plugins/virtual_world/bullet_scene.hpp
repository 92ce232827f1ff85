// BulletScene: the virtual world's geometry in Bullet (the double-precision build): one
// btCollisionWorld with a btDbvtBroadphase holding a collision object for the table, each
// button's housing, cap and press column, each door's panel and the box it sweeps over its
// travel, each robot link's collision geometry (meshes as
// btConvexHullShape of their hull's vertices, primitives as Bullet primitives, every
// margin zero but a sphere's, which is its radius) and each human part.
//
// Pressing. A button's press column is a cylinder of its radius from its base to its
// cap's top at rest. An intruder (a robot body or a human part) reaches `t` down into the
// button when it still overlaps the column lowered by t; measure() finds, for every
// button, the deepest t (up to the button's height) over the intruders the broadphase pairs with
// the column, by bisection on exact GJK overlap tests. That is where the intruder pushes
// the cap: it depends only on where the intruder is now, not on how it got there, so a
// fast motion that ends deep in the button reads as deep as a slow one. (An intruder that
// comes in from the side, into the housing, reads as pressing from its lowest point
// inside the button's footprint; the guard keeps the robot out of the housing.)
//
// Sliding. A door's panel is a box; an intruder that overlaps it is pushed out of it the
// shorter way along the door's direction: measure() finds, by bisection on exact GJK
// overlap tests, how far the panel would have to slide forward and how far back for the
// intruder to no longer overlap it. The shorter of the two says from which side the
// intruder reaches in (from the back: the panel slides forward by that much; from the
// front: back) and how far. Like a press, it depends only on where the intruder is now.
//
// Only the press columns and the door panels take part in the broadphase's pairs (with
// robot bodies and human parts); the table, housings, caps and the boxes the doors sweep
// over their travel are in the world for the load checks and for whoever inspects it, and
// are compared pair by pair there.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "selfsim/robot/robot_model.hpp"
#include "world_file.hpp"

namespace selfsim::world {

class BulletScene {
 public:
  // Who may press a button: a robot body (named by its link) or a human part.
  struct Intruder {
    std::string name;
    bool robot = false;
  };
  // How far the deepest intruder reaches into one button (intruder -1: none).
  struct Reach {
    double depth = 0.0;
    std::ptrdiff_t intruder = -1;
  };
  // How far intruders reach into one door's panel: from its back (the panel must slide
  // `forward` along its direction to be clear of the deepest of them) and from its front
  // (it must slide `back`). Intruder -1: none from that side.
  struct Push {
    double forward = 0.0;
    std::ptrdiff_t forward_by = -1;
    double back = 0.0;
    std::ptrdiff_t back_by = -1;
  };

  // Builds every object at its pose in `world` (caps at rest; robot bodies at the
  // identity until place_robot). `model` may be null (no robot). Throws WorldError for a
  // robot mesh whose hull is degenerate.
  BulletScene(const WorldFile& world, const robot::RobotModel* model);
  ~BulletScene();
  BulletScene(const BulletScene&) = delete;
  BulletScene& operator=(const BulletScene&) = delete;

  // Robot bodies first (in link order), then human parts (in file order).
  [[nodiscard]] const std::vector<Intruder>& intruders() const;
  [[nodiscard]] std::size_t robot_body_count() const;

  // Moves every robot body to its link's pose (indexed like model.links()).
  void place_robot(const std::vector<Eigen::Isometry3d>& link_poses);
  void place_human_part(std::size_t part, const Eigen::Isometry3d& pose);
  // Moves a button's cap `depth` below its rest position.
  void set_cap_depth(std::size_t button, double depth);
  // Moves a door's panel to `offset` along its direction from closed.
  void set_door_offset(std::size_t door, double offset);

  // Every pair of world objects that penetrate deeper than `tolerance` (m): buttons into
  // buttons, buttons into the table, human parts into the table or buttons, and doors over
  // their whole travel into the table, buttons, other doors or human parts; and every
  // button or door that does not stand on the table top within its edges (a door over its
  // whole travel). One sentence each, naming both objects and where they are written.
  [[nodiscard]] std::vector<std::string> world_overlaps(double tolerance) const;
  // Every robot body that penetrates a world object or a human part deeper than
  // `tolerance` at the pose last placed.
  [[nodiscard]] std::vector<std::string> robot_overlaps(double tolerance) const;

  // For each button (in the world's order), the deepest reach of any intruder into it (up
  // to the button's height; the button logic clamps it to the travel, but ranks intruders
  // by how deep they really are), and for each door how far intruders reach into its
  // panel from either side (not clamped to its travel). `reach` and `push` are resized to
  // the number of buttons and doors. Ties go to the lower-numbered intruder, so the result
  // does not depend on the order of the broadphase's pairs.
  void measure(std::vector<Reach>& reach, std::vector<Push>& push);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace selfsim::world
