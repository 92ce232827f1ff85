// Convex hulls through Bullet's btConvexHullComputer (double precision).
#include "selfsim/guard/convex_hull.hpp"

#ifndef BT_USE_DOUBLE_PRECISION
#error "selfsim links only Bullet's double-precision build: BT_USE_DOUBLE_PRECISION must be defined"
#endif

#include <LinearMath/btConvexHullComputer.h>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace selfsim::guard {

ConvexHull compute_convex_hull(const std::vector<Eigen::Vector3d>& points, const std::string& what) {
  for (const auto& p : points) {
    if (!p.allFinite()) throw Error(what + ": a vertex has a non-finite coordinate");
  }
  if (points.size() < 4) {
    throw Error(what + ": degenerate convex hull (" + std::to_string(points.size()) +
                " vertices; a hull needs at least 4 that span a volume)");
  }
  // Volume check: the centred points must span three dimensions.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov);
  const Eigen::Vector3d sv = svd.singularValues();  // descending
  if (!(sv[0] > 0.0) || std::sqrt(sv[2] / sv[0]) < 1e-7) {
    throw Error(what + ": degenerate convex hull (its " + std::to_string(points.size()) +
                " vertices lie on a plane, a line or a point; it encloses no volume)");
  }

  btConvexHullComputer computer;
  computer.compute(points.front().data(), static_cast<int>(sizeof(Eigen::Vector3d)), static_cast<int>(points.size()),
                   0.0, 0.0);
  ConvexHull hull;
  hull.vertices.reserve(static_cast<std::size_t>(computer.vertices.size()));
  for (int i = 0; i < computer.vertices.size(); ++i) {
    const btVector3& v = computer.vertices[i];
    hull.vertices.emplace_back(v.x(), v.y(), v.z());
  }
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& v : hull.vertices) centre += v;
  centre /= static_cast<double>(hull.vertices.size());
  for (int f = 0; f < computer.faces.size(); ++f) {
    const btConvexHullComputer::Edge* first = &computer.edges[computer.faces[f]];
    const btConvexHullComputer::Edge* e = first;
    std::vector<std::uint32_t> face;
    int guard = 0;
    do {
      face.push_back(static_cast<std::uint32_t>(e->getTargetVertex()));
      e = e->getNextEdgeOfFace();
    } while (e != first && ++guard < 100000);
    if (face.size() < 3) continue;
    // Orient counter-clockwise seen from outside.
    const Eigen::Vector3d& a = hull.vertices[face[0]];
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (std::size_t i = 1; i + 1 < face.size(); ++i) {
      normal += (hull.vertices[face[i]] - a).cross(hull.vertices[face[i + 1]] - a);
    }
    if (normal.dot(a - centre) < 0) std::reverse(face.begin(), face.end());
    hull.faces.push_back(std::move(face));
  }
  if (hull.vertices.size() < 4 || hull.faces.size() < 4) {
    throw Error(what + ": degenerate convex hull (" + std::to_string(hull.vertices.size()) + " hull vertices)");
  }
  return hull;
}

}  // namespace selfsim::guard
