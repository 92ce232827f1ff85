// CollisionGuard: every motor command passes it before any actuator sees it (see
// systems/guard/README.md).
//
// Geometry. Each link collision mesh becomes one convex hull (computed once per mesh and
// cached), boxes, cylinders and spheres become Bullet primitives, all in Bullet's double
// build with the shape margin set to zero (Bullet's default would inflate every hull by
// 4 cm); distances come from Bullet's GJK, penetration depths from its EPA
// (btGjkEpaSolver2). Safety margins are the guard's own, explicit: a pair is in collision
// when its signed distance is below the margin (GuardOptions::margin for two links, the
// object's margin for a link and a world object). A margin of 0 checks true contact.
//
// Checks, in this order, for each submitted target:
//   1. every entry finite (else `nan JOINT`);
//   2. position limits (mimic joints included), rejected or clamped (LimitPolicy);
//   3. velocity limits: |target - previous| <= velocity * dt / velocity_peak_factor,
//      rejected or clamped. The actuator plays each step over dt with a time law whose
//      speed peaks above the step's mean (the drivers' upsampler: kTimeLawPeakFactor, 1.5
//      times, guarded_command.hpp), so the peak, not the mean, must keep the URDF limit;
//   4. the motion from the previous approved target to the new one, including the new
//      target itself: self-collision and collision with world objects.
//
// Motion check (sound). Along the straight joint-space segment q(s) = q0 + s (q1 - q0),
// no point of body B moves, between s and s', further than |s' - s| * D_B, with
//     D_B = sum over the moving joints j above B, nearest first, of |dq_j| * R_jB
// where, for a revolute joint, R_jB = min(crude_jB, dist0_jB + drift_jB): dist0 is the
// distance of B's bounding sphere from joint j's axis at q0 plus its radius, drift the
// sum of the terms of the joints between j and B (how far they can move B relative to
// j's axis over the segment), and crude the configuration-free bound (the chain's joint
// offsets from j down to B, prismatic travel included, plus B's reach from its link
// origin); a prismatic joint contributes |dq_j|, a mimic joint |multiplier| * |dq_leader|.
// For each pair (A, B) with margin m and a lower bound d on its distance at s, the
// motion is certified up to the end when d - D (1 - s) >= m, with D = D_A + D_B (or
// the tighter D_AB below; D_A for a link and a world object);
// otherwise the guard advances (conservative advancement) to
// s' = s + (d - m + tol) / D, up to which the pair cannot come closer than m - tol, and
// measures the exact distance there; below m is a collision at s'. The endpoint is always
// measured or certified to be at least m away. tol is GuardOptions::motion_tolerance
// (default m / 2, and 0.1 mm when m is 0), so along the whole motion no pair comes
// closer than m - tol and every sampled pose keeps m. A check that needs more than
// GuardOptions::max_motion_samples intermediate samples refuses the motion
// (motion_unconverged, naming the pair that held it back): the part it did not reach is
// never approved.
//
// Failed queries. Where Bullet's distance query gives no answer for a pair (GJK finds no
// distance and EPA no depth, or a non-finite one), the guard cannot tell the pair is
// apart: the pose or motion is refused (query_failed, naming the pair), at any margin.
//
// Pair-relative sweep bound. The distance of A and B does not change when both move
// rigidly together, so for a self pair only the joints below their lowest common ancestor
// link L count: D_AB = D_A|L + D_B|L, where D_B|L is the sum of the terms of the joints
// on the way from B's link up to L (a prefix of D_B's sum, nearest first; each term is
// frame-independent, so the same argument bounds B's motion in L's frame). The guard
// first tries the same sums with every term's crude bound (no square root) and computes
// the tight terms only for bodies of pairs those do not clear; both are upper bounds.
// World objects use the whole D_A (they do not move with the robot).
//
// Streams. Consecutive commands are close: the guard keeps, per pair, a lower bound on its
// distance at the last approved pose (the exact distance where it measured one, else a
// separating direction's proven bound: systems/guard/README.md, narrow phase). A new
// command lowers each bound by how far the distance can have dropped between the two
// endpoints: min(e_A + e_B, D_AB), with e the rigid displacement bound |dc| + r * 2
// sin(theta / 2) of each body's bounding sphere (2 sin(theta / 2) = |R1 - R0|_F / sqrt 2,
// computed from the difference of the rotations) and D_AB the sweep bound above, which
// bounds every point's path and so its end displacement too (for a world pair,
// min(e_A, D_A) less the object's own displacement when it is moved). The guard measures
// only the pairs whose bound no longer clears m + D. Nothing is skipped that the bounds
// do not prove clear, so a stream never misses a collision a fresh check would find.
//
// Incremental kinematics. A link whose joints up to the root all have, bit for bit, the
// same values at the new target as at the previous pose keeps its pose (and its bodies
// theirs, with e = D = 0): exactly the pose a full forward-kinematics pass would compute,
// so this is no approximation. Intermediate motion samples are placed the same way.
//
// A rejected command leaves the guard at its last approved pose; submit() then hands back
// a hold of that pose and the verdict naming the reason, for a `guard_rejected` event
// (guard_rejected_payload). Collisions are always rejected; limits per LimitPolicy.
//
// A CollisionGuard is not thread-safe (it keeps scratch space and the stream's bounds);
// use one per thread. check_pose() and check_motion() do not touch the stream state.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "selfsim/guard/allowed_collisions.hpp"
#include "selfsim/guard/convex_hull.hpp"
#include "selfsim/guard/guarded_command.hpp"
#include "selfsim/guard/verdict.hpp"
#include "selfsim/guard/world.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::guard {

// Bad guard input (a degenerate hull, an unknown object or link name...).
class GuardError : public Error {
 public:
  using Error::Error;
};

enum class LimitPolicy {
  Reject,  // a target outside the position or velocity limits is refused
  Clamp,   // it is clamped into them (then checked for collisions like any other)
};

struct GuardOptions {
  double margin = 0.005;       // m, between two links
  double world_margin = 0.02;  // m, default for world objects that give none
  LimitPolicy limits = LimitPolicy::Reject;
  bool check_velocity = true;  // velocity limits over dt (submit only)
  // The actuator's time-law peak factor: the peak speed within a step over its mean. The
  // mean step per tick is bounded by limit * dt / velocity_peak_factor (>= 1).
  double velocity_peak_factor = 1.0;        // kTimeLawPeakFactor for an upsampling driver (actuator.udp_motor)
  bool check_motion = true;                 // the motion between consecutive targets (submit only)
  double motion_tolerance = -1;             // m; negative: margin / 2 (0.1 mm when the margin is 0)
  std::size_t max_motion_samples = 100000;  // per motion check; more: refused (motion_unconverged)
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  // the robot's base in the world
};

// What submit() decided: the verdict and the command to send. When the target was
// refused, command is a hold of the last approved pose (is_hold()).
struct GuardDecision {
  Verdict verdict;
  GuardedCommand command;
  bool clamped = false;  // LimitPolicy::Clamp changed the target

  [[nodiscard]] bool approved() const { return verdict.ok(); }
};

// Work counters, for tests and the benchmark.
struct GuardStats {
  std::uint64_t narrow_phase = 0;   // bounded separation queries and GJK / EPA queries
  std::uint64_t pairs_skipped = 0;  // pairs cleared by a bound without a query
  std::uint64_t motion_samples = 0;
};

// One collision body: a link's collision geometry or a world object.
struct BodyInfo {
  std::string name;          // the link's name
  std::size_t link = 0;      // index into model().links()
  std::size_t geometry = 0;  // index into that link's collisions
  // The body frame in the link frame (the URDF collision <origin>).
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
};

// A pair of robot bodies closer than a margin (contacts()).
struct Contact {
  std::size_t body_a = 0, body_b = 0;  // indices into bodies(), body_a < body_b
  double distance = 0.0;               // signed (negative: penetration depth)
};

class CollisionGuard {
 public:
  // Builds the bodies of `model` (the model must outlive the guard). `allowed` pairs are
  // never checked; it should hold at least adjacent_pairs(model). Throws GuardError for a
  // degenerate collision mesh hull (naming the link and the mesh) or an allowed pair
  // naming an unknown link.
  CollisionGuard(const robot::RobotModel& model, AllowedCollisions allowed, GuardOptions options = {});
  ~CollisionGuard();
  CollisionGuard(CollisionGuard&&) noexcept;
  CollisionGuard& operator=(CollisionGuard&&) noexcept;
  CollisionGuard(const CollisionGuard&) = delete;
  CollisionGuard& operator=(const CollisionGuard&) = delete;

  [[nodiscard]] const robot::RobotModel& model() const;
  [[nodiscard]] const GuardOptions& options() const;
  [[nodiscard]] const AllowedCollisions& allowed() const;

  // --- World objects ---------------------------------------------------------------
  // Throws GuardError for a name already used or a degenerate convex mesh.
  void add_object(const WorldObject& object);
  // Throws GuardError for an unknown name.
  void set_object_pose(std::string_view name, const Eigen::Isometry3d& pose);
  void set_object_margin(std::string_view name, double margin);
  void remove_object(std::string_view name);
  [[nodiscard]] bool has_object(std::string_view name) const;
  [[nodiscard]] std::vector<std::string> object_names() const;
  // Deliberate contact (a fingertip pressing a button): the pair (link, object) is not
  // checked. The object need not exist yet. Throws GuardError for an unknown link.
  void allow_contact(std::string_view link, std::string_view object);
  void disallow_contact(std::string_view link, std::string_view object);

  // --- Stateless checks ------------------------------------------------------------
  // NaN, position limits, self- and world collision at q (stops at the first problem).
  [[nodiscard]] Verdict check_pose(const Eigen::Ref<const Eigen::VectorXd>& q);
  // Like check_pose with the given margin for link pairs (world objects keep theirs).
  [[nodiscard]] Verdict check_pose(const Eigen::Ref<const Eigen::VectorXd>& q, double self_margin);
  // check_pose(q1) plus the motion from q0 to q1 (see above). q0 should itself be safe.
  [[nodiscard]] Verdict check_motion(const Eigen::Ref<const Eigen::VectorXd>& q0,
                                     const Eigen::Ref<const Eigen::VectorXd>& q1);
  // The smallest signed distance over every checked pair at q, and the pair; NaN, naming
  // the pair, when a distance query failed (see "Failed queries").
  struct Closest {
    double distance = 0.0;
    std::string a, b;
  };
  [[nodiscard]] Closest closest_pair(const Eigen::Ref<const Eigen::VectorXd>& q);
  // Every checked pair of robot bodies closer than `self_margin` at q (no limit check); a
  // pair whose distance query failed is one of them, with distance NaN.
  [[nodiscard]] std::vector<Contact> contacts(const Eigen::Ref<const Eigen::VectorXd>& q, double self_margin,
                                              bool include_allowed = false);

  // --- The command stream ----------------------------------------------------------
  // Sets the robot's current pose (where it is now) after checking it (check_pose).
  // Returns the verdict; the pose is taken only when it is ok.
  [[nodiscard]] Verdict start(const Eigen::Ref<const Eigen::VectorXd>& q);
  [[nodiscard]] bool started() const;
  // Checks a target `dt` seconds after the previous one (see the header comment). Throws
  // GuardError if start() was never accepted or q has the wrong size.
  [[nodiscard]] GuardDecision submit(const Eigen::Ref<const Eigen::VectorXd>& target, double dt);
  // The last approved pose, as a command (a hold).
  [[nodiscard]] GuardedCommand hold() const;
  [[nodiscard]] const Eigen::VectorXd& last_safe() const;

  // --- Introspection ---------------------------------------------------------------
  [[nodiscard]] const std::vector<BodyInfo>& bodies() const;
  // The hull of a body that is a mesh, in the body frame (nullptr for a primitive).
  [[nodiscard]] const ConvexHull* hull(std::size_t body) const;
  // The robot body pairs checked against each other (indices into bodies()).
  [[nodiscard]] std::vector<std::pair<std::size_t, std::size_t>> checked_self_pairs() const;
  [[nodiscard]] const GuardStats& stats() const;
  void reset_stats();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace selfsim::guard
