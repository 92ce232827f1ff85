// Triangle meshes from files, through assimp: STL, COLLADA (.dae), OBJ and whatever else
// assimp reads. Faces are triangulated, identical vertices joined, points and lines
// dropped, and the file's node transforms applied.
//
// Up axis: assimp brings COLLADA files into its Y-up convention (it honours the file's
// <up_axis> and <unit>). selfsim, like URDF, is Z-up, so a COLLADA scene is then turned
// from Y-up to Z-up: a Z_UP file comes out as written, a Y_UP file comes out with its
// +y along +z. Formats without an up axis (STL, OBJ) are taken as Z-up, as written.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>

#include "selfsim/robot/geometry.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim::robot {

// A mesh file that cannot be read; where() is the file, message() says why (assimp's
// own words where it has some).
class MeshLoadError : public InputError {
 public:
  using InputError::InputError;
};

// Loads `file` and multiplies every vertex by `scale` (per axis). Throws MeshLoadError
// if the file is missing, unreadable, or holds no triangles.
[[nodiscard]] TriangleMesh load_mesh(const std::filesystem::path& file,
                                     const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

// Loaded meshes keyed by file (absolute, normalised), its modification time, and scale.
// Thread-safe. Share one cache between models (LoadOptions::mesh_cache) to load each
// file once.
class MeshCache {
 public:
  // The mesh of `file` at `scale`, loaded on first use. Throws MeshLoadError.
  [[nodiscard]] std::shared_ptr<const TriangleMesh> get(const std::filesystem::path& file,
                                                        const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());
  // Number of meshes held.
  [[nodiscard]] std::size_t size() const;
  // Number of times a file was actually read (cache misses).
  [[nodiscard]] std::size_t file_loads() const;
  void clear();

 private:
  using Key = std::tuple<std::string, long long, double, double, double>;
  mutable std::mutex mutex_;
  std::map<Key, std::shared_ptr<const TriangleMesh>> meshes_;
  std::size_t file_loads_ = 0;
};

}  // namespace selfsim::robot
