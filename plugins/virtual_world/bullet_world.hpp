// BulletWorld: the VirtualWorld of the `world.virtual` plugin. It owns the Bullet scene
// (BulletScene), the button logic (ButtonLogic), the door logic (DoorLogic), the robot's
// joints, link poses and bodies (its collision shapes, for the cameras), and the human's
// parts. step() applies the joints and poses set since the last step, finds how far each
// button is pushed and each door's panel is reached into, toggles and locks buttons, slides
// doors, and reports what happened as events. Construction checks the world: objects that
// overlap (a door over its whole travel), buttons or doors that do not stand on the table,
// and a robot whose initial pose reaches into anything are refused.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bullet_scene.hpp"
#include "button_logic.hpp"
#include "door_logic.hpp"
#include "selfsim/robot/robot_model.hpp"
#include "selfsim/world/virtual_world.hpp"
#include "world_file.hpp"

namespace selfsim::world {

// One event of a step, for the component to emit.
struct WorldEvent {
  std::string type;  // world_ready, button_toggled, button_blocked, button_lock_changed, door_opened, door_closed
  nlohmann::json payload;
};

class BulletWorld final : public VirtualWorld {
 public:
  // How deep (m) two objects may reach into each other before the world is refused:
  // touching (a button standing on the table) is fine.
  static constexpr double kOverlapTolerance = 0.001;

  // `model` may be null: a world without a robot. Throws WorldError listing every overlap
  // (naming both objects and where they are written) and every bad initial joint.
  BulletWorld(WorldFile file, std::shared_ptr<const robot::RobotModel> model);
  ~BulletWorld() override;

  // One step at run time `t`; appends its events (world_ready on the first step).
  void step(double t, std::vector<WorldEvent>& events);

  // --- VirtualWorld ---
  [[nodiscard]] const WorldState& state() const override { return state_; }
  void set_robot_joints(const Eigen::Ref<const Eigen::VectorXd>& q) override;
  void set_human_part(std::string_view part, const Eigen::Isometry3d& pose) override;
  [[nodiscard]] std::vector<std::string> human_parts() const override;
  [[nodiscard]] std::vector<guard::WorldObject> obstacles() const override;
  // The shapes are made once (mesh hulls' vertices in the geometry frame); step() moves them.
  [[nodiscard]] std::vector<guard::WorldObject> robot_bodies() const override { return robot_bodies_; }

  [[nodiscard]] const WorldFile& file() const { return file_; }
  [[nodiscard]] const robot::RobotModel* model() const { return model_.get(); }
  // Every link's pose after the last step (empty without a robot).
  [[nodiscard]] const std::vector<Eigen::Isometry3d>& link_poses() const { return link_poses_; }
  // The end of a human part that is highest now (cylinders: the upper end of the axis;
  // boxes and spheres: the centre), e.g. the shoulder end of the upper arm.
  [[nodiscard]] Eigen::Vector3d human_part_top(std::size_t part) const;
  // The world as world_ready reports it: every object with its pose and size.
  [[nodiscard]] nlohmann::json describe() const;

 private:
  void refresh_state(double t);
  void build_robot_bodies();
  void place_robot_bodies();

  WorldFile file_;
  std::shared_ptr<const robot::RobotModel> model_;
  BulletScene scene_;
  ButtonLogic logic_;
  DoorLogic doors_;
  Eigen::VectorXd requested_q_;  // set_robot_joints, applied at the next step
  std::vector<Eigen::Isometry3d> human_requested_;
  std::vector<Eigen::Isometry3d> link_poses_;
  std::vector<BulletScene::Reach> reach_;
  std::vector<ButtonEvent> button_events_;
  std::vector<BulletScene::Push> push_;
  std::vector<DoorEvent> door_events_;
  std::vector<double> cap_depth_;                 // where the scene's caps are
  std::vector<double> door_offset_;               // where the scene's door panels are
  std::vector<guard::WorldObject> robot_bodies_;  // in link order, then <collision> order
  struct BodyFrame {
    std::size_t link = 0;
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // the geometry frame in the link frame
  };
  std::vector<BodyFrame> body_frames_;  // per robot body
  WorldState state_;
  bool announced_ = false;
};

}  // namespace selfsim::world
