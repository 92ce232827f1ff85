#include "selfsim/robot/geometry.hpp"

#include "selfsim/util/error.hpp"

namespace selfsim::robot {

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& v : vertices) box.extend(v);
  return box;
}

TriangleMesh TriangleMesh::transformed(const Eigen::Isometry3d& pose) const {
  TriangleMesh out;
  out.vertices.reserve(vertices.size());
  for (const auto& v : vertices) out.vertices.push_back(pose * v);
  out.triangles = triangles;
  return out;
}

namespace {
template <class... F>
struct Overload : F... {
  using F::operator()...;
};
template <class... F>
Overload(F...) -> Overload<F...>;
}  // namespace

std::string_view Geometry::kind() const {
  return std::visit(Overload{[](const Box&) { return std::string_view("box"); },
                             [](const Cylinder&) { return std::string_view("cylinder"); },
                             [](const Sphere&) { return std::string_view("sphere"); },
                             [](const MeshShape&) { return std::string_view("mesh"); }},
                    shape);
}

const MeshShape* Geometry::mesh() const { return std::get_if<MeshShape>(&shape); }

TriangleMesh Geometry::mesh_in_link_frame() const {
  const MeshShape* m = mesh();
  if (m == nullptr || !m->mesh) {
    throw Error("geometry '" + name + "' is a " + std::string(kind()) + ", not a loaded mesh");
  }
  return m->mesh->transformed(origin);
}

}  // namespace selfsim::robot
