#include "selfsim/robot/mesh_loader.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <numbers>
#include <string_view>
#include <system_error>

namespace selfsim::robot {
namespace {

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return out;
}

void collect(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& parent, TriangleMesh& out) {
  const Eigen::Matrix4d transform = parent * to_eigen(node.mTransformation);
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[i]];
    const auto first = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      out.vertices.push_back((transform * Eigen::Vector4d(p.x, p.y, p.z, 1.0)).head<3>());
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      out.triangles.push_back({first + face.mIndices[0], first + face.mIndices[1], first + face.mIndices[2]});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect(scene, *node.mChildren[c], transform, out);
}

bool is_collada(const aiScene& scene, const std::filesystem::path& file) {
  if (scene.mMetaData != nullptr) {
    aiString format;
    if (scene.mMetaData->Get("SourceAsset_Format", format)) {
      return std::string_view(format.C_Str()).find("Collada") != std::string_view::npos;
    }
  }
  std::string ext = file.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".dae" || ext == ".zae";
}

// Drops vertices no triangle uses and renumbers the rest.
void drop_unused_vertices(TriangleMesh& mesh) {
  std::vector<std::int64_t> remap(mesh.vertices.size(), -1);
  std::vector<Eigen::Vector3d> kept;
  kept.reserve(mesh.vertices.size());
  for (auto& triangle : mesh.triangles) {
    for (auto& index : triangle) {
      if (remap[index] < 0) {
        remap[index] = static_cast<std::int64_t>(kept.size());
        kept.push_back(mesh.vertices[index]);
      }
      index = static_cast<std::uint32_t>(remap[index]);
    }
  }
  mesh.vertices = std::move(kept);
}

}  // namespace

TriangleMesh load_mesh(const std::filesystem::path& file, const Eigen::Vector3d& scale) {
  const SourceLocation where{file.string()};
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw MeshLoadError(where, "mesh file does not exist");
  if (std::filesystem::is_directory(file, ec)) throw MeshLoadError(where, "mesh path is a folder, not a file");
  {
    std::ifstream probe(file, std::ios::binary);
    if (!probe) throw MeshLoadError(where, std::string("cannot open the mesh file: ") + std::strerror(errno));
  }

  Assimp::Importer importer;
  // Positions only: joining identical vertices then joins by position alone.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                                          aiComponent_COLORS | aiComponent_TEXCOORDS |
                                                          aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
                                                          aiComponent_TEXTURES | aiComponent_LIGHTS |
                                                          aiComponent_CAMERAS | aiComponent_MATERIALS);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(file.string(), aiProcess_RemoveComponent | aiProcess_Triangulate |
                                                              aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    const char* message = importer.GetErrorString();
    throw MeshLoadError(where, std::string("assimp cannot read the mesh: ") +
                                   (message != nullptr && *message != '\0' ? message : "no scene"));
  }

  // assimp's scene is Y-up for COLLADA (it has applied the file's up axis); selfsim is Z-up.
  Eigen::Matrix4d to_selfsim = Eigen::Matrix4d::Identity();
  if (is_collada(*scene, file)) {
    to_selfsim.topLeftCorner<3, 3>() =
        Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  }
  TriangleMesh mesh;
  collect(*scene, *scene->mRootNode, to_selfsim, mesh);
  drop_unused_vertices(mesh);
  if (mesh.triangles.empty()) throw MeshLoadError(where, "the mesh file holds no triangles");
  for (auto& v : mesh.vertices) v = v.cwiseProduct(scale);
  return mesh;
}

std::shared_ptr<const TriangleMesh> MeshCache::get(const std::filesystem::path& file, const Eigen::Vector3d& scale) {
  std::error_code ec;
  std::filesystem::path key_path = std::filesystem::weakly_canonical(file, ec);
  if (ec) key_path = std::filesystem::absolute(file).lexically_normal();
  long long stamp = 0;
  const auto time = std::filesystem::last_write_time(key_path, ec);
  if (!ec) stamp = static_cast<long long>(time.time_since_epoch().count());
  const Key key{key_path.string(), stamp, scale.x(), scale.y(), scale.z()};

  std::lock_guard lock(mutex_);
  if (auto it = meshes_.find(key); it != meshes_.end()) return it->second;
  auto mesh = std::make_shared<const TriangleMesh>(load_mesh(file, scale));
  ++file_loads_;
  meshes_.emplace(key, mesh);
  return mesh;
}

std::size_t MeshCache::size() const {
  std::lock_guard lock(mutex_);
  return meshes_.size();
}

std::size_t MeshCache::file_loads() const {
  std::lock_guard lock(mutex_);
  return file_loads_;
}

void MeshCache::clear() {
  std::lock_guard lock(mutex_);
  meshes_.clear();
}

}  // namespace selfsim::robot
