// Private to the guard library (not installed): the support mapping of a convex hull (its
// vertex farthest along a direction), by hill climbing on the hull's vertex adjacency from
// the last support vertex, and HillClimbHullShape, a btConvexHullShape whose support
// queries (Bullet's GJK and EPA included) go through it. Bullet's own btConvexHullShape
// scans every vertex for each query; for hulls of a few hundred vertices that scan was
// most of the guard's time. On a convex polytope a vertex no neighbour of which lies
// farther along the direction is a farthest vertex, so the climb is exact. The answer is
// then made the very vertex Bullet's scan picks (the first of the largest dot products,
// computed the same way): the vertices within a hair of the top are connected on the hull,
// so a search from the top over them finds it. That matters beyond ties of support value:
// Bullet's GJK queries each of its simplex's directions again to place the witness points,
// and a different vertex of the same face would put them elsewhere.
#pragma once

#ifndef BT_USE_DOUBLE_PRECISION
#error "selfsim links only Bullet's double-precision build: BT_USE_DOUBLE_PRECISION must be defined"
#endif

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>

#include <cstdint>
#include <vector>

#include "selfsim/guard/convex_hull.hpp"

namespace selfsim::guard {

class HullSupport {
 public:
  explicit HullSupport(const ConvexHull& hull);

  // Below this many vertices a scan over all of them is as fast as climbing (and the guard
  // keeps Bullet's own btConvexHullShape).
  static constexpr std::size_t kClimbFrom = 24;

  // The index of the vertex Bullet's scan gives for `dir` (the first of those farthest
  // along it), climbing from `hint`, which it updates to the answer (the warm start of the
  // next query).
  [[nodiscard]] std::uint32_t support(const btVector3& dir, std::uint32_t& hint) const;
  // A vertex farthest along `dir`, not necessarily Bullet's pick among equally far ones
  // (enough for a bound: separation.hpp), climbing from `hint`, which it updates.
  [[nodiscard]] std::uint32_t farthest(const btVector3& dir, std::uint32_t& hint) const;
  [[nodiscard]] btVector3 vertex(std::uint32_t i) const { return {xyz_[3 * i], xyz_[3 * i + 1], xyz_[3 * i + 2]}; }
  [[nodiscard]] std::size_t size() const { return xyz_.size() / 3; }

 private:
  [[nodiscard]] double dot(std::uint32_t i, const btVector3& d) const {
    return xyz_[3 * i] * d.x() + xyz_[3 * i + 1] * d.y() + xyz_[3 * i + 2] * d.z();
  }
  [[nodiscard]] std::uint32_t first_of_largest(std::uint32_t top, const btVector3& dir) const;

  std::vector<double> xyz_;                // vertex i at 3 i
  double reach_ = 0.0;                     // the largest |vertex|
  std::vector<std::uint32_t> first_;       // neighbours of vertex i: neighbours_[first_[i] .. first_[i + 1])
  std::vector<std::uint32_t> neighbours_;  // the hull's edges, both ways
  // first_of_largest's search (mutable scratch: one query at a time, as for the shape below).
  mutable std::vector<std::uint32_t> seen_;  // the query's stamp when vertex i was reached
  mutable std::vector<std::uint32_t> stack_;
  mutable std::uint32_t stamp_ = 0;
};

// A btConvexHullShape (same points, same margin handling) answering support queries by
// HullSupport's climb. Its shape type is Bullet's CUSTOM_CONVEX_SHAPE_TYPE, so
// Bullet's non-virtual support dispatch (what btGjkEpaSolver2 calls) reaches the virtual
// override instead of its built-in scan. It keeps the last support vertex (mutable: the
// warm start), so one shape must not be queried from two threads at once, as the guard
// never does (one guard per thread, each with its own shapes).
class HillClimbHullShape : public btConvexHullShape {
 public:
  explicit HillClimbHullShape(const ConvexHull& hull);

  btVector3 localGetSupportingVertexWithoutMargin(const btVector3& dir) const override;
  void batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* dirs, btVector3* out,
                                                         int count) const override;
  [[nodiscard]] const HullSupport& support() const { return support_; }
  [[nodiscard]] std::uint32_t& hint() const { return hint_; }

 private:
  HullSupport support_;
  mutable std::uint32_t hint_ = 0;
};

}  // namespace selfsim::guard
