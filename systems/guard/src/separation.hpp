// Private to the guard library (not installed): a bounded distance query. For a yes / no
// answer at margin m the guard needs only a proof that two shapes are at least m apart,
// not their distance: a unit direction u with
//     min over B of u . b  -  max over A of u . a  >=  m
// is one (every point of B lies that far beyond every point of A along u). The search
// for u is GJK's, without its simplex: u points to the point of the Minkowski difference
// B - A nearest the origin found so far, and each step moves that point toward the
// difference's support point along -u. It stops as soon as the bound reaches m, or when
// the point found is itself nearer than m (no proof possible), or after a few steps; the
// caller then asks Bullet's GJK / EPA for the signed distance, so every pair found near
// or in contact is still measured exactly (and every refusal reports Bullet's distance).
#pragma once

#ifndef BT_USE_DOUBLE_PRECISION
#error "selfsim links only Bullet's double-precision build: BT_USE_DOUBLE_PRECISION must be defined"
#endif

#include <BulletCollision/CollisionShapes/btConvexShape.h>
#include <LinearMath/btTransform.h>

#include <optional>

#include "hull_support.hpp"

namespace selfsim::guard {

// One shape as the query sees it: Bullet's shape, its hill-climbing support when it is a
// large hull, and its core margin (a sphere's radius: the shape itself is its centre).
struct SupportShape {
  const btConvexShape* shape;
  const HillClimbHullShape* climb;  // null: Bullet's own support mapping
  double core_margin;
};

// A lower bound >= threshold on the distance of a (at ta) and b (at tb), or nothing when
// none was proven. `direction` is the starting direction from a to b in a's frame (zero:
// from a's centre `centre_a` to b's `centre_b`, both world); on a proof it is set to the
// proving one, to start the pair's next query.
std::optional<double> proven_separation(const SupportShape& a, const btTransform& ta, const SupportShape& b,
                                        const btTransform& tb, const btVector3& centre_a, const btVector3& centre_b,
                                        double threshold, btVector3& direction);

}  // namespace selfsim::guard
