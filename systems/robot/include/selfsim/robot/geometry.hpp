// The shapes of a robot link, as its URDF gives them: primitives (box, cylinder,
// sphere) and triangle meshes loaded through assimp. Every geometry carries its pose in
// the link frame (the URDF <origin>); a mesh's vertices are already scaled by the URDF
// `scale` and expressed in the geometry frame, so `origin * vertex` is in the link frame
// (`Geometry::mesh_in_link_frame()` does that for you).
//
// Frames follow URDF: a box is centred on its frame, a cylinder is centred with its axis
// along z, a sphere is centred.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace selfsim::robot {

// An indexed triangle mesh. Vertices are unique positions (identical ones are joined on
// load); each triangle holds three indices into `vertices`, counter-clockwise seen from
// outside when the source file was.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;

  // The axis-aligned box around all vertices (empty if there are none).
  [[nodiscard]] Eigen::AlignedBox3d bounds() const;
  // A copy with every vertex mapped through `pose`.
  [[nodiscard]] TriangleMesh transformed(const Eigen::Isometry3d& pose) const;
};

// A box with edge lengths `size` (x, y, z), centred on the geometry frame.
struct Box {
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

// A cylinder of `radius` and `length` along the geometry frame's z axis, centred on it.
struct Cylinder {
  double radius = 0.0;
  double length = 0.0;
};

// A sphere of `radius`, centred on the geometry frame.
struct Sphere {
  double radius = 0.0;
};

// A mesh file. `mesh` is shared between every geometry that uses the same file at the
// same scale (see MeshCache); it is never null in a loaded RobotModel.
struct MeshShape {
  std::string uri;                                  // as written in the URDF (package://, file:// or a path)
  std::filesystem::path path;                       // the file it resolved to
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  // the URDF scale, already applied to `mesh`
  std::shared_ptr<const TriangleMesh> mesh;
};

using Shape = std::variant<Box, Cylinder, Sphere, MeshShape>;

// One <collision> or <visual> element of a link.
struct Geometry {
  std::string name;                                          // the URDF name attribute; may be empty
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // geometry frame in the link frame
  Shape shape = Sphere{};
  std::optional<Eigen::Vector4d> color;  // visuals only: the material's rgba, if it gave one

  // "box", "cylinder", "sphere" or "mesh".
  [[nodiscard]] std::string_view kind() const;
  // The mesh, or nullptr for a primitive.
  [[nodiscard]] const MeshShape* mesh() const;
  // The mesh's vertices and triangles in the link frame (origin applied). Throws
  // selfsim::Error for a primitive.
  [[nodiscard]] TriangleMesh mesh_in_link_frame() const;
};

}  // namespace selfsim::robot
