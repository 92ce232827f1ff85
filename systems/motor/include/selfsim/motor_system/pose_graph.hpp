// PoseGraph: the Motor System's repertoire (thesis 1.4.4). A
// directed graph of poses (joint configurations); movements are paths through it;
// blended poses mix several example configurations by parameters.
//
// Two views of the same graph:
//   pose view      nodes are poses; an edge joins consecutive poses of a movement's path,
//                  and the rest pose and every movement's last pose lead into every
//                  movement's first pose (the transitions the Motor System makes between
//                  movements, timed by the joints' velocity limits);
//   movement view  nodes are movements; A leads to B when A's last pose leads to B's
//                  first pose in the pose view.
//
// Written in YAML (configs/robots/leo/posegraph.yaml documents the format) and checked
// against the robot model when loaded: unknown joints and poses, a movement with no path,
// a step too fast for a joint's velocity limit, a pose outside the joint limits, blend
// ranges that are empty: each an InputError naming the file, line and column.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "selfsim/motor_system/blended_pose.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::motor_system {

// How a step moves from the previous pose to its own: the fraction of the way covered
// at normalised time tau in [0, 1].
enum class Interpolation {
  MinimumJerk,  // 10 tau^3 - 15 tau^4 + 6 tau^5: starts and stops at rest (peak speed 1.875x the mean)
  Smooth,       // 3 tau^2 - 2 tau^3: a cubic that starts and stops at rest (peak speed 1.5x)
  Linear,       // tau: constant speed
};
[[nodiscard]] const char* to_string(Interpolation interpolation) noexcept;
// The fraction covered at tau, and the peak of its derivative (speed relative to the mean).
[[nodiscard]] double interpolate(Interpolation interpolation, double tau) noexcept;
[[nodiscard]] double peak_speed_factor(Interpolation interpolation) noexcept;

// One node of the pose view: a fixed configuration or a blended pose.
struct Pose {
  std::string name;
  Eigen::VectorXd configuration;     // fixed poses (empty for a blended one)
  std::optional<BlendedPose> blend;  // blended poses
  std::string zone;                  // the babbling zone it belongs to, if any

  [[nodiscard]] bool blended() const { return blend.has_value(); }
};

struct MovementStep {
  std::size_t pose = 0;   // index into PoseGraph::poses()
  double duration = 1.0;  // s, to move from the previous pose to this one (at least)
  double hold = 0.0;      // s, to stay at it afterwards
  Interpolation interpolation = Interpolation::MinimumJerk;
};

struct Movement {
  std::string name;
  std::string zone;  // right_arm, left_arm, torso, face, ... ("" for the whole body)
  std::string doc;
  std::vector<std::string> parameters;  // the blend parameters its poses take, in first-use order
  std::vector<std::string> contacts;    // links allowed to touch the movement's target object
  std::vector<MovementStep> steps;      // at least one
};

// The parameters a movement is played with (x, y of a push...).
using PoseParameters = std::map<std::string, double, std::less<>>;

class PoseGraph {
 public:
  // Throws InputError (file:line:column) for a malformed or inconsistent graph.
  [[nodiscard]] static PoseGraph load(const std::filesystem::path& file, const robot::RobotModel& model);
  [[nodiscard]] static PoseGraph parse(const std::string& yaml, const std::string& source,
                                       const robot::RobotModel& model);

  [[nodiscard]] std::size_t dof() const noexcept { return dof_; }
  [[nodiscard]] const std::vector<Pose>& poses() const noexcept { return poses_; }
  [[nodiscard]] const std::vector<Movement>& movements() const noexcept { return movements_; }
  [[nodiscard]] std::size_t rest() const noexcept { return rest_; }
  [[nodiscard]] std::optional<std::size_t> find_pose(std::string_view name) const;
  [[nodiscard]] std::optional<std::size_t> find_movement(std::string_view name) const;
  [[nodiscard]] std::vector<std::string> pose_names() const;
  [[nodiscard]] std::vector<std::string> movement_names() const;
  // The basis set of babbling poses of each zone (indices into poses()).
  [[nodiscard]] const std::map<std::string, std::vector<std::size_t>, std::less<>>& babbling() const noexcept {
    return babbling_;
  }
  // Poses of each zone babbling never uses, to check a learned body map on.
  [[nodiscard]] const std::map<std::string, std::vector<std::size_t>, std::less<>>& held_out() const noexcept {
    return held_out_;
  }

  // Pose view and movement view (see the header comment); ascending indices.
  [[nodiscard]] const std::vector<std::size_t>& pose_successors(std::size_t pose) const;
  [[nodiscard]] const std::vector<std::size_t>& movement_successors(std::size_t movement) const;
  // The movements whose path passes through a pose (a pose's place in the movement view).
  [[nodiscard]] const std::vector<std::size_t>& movements_through(std::size_t pose) const;

  // The configuration of a pose: its own, or its blend at `parameters`. Returns "" or the
  // sentence saying what is missing or out of range.
  [[nodiscard]] std::string configuration(std::size_t pose, const PoseParameters& parameters,
                                          Eigen::Ref<Eigen::VectorXd> out) const;

 private:
  PoseGraph() = default;
  void build_views();

  std::size_t dof_ = 0;
  std::vector<Pose> poses_;
  std::vector<Movement> movements_;
  std::size_t rest_ = 0;
  std::map<std::string, std::vector<std::size_t>, std::less<>> babbling_;
  std::map<std::string, std::vector<std::size_t>, std::less<>> held_out_;
  std::vector<std::vector<std::size_t>> pose_successors_;
  std::vector<std::vector<std::size_t>> movement_successors_;
  std::vector<std::vector<std::size_t>> movements_through_;
  friend class PoseGraphReader;
};

}  // namespace selfsim::motor_system
