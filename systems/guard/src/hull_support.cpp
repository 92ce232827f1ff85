// Support mapping by hill climbing on a hull's vertex adjacency (hull_support.hpp).
#include "hull_support.hpp"

#include <BulletCollision/BroadphaseCollision/btBroadphaseProxy.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace selfsim::guard {

HullSupport::HullSupport(const ConvexHull& hull) {
  const std::size_t n = hull.vertices.size();
  xyz_.reserve(3 * n);
  for (const auto& v : hull.vertices) xyz_.insert(xyz_.end(), {v.x(), v.y(), v.z()});
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& face : hull.faces) {
    for (std::size_t k = 0; k < face.size(); ++k) {
      const std::uint32_t a = face[k], b = face[(k + 1) % face.size()];
      edges.emplace_back(a, b);
      edges.emplace_back(b, a);
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  first_.assign(n + 1, 0);
  for (const auto& [a, b] : edges) ++first_[a + 1];
  for (std::size_t i = 0; i < n; ++i) first_[i + 1] += first_[i];
  neighbours_.reserve(edges.size());
  for (const auto& e : edges) neighbours_.push_back(e.second);
  for (const auto& v : hull.vertices) reach_ = std::max(reach_, v.norm());
  seen_.assign(n, 0);
}

std::uint32_t HullSupport::support(const btVector3& dir, std::uint32_t& hint) const {
  const std::uint32_t top = farthest(dir, hint);
  if (size() < kClimbFrom || std::isnan(dot(top, dir))) return top;
  hint = first_of_largest(top, dir);
  return hint;
}

std::uint32_t HullSupport::farthest(const btVector3& dir, std::uint32_t& hint) const {
  const auto n = static_cast<std::uint32_t>(size());
  if (n < kClimbFrom) {
    std::uint32_t best = 0;
    double best_dot = dot(0, dir);
    for (std::uint32_t i = 1; i < n; ++i) {
      const double d = dot(i, dir);
      if (d > best_dot) {
        best_dot = d;
        best = i;
      }
    }
    hint = best;
    return best;
  }
  // Steepest ascent: each step moves to the best neighbour; strict increase, so it ends.
  std::uint32_t current = hint < n ? hint : 0;
  double current_dot = dot(current, dir);
  if (std::isnan(current_dot)) return hint = 0;  // as Bullet's scan
  for (;;) {
    std::uint32_t next = current;
    double next_dot = current_dot;
    for (std::uint32_t k = first_[current]; k < first_[current + 1]; ++k) {
      const std::uint32_t v = neighbours_[k];
      const double d = dot(v, dir);
      if (d > next_dot) {
        next_dot = d;
        next = v;
      }
    }
    if (next == current) break;
    current = next;
    current_dot = next_dot;
  }
  hint = current;
  return current;
}

// From the top of the climb, every vertex within rounding of it (far more: 1e-9 of the
// hull's size), reached over edges between such vertices: the set of vertices at or above
// a level is connected on a convex polytope (each has a rising path to the top), and
// Bullet's pick, whose computed dot product is the largest, lies within rounding of the
// top. Usually the top alone, its neighbours all below the level.
std::uint32_t HullSupport::first_of_largest(std::uint32_t top, const btVector3& dir) const {
  if (++stamp_ == 0) {
    std::fill(seen_.begin(), seen_.end(), 0);
    stamp_ = 1;
  }
  const double level = dot(top, dir) - 1e-9 * reach_ * dir.length();
  std::uint32_t best = top;
  double best_dot = dot(top, dir);
  stack_.assign(1, top);
  seen_[top] = stamp_;
  while (!stack_.empty()) {
    const std::uint32_t u = stack_.back();
    stack_.pop_back();
    for (std::uint32_t k = first_[u]; k < first_[u + 1]; ++k) {
      const std::uint32_t v = neighbours_[k];
      if (seen_[v] == stamp_) continue;
      seen_[v] = stamp_;
      const double d = dot(v, dir);
      if (!(d >= level)) continue;
      if (d > best_dot || (d == best_dot && v < best)) {
        best_dot = d;
        best = v;
      }
      stack_.push_back(v);
    }
  }
  return best;
}

HillClimbHullShape::HillClimbHullShape(const ConvexHull& hull)
    : btConvexHullShape(nullptr, 0, sizeof(btVector3)), support_(hull) {
  for (const auto& v : hull.vertices) addPoint(btVector3(v.x(), v.y(), v.z()), false);
  recalcLocalAabb();
  m_shapeType = CUSTOM_CONVEX_SHAPE_TYPE;
}

btVector3 HillClimbHullShape::localGetSupportingVertexWithoutMargin(const btVector3& dir) const {
  return support_.vertex(support_.support(dir, hint_));
}

void HillClimbHullShape::batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* dirs, btVector3* out,
                                                                           int count) const {
  for (int i = 0; i < count; ++i) {
    out[i] = support_.vertex(support_.support(dirs[i], hint_));
    out[i][3] = dirs[i].dot(out[i]);  // Bullet's convention: the support value in w
  }
}

}  // namespace selfsim::guard
