// Convex hulls of collision meshes (computed with Bullet's btConvexHullComputer, exact, no
// shrinking). The guard uses one hull per link collision mesh; the benchmark hands the
// same hulls to its FCL baseline.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "selfsim/util/error.hpp"

namespace selfsim::guard {

struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;
  // Each face: vertex indices, counter-clockwise seen from outside.
  std::vector<std::vector<std::uint32_t>> faces;
};

// The hull of `points`. Throws Error naming `what` when the points span no volume (fewer
// than four points, or all on a plane, a line or a point: a degenerate hull), or hold a
// non-finite coordinate.
[[nodiscard]] ConvexHull compute_convex_hull(const std::vector<Eigen::Vector3d>& points, const std::string& what);

}  // namespace selfsim::guard
