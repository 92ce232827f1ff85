// The bounded distance query (separation.hpp).
#include "separation.hpp"

#include <algorithm>

namespace selfsim::guard {

namespace {

// So few steps prove most pairs that a longer search costs more than Bullet's GJK saves.
constexpr int kMaxSteps = 6;
// A proof must clear the threshold by this much (1 nm): Bullet's GJK, which decides the
// pairs left, then agrees with it whatever its own rounding.
constexpr double kProofSlack = 1e-9;

// The point of the shape at T farthest along the world direction d.
btVector3 world_support(const SupportShape& s, const btTransform& T, const btVector3& d) {
  const btVector3 local = d * T.getBasis();
  if (s.climb) return T(s.climb->support().vertex(s.climb->support().farthest(local, s.climb->hint())));
  return T(s.shape->localGetSupportVertexWithoutMarginNonVirtual(local));
}

}  // namespace

std::optional<double> proven_separation(const SupportShape& a, const btTransform& ta, const SupportShape& b,
                                        const btTransform& tb, const btVector3& centre_a, const btVector3& centre_b,
                                        double threshold, btVector3& direction) {
  const double cores = a.core_margin + b.core_margin;
  btVector3 u = direction.fuzzyZero() ? centre_b - centre_a : ta.getBasis() * direction;
  if (u.fuzzyZero()) return std::nullopt;
  u.normalize();
  btVector3 v(0, 0, 0);  // the nearest point of B - A to the origin found so far (set on step 0)
  for (int step = 0; step < kMaxSteps; ++step) {
    const btVector3 w = world_support(b, tb, -u) - world_support(a, ta, u);
    const double bound = u.dot(w) - cores;
    if (bound >= threshold + kProofSlack) {
      direction = u * ta.getBasis();  // in a's frame
      return bound;
    }
    if (step == 0) {
      v = w;
    } else {
      const btVector3 e = w - v;
      const double ee = e.length2();
      if (ee > 0) v += std::clamp(-v.dot(e) / ee, 0.0, 1.0) * e;
    }
    const double nearest = v.length();
    if (nearest - cores < threshold + kProofSlack) return std::nullopt;  // no direction can prove it
    u = v / nearest;
  }
  return std::nullopt;
}

}  // namespace selfsim::guard
