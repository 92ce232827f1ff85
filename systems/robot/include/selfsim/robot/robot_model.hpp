// The robot's body: a kinematic tree of links and joints read from a URDF (through
// urdfdom), with each link's collision and visual geometry (meshes through assimp,
// primitives) and forward kinematics (Eigen).
//
// Indices. Links and joints are numbered in the order the URDF declares them. The
// joint vector `q` (Eigen::VectorXd of size dof()) holds one entry per degree of freedom:
// each revolute, continuous or prismatic joint that does not mimic another, in
// declaration order (dof_joints() lists them; Joint::dof is a joint's entry). Mimic
// joints follow their leader (position = multiplier * leader + offset); fixed joints
// have no entry. Units are radians and metres.
//
// Joint types: fixed, revolute, continuous, prismatic. Floating and planar joints are
// refused with an error (a robot base is placed with the `base` pose of
// forward_kinematics instead). Revolute and prismatic joints must have <limit>;
// continuous joints have no position limits (lower = -inf, upper = +inf). A <limit>
// velocity or effort of 0 is kept as 0 (the URDF gave none that is usable).
//
// A RobotModel is an immutable value: copy it freely (meshes are shared), use it from any
// number of threads.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "selfsim/robot/geometry.hpp"
#include "selfsim/robot/mesh_loader.hpp"
#include "selfsim/robot/resource.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim::robot {

// A URDF that cannot be used. where() is the URDF file (and the line of the offending
// element when known); message() names the link, joint or mesh at fault and, for parse
// errors, carries urdfdom's or assimp's own message.
class RobotModelError : public InputError {
 public:
  using InputError::InputError;
};

enum class JointType { Fixed, Revolute, Continuous, Prismatic };

// "fixed", "revolute", "continuous", "prismatic".
[[nodiscard]] const char* to_string(JointType type);

struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();  // rad or m
  double upper = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();  // rad/s or m/s
  double effort = std::numeric_limits<double>::infinity();    // N m or N

  [[nodiscard]] bool has_position_limits() const { return std::isfinite(lower) || std::isfinite(upper); }
};

// position = multiplier * position(joint) + offset.
struct Mimic {
  std::size_t joint = 0;  // the leader, an index into RobotModel::joints()
  double multiplier = 1.0;
  double offset = 0.0;
};

struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  std::size_t parent_link = 0;  // indices into RobotModel::links()
  std::size_t child_link = 0;
  // The joint frame in the parent link's frame; at position 0 the child link's frame is
  // the joint frame.
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit length, in the joint frame
  JointLimits limits;                               // all infinite for fixed joints
  std::optional<Mimic> mimic;
  std::optional<std::size_t> dof;  // the entry in the joint vector; none if fixed or mimic
  SourceLocation where;            // the URDF file and the line of <joint>

  [[nodiscard]] bool is_moving() const { return type != JointType::Fixed; }
};

struct Link {
  std::string name;
  std::optional<std::size_t> parent_joint;  // none for the root link
  std::vector<std::size_t> child_joints;    // in declaration order
  std::vector<Geometry> collisions;         // <collision> elements, in order
  std::vector<Geometry> visuals;            // <visual> elements, in order
  SourceLocation where;                     // the URDF file and the line of <link>
};

struct LoadOptions {
  PackagePaths package_paths;             // for package://NAME/... URIs
  std::shared_ptr<MeshCache> mesh_cache;  // shared between loads if given; else one per load
};

class RobotModel {
 public:
  // Reads a URDF file. Mesh URIs resolve through `options.package_paths` and against the
  // file's folder. Throws RobotModelError (see above).
  [[nodiscard]] static RobotModel load(const std::filesystem::path& urdf_file, const LoadOptions& options = {});
  // Reads URDF text; `source` names it in errors and relative mesh paths resolve against
  // `base_dir`.
  [[nodiscard]] static RobotModel parse(const std::string& urdf_xml, const std::string& source,
                                        const std::filesystem::path& base_dir, const LoadOptions& options = {});

  // The <robot name>, and the file it came from (empty when parsed from text).
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const std::filesystem::path& source_file() const { return source_file_; }

  [[nodiscard]] const std::vector<Link>& links() const { return links_; }
  [[nodiscard]] const std::vector<Joint>& joints() const { return joints_; }
  [[nodiscard]] std::size_t root_link() const { return root_; }
  // Every link once, each after its parent: the order forward kinematics visits them.
  [[nodiscard]] std::span<const std::size_t> links_in_tree_order() const { return tree_order_; }

  // Lookup by name; find_* return nothing for an unknown name, link_index / joint_index
  // / dof_index throw selfsim::Error naming it and the nearest known name.
  [[nodiscard]] std::optional<std::size_t> find_link(std::string_view name) const;
  [[nodiscard]] std::optional<std::size_t> find_joint(std::string_view name) const;
  [[nodiscard]] std::size_t link_index(std::string_view name) const;
  [[nodiscard]] std::size_t joint_index(std::string_view name) const;
  [[nodiscard]] const Link& link(std::string_view name) const { return links_[link_index(name)]; }
  [[nodiscard]] const Joint& joint(std::string_view name) const { return joints_[joint_index(name)]; }

  // Degrees of freedom: the size of the joint vector.
  [[nodiscard]] std::size_t dof() const { return dof_joints_.size(); }
  // The joint (index into joints()) of each joint-vector entry.
  [[nodiscard]] const std::vector<std::size_t>& dof_joints() const { return dof_joints_; }
  [[nodiscard]] std::vector<std::string> dof_names() const;
  // The joint-vector entry of a joint; the name must be a degree of freedom (not fixed,
  // not mimic), else dof_index throws.
  [[nodiscard]] std::optional<std::size_t> find_dof(std::string_view joint_name) const;
  [[nodiscard]] std::size_t dof_index(std::string_view joint_name) const;

  // Per joint-vector entry (continuous joints: -inf/+inf).
  [[nodiscard]] const Eigen::VectorXd& lower_limits() const { return lower_; }
  [[nodiscard]] const Eigen::VectorXd& upper_limits() const { return upper_; }
  [[nodiscard]] const Eigen::VectorXd& velocity_limits() const { return velocity_; }
  [[nodiscard]] const Eigen::VectorXd& effort_limits() const { return effort_; }

  // 0 for each entry, moved into the limits where 0 lies outside them.
  [[nodiscard]] Eigen::VectorXd neutral_configuration() const;
  // The neutral configuration with the named entries set; throws selfsim::Error for a
  // name that is not a degree of freedom.
  [[nodiscard]] Eigen::VectorXd configuration(const std::map<std::string, double, std::less<>>& positions) const;
  // `q` with every entry clamped into its position limits.
  [[nodiscard]] Eigen::VectorXd clamp_to_limits(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  // Whether every moving joint, mimic joints included, is within its position limits
  // (widened by `tolerance`).
  [[nodiscard]] bool within_position_limits(const Eigen::Ref<const Eigen::VectorXd>& q, double tolerance = 1e-9) const;
  // The position of any joint (fixed: 0; mimic: from its leader).
  [[nodiscard]] double joint_position(const Eigen::Ref<const Eigen::VectorXd>& q, std::size_t joint) const;

  // Forward kinematics: the pose of every link (indexed like links()) in the frame of
  // `base`, the pose given to the root link. `link_poses` is resized to links().size()
  // if needed and otherwise reused, so repeated calls allocate nothing. Throws
  // selfsim::Error if q.size() != dof().
  void forward_kinematics(const Eigen::Ref<const Eigen::VectorXd>& q, std::vector<Eigen::Isometry3d>& link_poses,
                          const Eigen::Isometry3d& base = Eigen::Isometry3d::Identity()) const;
  [[nodiscard]] std::vector<Eigen::Isometry3d> forward_kinematics(
      const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Isometry3d& base = Eigen::Isometry3d::Identity()) const;
  // One link's pose (computes the whole tree; prefer forward_kinematics in loops).
  [[nodiscard]] Eigen::Isometry3d link_pose(const Eigen::Ref<const Eigen::VectorXd>& q, std::string_view link,
                                            const Eigen::Isometry3d& base = Eigen::Isometry3d::Identity()) const;

  // Every distinct mesh the model uses (collision and visual), in order of first use.
  [[nodiscard]] std::vector<const MeshShape*> meshes() const;

 private:
  friend class UrdfBuilder;
  RobotModel() = default;
  void finish();  // builds indices, limits vectors, tree order and the FK program

  // One step of forward kinematics, flattened for speed.
  struct FkStep {
    Eigen::Isometry3d origin;
    Eigen::Vector3d axis;
    std::size_t link = 0;
    std::size_t parent = 0;
    JointType type = JointType::Fixed;
    std::ptrdiff_t q_index = -1;  // -1: fixed
    double multiplier = 1.0;
    double offset = 0.0;
  };

  std::string name_;
  std::filesystem::path source_file_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::size_t root_ = 0;
  std::vector<std::size_t> tree_order_;
  std::vector<std::size_t> dof_joints_;
  std::map<std::string, std::size_t, std::less<>> link_by_name_;
  std::map<std::string, std::size_t, std::less<>> joint_by_name_;
  Eigen::VectorXd lower_, upper_, velocity_, effort_;
  std::vector<FkStep> fk_steps_;
};

}  // namespace selfsim::robot
