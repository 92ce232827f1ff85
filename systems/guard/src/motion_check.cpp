// The guard's motion check, by conservative advancement (collision_guard.hpp, "Motion
// check"). A first pass certifies every pair its bounds prove clear over the whole segment
// and measures the rest at q0; the pairs left are then followed along the segment, one
// sample at a time, until each is certified up to the end or found in collision.
#include "motion_check.hpp"

#include <algorithm>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "collision_guard_internal.hpp"

namespace selfsim::guard {

Verdict CollisionGuard::Impl::check_motion(const MotionQuery& query, std::vector<double>& target_self_pair_bounds,
                                           std::vector<std::vector<double>>& target_world_pair_bounds) {
  const Eigen::VectorXd& q0 = query.start_configuration;
  const Eigen::VectorXd& q1 = query.target_configuration;
  // The poses at q1, incrementally from q0's (links whose joints did not move keep theirs).
  place_from(q1, q0, query.start_link_poses, query.start_body_poses, query.start_body_transforms,
             query.start_body_centres, links1, poses1, bt1, centres1);
  dq_scratch = (q1 - q0).cwiseAbs();
  bound_body_motions(query);
  target_self_pair_bounds.resize(pairs.size());
  target_world_pair_bounds.resize(objects.size());
  active.clear();
  // First pass: certify what the bounds prove clear; the rest is measured.
  if (auto collision = certify_self_pairs(query, target_self_pair_bounds)) return std::move(*collision);
  if (auto collision = certify_world_pairs(query, target_world_pair_bounds)) return std::move(*collision);
  return advance_over_active_pairs(query, target_self_pair_bounds, target_world_pair_bounds);
}

// Along the segment a point of body i moves at most D_i (see the header): each joint
// contributes |dq| times a bound on the point's distance from its axis, the distance
// at q0 (start_link_poses) plus how far the joints below can move the point relative to
// the axis, and never more than the configuration-free bound (crude). Prefix sums:
// D_pref[path_off[i] + k] is the sum of the k nearest terms, the bound relative to the
// frame of the link above those k joints. Dc_pref holds the same sums with the crude
// bound of every term (no square root); the tight sums are computed only for the
// bodies of a pair the crude ones do not clear (compute_tight_sweep_bounds).
// Here: each body's rigid displacement bound e_body, and the crude sums when sweeping.
void CollisionGuard::Impl::bound_body_motions(const MotionQuery& query) {
  e_body.assign(infos.size(), 0.0);
  for (std::size_t i = 0; i < infos.size(); ++i) {
    if (!link_dirty[infos[i].link]) {  // no joint above the body moved: it did not move
      double* tight_prefix = &D_pref[path_off[i]];
      double* crude_prefix = &Dc_pref[path_off[i]];
      const std::size_t n = path[i].size();
      std::fill(tight_prefix, tight_prefix + n + 1, 0.0);
      std::fill(crude_prefix, crude_prefix + n + 1, 0.0);
      D_done[i] = 1;
      continue;
    }
    e_body[i] = rigid_displacement(query.start_body_poses[i].linear(), poses1[i].linear(), query.start_body_centres[i],
                                   centres1[i], shapes[i].radius);
    D_done[i] = 0;
    if (query.sweep) accumulate_crude_sweep_bounds(i);
  }
}

// Dc_pref of one body: its path terms with every joint's crude bound.
void CollisionGuard::Impl::accumulate_crude_sweep_bounds(std::size_t body) {
  double* crude_prefix = &Dc_pref[path_off[body]];
  const std::size_t n = path[body].size();
  double crude_sum = 0.0;
  crude_prefix[0] = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const PathEntry& entry = path[body][k];
    const double joint_step = entry.mult * dq_scratch[entry.dof];
    crude_sum += entry.prismatic ? joint_step : joint_step * entry.crude;
    crude_prefix[k + 1] = crude_sum;
  }
}

// D_pref of one body (once per check): the tight terms, from the distances of its centre
// at q0 from the joint axes.
void CollisionGuard::Impl::compute_tight_sweep_bounds(std::size_t body, const MotionQuery& query) {
  if (D_done[body]) return;
  D_done[body] = 1;
  double* prefix = &D_pref[path_off[body]];
  const Eigen::Vector3d& centre = query.start_body_centres[body];
  const std::size_t n = path[body].size();
  // The distances of the centre from the axes first (independent square roots), in
  // prefix[1..n]; then the sums, in place.
  for (std::size_t k = 0; k < n; ++k) {
    const PathEntry& entry = path[body][k];
    const Eigen::Isometry3d& joint_frame = query.start_link_poses[entry.child_link];
    const Eigen::Vector3d axis = entry.axis_kind >= 0 ? Eigen::Vector3d(joint_frame.linear().col(entry.axis_kind))
                                                      : joint_frame.linear() * entry.axis;
    prefix[k + 1] = (centre - joint_frame.translation()).cross(axis).norm();
  }
  double D = 0.0;
  prefix[0] = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const PathEntry& entry = path[body][k];
    const double joint_step = entry.mult * dq_scratch[entry.dof];
    if (entry.prismatic) {
      D += joint_step;
    } else if (joint_step != 0.0) {
      D += joint_step * std::min(prefix[k + 1] + shapes[body].radius + D, entry.crude);
    }
    prefix[k + 1] = D;
  }
}

std::optional<Verdict> CollisionGuard::Impl::certify_self_pairs(const MotionQuery& query,
                                                                std::vector<double>& target_bounds) {
  const double m = query.self_margin;
  // Plain pointers: the compiler cannot tell the stores below from the vectors' own.
  const SelfPair* pair_data = pairs.data();
  const double* start_bounds = query.start_self_pair_bounds.data();
  const double* crude_prefix = Dc_pref.data();
  const double* displacement = e_body.data();
  double* out = target_bounds.data();
  std::size_t skipped = 0;
  for (std::uint32_t p = 0; p < pairs.size(); ++p) {
    if (query.sweep) {
      // The common case in a stream, inline (certify_self_pair_along_motion's first test):
      // the crude sweep bound clears the pair.
      const SelfPair& pair = pair_data[p];
      const double distance_bound = start_bounds[p];
      const double crude = crude_prefix[pair.ia] + crude_prefix[pair.ib];
      if (distance_bound - crude >= m) {
        ++skipped;
        out[p] = distance_bound - std::min(displacement[pair.a] + displacement[pair.b], crude);
        continue;
      }
    }
    std::optional<Verdict> collision = query.sweep ? certify_self_pair_along_motion(p, query, target_bounds)
                                                   : check_self_pair_at_target(p, query, target_bounds);
    if (collision) {
      stats.pairs_skipped += skipped;
      return collision;
    }
  }
  stats.pairs_skipped += skipped;
  return std::nullopt;
}

// One self pair over the whole segment: certified by its bounds (its bound at q1 written),
// in collision at q0, or left to the conservative advancement (pushed on `active`).
std::optional<Verdict> CollisionGuard::Impl::certify_self_pair_along_motion(std::uint32_t pair_index,
                                                                            const MotionQuery& query,
                                                                            std::vector<double>& target_bounds) {
  const SelfPair& pair = pairs[pair_index];
  const std::uint32_t a = pair.a, b = pair.b;
  const double m = query.self_margin;
  double distance_bound = query.start_self_pair_bounds[pair_index];
  double D = Dc_pref[pair.ia] + Dc_pref[pair.ib];
  const bool crude_fails = distance_bound - D < m;
  if (crude_fails) {
    // The bounding spheres' gap at q0 first: the stored bound only decays from command
    // to command, and the gap costs one square root where the tight sweep bound costs
    // one per joint of both bodies.
    const std::vector<Eigen::Vector3d>& centres0 = query.start_body_centres;
    distance_bound = std::max(distance_bound, (centres0[a] - centres0[b]).norm() - shapes[a].radius - shapes[b].radius);
  }
  if (distance_bound - D < m) D = self_pair_sweep_bound(pair, distance_bound, m, query);
  // How much the distance can have dropped from q0 to q1: both bodies' rigid
  // displacements; the relative sweep bound bounds it too.
  const double e = std::min(e_body[a] + e_body[b], D);
  if (distance_bound - D >= m && !crude_fails) {  // only when called on its own: see certify_self_pairs
    ++stats.pairs_skipped;
    target_bounds[pair_index] = distance_bound - e;
    return std::nullopt;
  }
  const double target_sphere_gap = (centres1[a] - centres1[b]).norm() - shapes[a].radius - shapes[b].radius;
  if (distance_bound - D >= m) {
    ++stats.pairs_skipped;
    target_bounds[pair_index] = std::max(distance_bound - e, target_sphere_gap);
    return std::nullopt;
  }
  if (distance_bound < m) {
    // Enough to know whether it clears m over the whole segment (below that, exact).
    const std::optional<double> measured = bounded(pair_index, query.start_body_transforms, m + D);
    if (!measured) return failed_query_verdict(a, -1, b, 0.0);
    distance_bound = *measured;
    if (distance_bound < m) return self_verdict(a, b, distance_bound, m, 0.0);
    if (distance_bound - D >= m) {
      target_bounds[pair_index] = std::max(distance_bound - e, target_sphere_gap);
      return std::nullopt;
    }
  }
  active.push_back({a, -1, pair_index, m, tolerance(m), D, 0.0, distance_bound});
  return std::nullopt;
}

// The pair's relative sweep bound: the joints both bodies hang from move them together and
// cannot change their distance (see the header). The crude sums first; the tight ones when
// those do not clear the pair (lower bound `distance_bound` at q0, margin m).
double CollisionGuard::Impl::self_pair_sweep_bound(const SelfPair& pair, double distance_bound, double m,
                                                   const MotionQuery& query) {
  double D = Dc_pref[pair.ia] + Dc_pref[pair.ib];
  const bool crude_fails = distance_bound - D < m;
  if (crude_fails) {
    compute_tight_sweep_bounds(pair.a, query);
    compute_tight_sweep_bounds(pair.b, query);
    D = D_pref[pair.ia] + D_pref[pair.ib];
  }
  return D;
}

// One self pair at q1 only (no sweep): cleared by its bound there, else measured.
std::optional<Verdict> CollisionGuard::Impl::check_self_pair_at_target(std::uint32_t pair_index,
                                                                       const MotionQuery& query,
                                                                       std::vector<double>& target_bounds) {
  const SelfPair& pair = pairs[pair_index];
  const std::uint32_t a = pair.a, b = pair.b;
  const double m = query.self_margin;
  const double e = e_body[a] + e_body[b];
  const double target_sphere_gap = (centres1[a] - centres1[b]).norm() - shapes[a].radius - shapes[b].radius;
  const double bound = std::max(query.start_self_pair_bounds[pair_index] - e, target_sphere_gap);
  if (bound >= m) {
    ++stats.pairs_skipped;
    target_bounds[pair_index] = bound;
    return std::nullopt;
  }
  const std::optional<double> d = bounded(pair_index, bt1, m);
  if (!d) return failed_query_verdict(a, -1, b, 1.0);
  if (*d < m) return self_verdict(a, b, *d, m, 1.0);
  target_bounds[pair_index] = *d;
  return std::nullopt;
}

std::optional<Verdict> CollisionGuard::Impl::certify_world_pairs(const MotionQuery& query,
                                                                 std::vector<std::vector<double>>& target_bounds) {
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const Object& world_object = objects[k];
    target_bounds[k].assign(infos.size(), kInf);
    const Eigen::Vector3d object_centre = world_object.def.pose * world_object.shape.centre;
    for (std::uint32_t a = 0; a < infos.size(); ++a) {
      if (world_object.skip[a]) continue;
      std::optional<Verdict> collision =
          query.sweep ? certify_world_pair_along_motion(k, a, object_centre, query, target_bounds[k])
                      : check_world_pair_at_target(k, a, object_centre, query, target_bounds[k]);
      if (collision) return collision;
    }
  }
  return std::nullopt;
}

// One body and one world object over the whole segment, like
// certify_self_pair_along_motion with the body's whole path as its sweep bound (the
// object does not move with the robot).
std::optional<Verdict> CollisionGuard::Impl::certify_world_pair_along_motion(std::size_t object_index,
                                                                             std::uint32_t body,
                                                                             const Eigen::Vector3d& object_centre,
                                                                             const MotionQuery& query,
                                                                             std::vector<double>& target_bounds) {
  const Object& world_object = objects[object_index];
  const std::uint32_t a = body;
  const double m = world_object.margin;
  const double target_sphere_gap = (centres1[a] - object_centre).norm() - shapes[a].radius - world_object.shape.radius;
  compute_tight_sweep_bounds(a, query);
  const double D = D_pref[path_off[a] + path[a].size()];  // the world-frame bound: the whole path
  const double e = std::min(e_body[a], D);
  double distance_bound = query.start_world_pair_bounds[object_index][a];
  if (distance_bound - D < m) {
    const std::vector<Eigen::Vector3d>& centres0 = query.start_body_centres;
    distance_bound =
        std::max(distance_bound, (centres0[a] - object_centre).norm() - shapes[a].radius - world_object.shape.radius);
  }
  if (distance_bound - D >= m) {
    ++stats.pairs_skipped;
    target_bounds[a] = std::max(distance_bound - e, target_sphere_gap);
    return std::nullopt;
  }
  if (distance_bound < m) {
    const std::optional<double> measured = bounded_object(object_index, a, query.start_body_transforms, m + D);
    if (!measured) return failed_query_verdict(a, static_cast<std::int64_t>(object_index), 0, 0.0);
    distance_bound = *measured;
    if (distance_bound < m) return world_verdict(a, world_object, distance_bound, 0.0);
    if (distance_bound - D >= m) {
      target_bounds[a] = std::max(distance_bound - e, target_sphere_gap);
      return std::nullopt;
    }
  }
  active.push_back({a, static_cast<std::int32_t>(object_index), a, m, tolerance(m), D, 0.0, distance_bound});
  return std::nullopt;
}

// One body and one world object at q1 only (no sweep): cleared by the bound there, else
// measured.
std::optional<Verdict> CollisionGuard::Impl::check_world_pair_at_target(std::size_t object_index, std::uint32_t body,
                                                                        const Eigen::Vector3d& object_centre,
                                                                        const MotionQuery& query,
                                                                        std::vector<double>& target_bounds) {
  const Object& world_object = objects[object_index];
  const std::uint32_t a = body;
  const double m = world_object.margin;
  const double target_sphere_gap = (centres1[a] - object_centre).norm() - shapes[a].radius - world_object.shape.radius;
  const double bound = std::max(query.start_world_pair_bounds[object_index][a] - e_body[a], target_sphere_gap);
  if (bound >= m) {
    ++stats.pairs_skipped;
    target_bounds[a] = bound;
    return std::nullopt;
  }
  const std::optional<double> d = bounded_object(object_index, a, bt1, m);
  if (!d) return failed_query_verdict(a, static_cast<std::int64_t>(object_index), 0, 1.0);
  if (*d < m) return world_verdict(a, world_object, *d, 1.0);
  target_bounds[a] = *d;
  return std::nullopt;
}

// Conservative advancement over the pairs left. Intermediate poses go to link_poses /
// body_poses / body_bt / body_centres (incrementally from q0's); the endpoint's are bt1.
Verdict CollisionGuard::Impl::advance_over_active_pairs(const MotionQuery& query,
                                                        std::vector<double>& target_self_pair_bounds,
                                                        std::vector<std::vector<double>>& target_world_pair_bounds) {
  qs_scratch.resize(query.start_configuration.size());
  std::size_t samples = 0;
  while (!active.empty()) {
    double s_next = next_sample_parameter();
    const bool at_end = s_next >= 1.0 - 1e-12;
    if (!at_end && ++samples > options.max_motion_samples) return unconverged_verdict(samples - 1, s_next);
    const std::vector<btTransform>* transforms = &bt1;
    if (at_end) {
      s_next = 1.0;
    } else {
      transforms = &place_motion_sample(s_next, query);
    }
    ++stats.motion_samples;
    if (auto collision =
            advance_active_pairs_to(s_next, at_end, *transforms, target_self_pair_bounds, target_world_pair_bounds)) {
      return std::move(*collision);
    }
  }
  return Verdict::make_ok();
}

// The motion check gave up (max_motion_samples intermediate samples, the segment not yet
// certified): the part not checked is refused, never approved. Names the pair holding the
// advancement back (the smallest advancement limit) and how far the motion is certified
// (`certified`: every active pair is known clear up to there).
Verdict CollisionGuard::Impl::unconverged_verdict(std::size_t samples, double certified) const {
  const Active* slowest = &active.front();
  for (const auto& pair : active) {
    if (pair.advancement_limit() < slowest->advancement_limit()) slowest = &pair;
  }
  const double count = static_cast<double>(samples);
  if (slowest->object < 0) {
    const SelfPair& pair = pairs[slowest->index];
    return Verdict::make_motion_unconverged(infos[pair.a].name, infos[pair.b].name, false, count, certified);
  }
  return Verdict::make_motion_unconverged(
      infos[slowest->a].name, objects[static_cast<std::size_t>(slowest->object)].def.name, true, count, certified);
}

// The next sample: the nearest point up to which some active pair is known to keep clear.
double CollisionGuard::Impl::next_sample_parameter() const {
  double s_next = 1.0;
  for (const auto& pair : active) s_next = std::min(s_next, pair.advancement_limit());
  return std::min(1.0, s_next);
}

// The poses at q(s) = q0 + s (q1 - q0) into link_poses / body_poses / body_bt /
// body_centres, incrementally from q0's; returns their Bullet transforms.
const std::vector<btTransform>& CollisionGuard::Impl::place_motion_sample(double s, const MotionQuery& query) {
  const Eigen::VectorXd& q0 = query.start_configuration;
  const Eigen::VectorXd& q1 = query.target_configuration;
  qs_scratch = q0 + s * (q1 - q0);
  place_from(qs_scratch, q0, query.start_link_poses, query.start_body_poses, query.start_body_transforms,
             query.start_body_centres, link_poses, body_poses, body_bt, body_centres);
  return body_bt;
}

// One advancement step, to s_next (body transforms `transforms`): every active pair due
// there is measured, then each pair certified up to the end is retired; the others stay.
std::optional<Verdict> CollisionGuard::Impl::advance_active_pairs_to(
    double s_next, bool at_end, const std::vector<btTransform>& transforms,
    std::vector<double>& target_self_pair_bounds, std::vector<std::vector<double>>& target_world_pair_bounds) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < active.size(); ++i) {
    Active pair = active[i];
    const bool due = at_end || pair.advancement_limit() <= s_next + 1e-12;
    if (due) {
      if (auto collision = measure_active_pair(pair, s_next, transforms)) return collision;
    }
    if (retire_if_certified(pair, target_self_pair_bounds, target_world_pair_bounds)) continue;
    active[kept++] = pair;
  }
  active.resize(kept);
  return std::nullopt;
}

// The pair's exact distance at s_next: a collision below its margin, else its new
// distance bound d at s = s_next.
std::optional<Verdict> CollisionGuard::Impl::measure_active_pair(Active& pair, double s_next,
                                                                 const std::vector<btTransform>& transforms) {
  const std::uint32_t b = pair.object < 0 ? pairs[pair.index].b : 0;
  // Enough to know whether the pair clears m up to the end (retire_if_certified).
  const double threshold = pair.m + pair.D * (1.0 - s_next);
  const std::optional<double> d =
      pair.object < 0 ? bounded(pair.index, transforms, threshold)
                      : bounded_object(static_cast<std::size_t>(pair.object), pair.a, transforms, threshold);
  if (!d) return failed_query_verdict(pair.a, pair.object, b, s_next);
  if (*d < pair.m) {
    if (pair.object < 0) return self_verdict(pair.a, b, *d, pair.m, s_next);
    return world_verdict(pair.a, objects[static_cast<std::size_t>(pair.object)], *d, s_next);
  }
  pair.s = s_next;
  pair.d = *d;
  return std::nullopt;
}

// Whether the pair is certified up to the end (measured at s = 1, or d - D (1 - s) >= m);
// if so, writes its lower bound at q1.
bool CollisionGuard::Impl::retire_if_certified(const Active& pair, std::vector<double>& target_self_pair_bounds,
                                               std::vector<std::vector<double>>& target_world_pair_bounds) {
  const double rest = pair.d - pair.D * (1.0 - pair.s);
  if (!(pair.s >= 1.0 || rest >= pair.m)) return false;
  const double out = pair.s >= 1.0 ? pair.d : rest;
  if (pair.object < 0) {
    target_self_pair_bounds[pair.index] = out;
  } else {
    target_world_pair_bounds[static_cast<std::size_t>(pair.object)][pair.index] = out;
  }
  return true;
}

}  // namespace selfsim::guard
