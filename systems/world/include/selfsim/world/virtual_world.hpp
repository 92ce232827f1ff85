// VirtualWorld: the simulated scene the virtual robot, the virtual human and the virtual
// cameras share: a table, buttons, the robot's links following its joint state, the
// human's hand and arm, sliding doors. What a camera or a test can observe of a button is
// here (its place, size, depth, whether it is on and whether its cap is held), and of a
// door (where its panel is, how far it has slid, whether it is open); which button locks
// which is the world plugin's business (its world file, events and world view).
// The `world.virtual` plugin implements it with Bullet and provides it as a declared
// service named after its component; other components require it by that name
// (`setup.require<world::VirtualWorld>(NAME)`).
//
// Everything here is called on the tick thread. The world steps in the sense stage of
// each tick: it places the robot at the joints set since the last step and the human's
// parts at their poses, then presses, releases and toggles the buttons.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "selfsim/component/services.hpp"
#include "selfsim/guard/world.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim::world {

// Bad input to the world: an unknown part, a non-finite pose, a world file error.
class WorldError : public Error {
 public:
  using Error::Error;
  ~WorldError() override;  // defined in the core: see selfsim::Error
};

// One button as the world reports it: what can be seen of it. A press (the cap pushed
// down past its press depth) toggles `on`; a locked button's cap does not move.
struct ButtonState {
  std::string id;                                 // "blue"
  std::string color;                              // "blue"
  Eigen::Vector3d top = Eigen::Vector3d::Zero();  // centre of the cap's top at rest (base frame, m)
  double radius = 0.0;                            // m
  double depth = 0.0;                             // how far the cap is pushed down now (m)
  bool on = false;
  bool locked = false;  // held: the cap cannot move
};

// One sliding door as the world reports it: an upright box panel standing on the table
// that slides along `direction` (horizontal, unit) when pushed. Whatever reaches into the
// panel from its back face (the face opposite `direction`) pushes it forward, from its
// front face pushes it back toward closed; it stays where it is left (friction), between
// 0 (closed) and `travel`. It is open while it has slid at least `open_at`.
struct DoorState {
  std::string id;                                             // "door"
  std::string color;                                          // "yellow"
  Eigen::Vector3d closed_position = Eigen::Vector3d::Zero();  // centre of the panel's base when closed
  Eigen::Vector3d position = Eigen::Vector3d::Zero();         // centre of the panel's base now
  Eigen::Vector3d size = Eigen::Vector3d::Zero();             // the panel's box, world axes (m)
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();       // the way it slides open
  double offset = 0.0;                                        // how far it has slid from closed (m), in [0, travel]
  double travel = 0.0;                                        // m
  double open_at = 0.0;                                       // m
  bool open = false;                                          // offset >= open_at

  // The centre of the panel's top face now.
  [[nodiscard]] Eigen::Vector3d top() const { return position + Eigen::Vector3d(0, 0, size.z()); }
};

// One part of the human (the world file names them: hand, forearm, upper_arm...).
struct HumanPartState {
  std::string name;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // in the base frame
};

struct WorldState {
  double time = 0.0;  // run time of the last step (s)
  std::uint64_t steps = 0;
  std::vector<ButtonState> buttons;   // ascending id
  std::vector<DoorState> doors;       // ascending id
  std::vector<HumanPartState> human;  // in the world file's order
  Eigen::VectorXd robot_joints;       // the robot's joint positions (empty: no robot)

  [[nodiscard]] const ButtonState* button(std::string_view id) const;
  [[nodiscard]] const DoorState* door(std::string_view id) const;
};

class VirtualWorld {
 public:
  VirtualWorld() = default;
  VirtualWorld(const VirtualWorld&) = delete;
  VirtualWorld& operator=(const VirtualWorld&) = delete;
  virtual ~VirtualWorld();

  // The state after the last step.
  [[nodiscard]] virtual const WorldState& state() const = 0;
  // The robot's joints, applied at the next step (actuator.virtual_robot calls it with
  // every guarded command). Throws WorldError for a wrong size or a non-finite value.
  virtual void set_robot_joints(const Eigen::Ref<const Eigen::VectorXd>& q) = 0;
  // Moves a part of the human (the virtual human, or a test). Throws WorldError for an
  // unknown part (naming the known ones) or a non-finite pose.
  virtual void set_human_part(std::string_view part, const Eigen::Isometry3d& pose) = 0;
  [[nodiscard]] virtual std::vector<std::string> human_parts() const = 0;
  // The world's objects as the guard's obstacles, at their poses after the last step:
  // the table, every button (its cap at its current depth), every human part. The same
  // names in every call, so the guard can add them once and then move them.
  [[nodiscard]] virtual std::vector<guard::WorldObject> obstacles() const = 0;
  // The robot's links' collision shapes at their poses after the last step (base frame),
  // one per <collision> element, each named by its link (a link with several elements
  // gives several bodies of its name); meshes as guard::ConvexMesh with their points in
  // the object frame. In the same order with the same names in every call; only the
  // poses change. Cameras draw them. Empty for a world without a robot (the default).
  [[nodiscard]] virtual std::vector<guard::WorldObject> robot_bodies() const;
};

}  // namespace selfsim::world

// A VirtualWorld is a declared service named after its world.virtual component.
namespace selfsim {
template <>
struct ServiceProvidedBy<world::VirtualWorld> {
  static constexpr const char* text = "a world.virtual component named '{instance}' provides it";
};
}  // namespace selfsim
