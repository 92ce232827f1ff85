// Private to the guard library (not installed): CollisionGuard::Impl, the guard's bodies,
// bounds and scratch, with the Bullet shape helpers it uses. collision_guard.cpp (the
// public methods) and motion_check.cpp (the motion check) share it.
#pragma once

#ifndef BT_USE_DOUBLE_PRECISION
#error "selfsim links only Bullet's double-precision build: BT_USE_DOUBLE_PRECISION must be defined"
#endif

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpa2.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "hull_support.hpp"
#include "motion_check.hpp"
#include "selfsim/guard/collision_guard.hpp"
#include "selfsim/util/nearest.hpp"
#include "separation.hpp"

namespace selfsim::guard {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline btTransform to_bt(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  const Eigen::Vector3d& t = T.translation();
  return btTransform(btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                     btVector3(t.x(), t.y(), t.z()));
}

// A convex collision shape with its bounding sphere (centre in the shape frame).
struct ShapeData {
  std::shared_ptr<btConvexShape> shape;
  std::shared_ptr<const ConvexHull> hull;  // meshes only
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;
  double core_margin = 0.0;                   // Bullet's own margin of the shape (a sphere's radius; else 0)
  const HillClimbHullShape* climb = nullptr;  // the shape, when it climbs (a large hull)

  [[nodiscard]] SupportShape support() const { return {shape.get(), climb, core_margin}; }
};

inline ShapeData make_box(const Eigen::Vector3d& size, const std::string& what) {
  if (!(size.minCoeff() > 0.0) || !size.allFinite()) throw GuardError(what + ": a box needs positive finite sizes");
  ShapeData s;
  auto box = std::make_shared<btBoxShape>(btVector3(size.x() / 2, size.y() / 2, size.z() / 2));
  box->setMargin(0.0);  // explicit: no inflation (Bullet's default is 4 cm)
  s.shape = box;
  s.radius = size.norm() / 2;
  return s;
}

inline ShapeData make_cylinder(double radius, double length, const std::string& what) {
  if (!(radius > 0.0 && length > 0.0) || !std::isfinite(radius) || !std::isfinite(length)) {
    throw GuardError(what + ": a cylinder needs a positive finite radius and length");
  }
  ShapeData s;
  auto cyl = std::make_shared<btCylinderShapeZ>(btVector3(radius, radius, length / 2));
  cyl->setMargin(0.0);
  s.shape = cyl;
  s.radius = std::hypot(radius, length / 2);
  return s;
}

inline ShapeData make_sphere(double radius, const std::string& what) {
  if (!(radius > 0.0) || !std::isfinite(radius)) throw GuardError(what + ": a sphere needs a positive finite radius");
  ShapeData s;
  s.shape = std::make_shared<btSphereShape>(radius);  // a point with margin = radius: exact
  s.radius = radius;
  s.core_margin = radius;
  return s;
}

inline ShapeData make_hull(std::shared_ptr<const ConvexHull> hull) {
  ShapeData s;
  Eigen::AlignedBox3d box;
  for (const auto& v : hull->vertices) box.extend(v);
  std::shared_ptr<btConvexHullShape> shape;
  if (hull->vertices.size() >= HullSupport::kClimbFrom) {
    auto climbing = std::make_shared<HillClimbHullShape>(*hull);
    s.climb = climbing.get();
    shape = std::move(climbing);
  } else {
    std::vector<btVector3> pts;
    pts.reserve(hull->vertices.size());
    for (const auto& v : hull->vertices) pts.emplace_back(v.x(), v.y(), v.z());
    shape = std::make_shared<btConvexHullShape>(&pts[0][0], static_cast<int>(pts.size()), sizeof(btVector3));
  }
  shape->setMargin(0.0);
  s.shape = shape;
  s.centre = box.center();
  for (const auto& v : hull->vertices) s.radius = std::max(s.radius, (v - s.centre).norm());
  s.hull = std::move(hull);
  return s;
}

// Signed distance between two convex shapes (negative: penetration depth), or nothing when
// Bullet gives no answer: GJK finds no distance (it fails, or says the shapes overlap) and
// EPA finds no depth either, or the answer is not a finite number (shapes or poses far
// outside the scale Bullet's tolerances are made for). The guard cannot tell such a pair
// apart from a collision, so every caller that decides refuses it (query_failed); before,
// such a pair counted as touching (distance 0), which a margin of 0 let through.
inline std::optional<double> signed_distance(const ShapeData& a, const btTransform& ta, const ShapeData& b,
                                             const btTransform& tb) {
  btGjkEpaSolver2::sResults r;
  const btVector3 guess = tb.getOrigin() - ta.getOrigin();
  if (btGjkEpaSolver2::Distance(a.shape.get(), ta, b.shape.get(), tb, guess, r)) {
    const double d = r.distance - a.core_margin - b.core_margin;
    if (std::isfinite(d)) return d;
    return std::nullopt;
  }
  btGjkEpaSolver2::sResults p;
  if (btGjkEpaSolver2::Penetration(a.shape.get(), ta, b.shape.get(), tb, guess, p, true) && std::isfinite(p.distance)) {
    return -std::abs(p.distance);
  }
  return std::nullopt;
}

// Upper bound on how far any point within `radius` of the centre c (world positions c0,
// c1 at the two poses) moved between body rotations R0 and R1: |c1 - c0| + r |R1 - R0|,
// with the spectral norm |R1 - R0| = 2 sin(theta / 2) = |R1 - R0|_F / sqrt(2) (R1 - R0 =
// R0 (R0^T R1 - I) has two equal singular values and a zero one), computed from the
// difference itself (no cancellation near theta = 0).
inline double rigid_displacement(const Eigen::Matrix3d& R0, const Eigen::Matrix3d& R1, const Eigen::Vector3d& c0,
                                 const Eigen::Vector3d& c1, double radius) {
  return (c1 - c0).norm() + radius * std::sqrt(0.5 * (R1 - R0).squaredNorm());
}
inline double rigid_displacement(const Eigen::Isometry3d& T0, const Eigen::Isometry3d& T1,
                                 const Eigen::Vector3d& centre, double radius) {
  return rigid_displacement(T0.linear(), T1.linear(), T0 * centre, T1 * centre, radius);
}

// 0, 1, 2 when `axis` is exactly +-x, +-y, +-z; else -1.
inline int axis_kind_of(const Eigen::Vector3d& axis) {
  for (int k = 0; k < 3; ++k) {
    if (std::abs(axis[k]) == 1.0 && axis[(k + 1) % 3] == 0.0 && axis[(k + 2) % 3] == 0.0) return k;
  }
  return -1;
}

// Hidden: nothing outside the library calls it, so its calls to itself need not go through
// the PLT (the motion check's per-pair steps are small and called for every pair).
struct __attribute__((visibility("hidden"))) CollisionGuard::Impl {
  const robot::RobotModel* model = nullptr;
  AllowedCollisions allowed;
  GuardOptions options;
  GuardStats stats;

  // Robot bodies.
  std::vector<BodyInfo> infos;
  std::vector<ShapeData> shapes;
  // Path bound of each body: its moving ancestor joints, nearest first.
  struct PathEntry {
    std::size_t child_link;  // the joint's child link: its origin is on the joint axis
    Eigen::Vector3d axis;    // in the joint (= child link) frame
    Eigen::Index dof;
    double mult;   // |mimic multiplier| (1 for a degree of freedom)
    double crude;  // configuration-free bound on the distance of the body from the joint origin
    bool prismatic;
    int axis_kind;  // 0, 1, 2: the axis is +-x, +-y, +-z; -1: general
  };
  std::vector<std::vector<PathEntry>> path;
  // Forward kinematics restricted to the links bodies hang from (and their ancestors).
  struct FkStep {
    Eigen::Isometry3d origin;
    Eigen::Vector3d axis;
    std::size_t link, parent;
    Eigen::Index dof;  // -1: fixed
    double mult, offset;
    bool prismatic;
    int axis_kind = -1;             // 0, 1, 2: the axis is +-x, +-y, +-z (a cheaper rotation); -1: general
    double axis_sign = 1.0;         // its sign
    bool translation_only = false;  // origin's rotation is the identity
  };
  std::vector<FkStep> fk;
  std::vector<std::size_t> limited_mimics;  // mimic joints with position limits
  // Sweep bound, per body: prefix sums of its path terms (see check_motion()): entry
  // path_off[i] + k is the sum of the k nearest terms of body i.
  std::vector<std::size_t> path_off;
  std::vector<double> D_pref;   // the bound below (tight), computed on demand (D_done)
  std::vector<double> Dc_pref;  // the same sums with every term's crude bound (no square root)
  std::vector<char> D_done;
  std::vector<char> origin_identity;  // per body: its collision origin is the identity
  std::size_t root = 0;
  std::map<const robot::TriangleMesh*, std::shared_ptr<const ConvexHull>> hull_cache;

  // ia / ib: index into D_pref of the part of a's / b's path below the pair's lowest
  // common ancestor link (the joints above it move both bodies rigidly together).
  struct SelfPair {
    std::uint32_t a, b;
    std::uint32_t ia, ib;
  };
  std::vector<SelfPair> pairs;
  std::vector<btVector3> pair_direction;  // per pair: its last proving direction (bounded())

  struct Object {
    WorldObject def;
    ShapeData shape;
    btTransform bt;
    double margin = 0.0;
    std::vector<double> lb;            // stream: lower bound per robot body at the last safe pose
    std::vector<char> skip;            // allowed contact per robot body
    std::vector<btVector3> direction;  // per robot body: its last proving direction (bounded_object())
  };
  std::vector<Object> objects;
  std::set<std::pair<std::string, std::string>, std::less<>> allowed_contacts;  // (link, object)

  // Scratch.
  std::vector<Eigen::Isometry3d> link_poses;
  std::vector<Eigen::Isometry3d> body_poses;
  std::vector<btTransform> body_bt;
  std::vector<Eigen::Vector3d> body_centres;
  std::vector<char> link_dirty;  // place_from: the links it recomputed

  // Stream state.
  bool started = false;
  Eigen::VectorXd safe_q;
  std::uint64_t sequence = 0;
  std::vector<Eigen::Isometry3d> safe_poses;  // body poses at safe_q
  std::vector<Eigen::Isometry3d> safe_links;  // link poses at safe_q
  std::vector<btTransform> safe_bt;
  std::vector<Eigen::Vector3d> safe_centres;  // body bounding-sphere centres at safe_q
  std::vector<double> pair_lb;                // per self pair, at safe_q
  std::vector<double> scratch_self_out;
  std::vector<std::vector<double>> scratch_world_out;
  std::vector<std::vector<double>> scratch_world_lb;

  double tolerance(double margin) const {
    if (options.motion_tolerance > 0) return options.motion_tolerance;
    return margin > 0 ? margin / 2 : 1e-4;
  }

  void build() {
    const auto& links = model->links();
    const auto& joints = model->joints();
    for (std::size_t l = 0; l < links.size(); ++l) {
      for (std::size_t g = 0; g < links[l].collisions.size(); ++g) {
        const robot::Geometry& geom = links[l].collisions[g];
        const std::string what = "link '" + links[l].name + "' collision " + std::to_string(g) +
                                 (geom.name.empty() ? "" : " ('" + geom.name + "')");
        ShapeData s;
        if (const auto* box = std::get_if<robot::Box>(&geom.shape)) {
          s = make_box(box->size, what);
        } else if (const auto* cyl = std::get_if<robot::Cylinder>(&geom.shape)) {
          s = make_cylinder(cyl->radius, cyl->length, what);
        } else if (const auto* sph = std::get_if<robot::Sphere>(&geom.shape)) {
          s = make_sphere(sph->radius, what);
        } else {
          const robot::MeshShape* mesh = geom.mesh();
          auto& cached = hull_cache[mesh->mesh.get()];
          if (!cached) {
            try {
              cached = std::make_shared<const ConvexHull>(
                  compute_convex_hull(mesh->mesh->vertices, what + " mesh '" + mesh->uri + "'"));
            } catch (const GuardError&) {
              throw;
            } catch (const Error& e) {
              throw GuardError(e.what());
            }
          }
          s = make_hull(cached);
        }
        BodyInfo info;
        info.name = links[l].name;
        info.link = l;
        info.geometry = g;
        info.origin = geom.origin;
        infos.push_back(info);

        // Path-bound coefficients: walk from the link to the root.
        const Eigen::Vector3d c_link = geom.origin * s.centre;
        double acc = c_link.norm() + s.radius;  // reach of the body from the link origin
        std::vector<PathEntry> entries;
        std::optional<std::size_t> jn = links[l].parent_joint;
        while (jn) {
          const robot::Joint& j = joints[*jn];
          if (j.is_moving()) {
            std::optional<std::size_t> dof = j.dof;
            double mult = 1.0;
            if (j.mimic) {
              dof = joints[j.mimic->joint].dof;
              mult = std::abs(j.mimic->multiplier);
            }
            if (!dof) throw GuardError("joint '" + j.name + "' mimics a joint that is not a degree of freedom");
            entries.push_back({j.child_link, j.axis, static_cast<Eigen::Index>(*dof), mult, acc,
                               j.type == robot::JointType::Prismatic, axis_kind_of(j.axis)});
          }
          acc += j.origin.translation().norm();
          if (j.type == robot::JointType::Prismatic) {
            const double lo = std::abs(j.limits.lower), hi = std::abs(j.limits.upper);
            const double travel = std::max(std::isfinite(lo) ? lo : 0.0, std::isfinite(hi) ? hi : 0.0);
            double mult = j.mimic ? std::abs(j.mimic->multiplier) : 1.0;
            // A mimic prismatic joint's travel follows its leader's limits.
            if (j.mimic) {
              const auto& leader = joints[j.mimic->joint];
              const double llo = std::abs(leader.limits.lower), lhi = std::abs(leader.limits.upper);
              acc += mult * std::max(std::isfinite(llo) ? llo : 0.0, std::isfinite(lhi) ? lhi : 0.0) +
                     std::abs(j.mimic->offset);
            } else {
              acc += travel;
            }
          }
          jn = model->links()[j.parent_link].parent_joint;
        }
        path.push_back(std::move(entries));
        shapes.push_back(std::move(s));
      }
    }
    allowed.check_links(*model, "the allowed-collision set");
    for (std::uint32_t a = 0; a < infos.size(); ++a) {
      for (std::uint32_t b = a + 1; b < infos.size(); ++b) {
        if (infos[a].link == infos[b].link) continue;
        if (allowed.contains(infos[a].name, infos[b].name)) continue;
        pairs.push_back({a, b, 0, 0});
      }
    }
    pair_direction.assign(pairs.size(), btVector3(0, 0, 0));
    // Prefix offsets, and each pair's part of its paths below the lowest common ancestor.
    path_off.resize(infos.size());
    std::size_t off = 0;
    for (std::size_t i = 0; i < infos.size(); ++i) {
      path_off[i] = off;
      off += path[i].size() + 1;
    }
    D_pref.assign(off, 0.0);
    Dc_pref.assign(off, 0.0);
    D_done.assign(infos.size(), 0);
    for (const auto& info : infos) origin_identity.push_back(info.origin.matrix() == Eigen::Matrix4d::Identity());
    auto ancestors = [&](std::size_t l) {
      std::vector<std::size_t> chain{l};
      while (links[l].parent_joint) {
        l = joints[*links[l].parent_joint].parent_link;
        chain.push_back(l);
      }
      return chain;
    };
    for (auto& pr : pairs) {
      const auto ca = ancestors(infos[pr.a].link), cb = ancestors(infos[pr.b].link);
      const std::set<std::size_t> in_b(cb.begin(), cb.end());
      std::size_t lca = ca.back();
      for (std::size_t l : ca) {
        if (in_b.count(l)) {
          lca = l;
          break;
        }
      }
      // The moving joints on the way from a body's link up to the ancestor: a prefix of
      // its path (nearest first).
      auto below = [&](std::size_t l) {
        std::uint32_t k = 0;
        while (l != lca) {
          const robot::Joint& j = joints[*links[l].parent_joint];
          if (j.is_moving()) ++k;
          l = j.parent_link;
        }
        return k;
      };
      pr.ia = static_cast<std::uint32_t>(path_off[pr.a] + below(infos[pr.a].link));
      pr.ib = static_cast<std::uint32_t>(path_off[pr.b] + below(infos[pr.b].link));
    }
    // The FK program: every link a body hangs from, with its ancestors, in tree order.
    std::vector<char> needed(links.size(), 0);
    for (const auto& info : infos) {
      std::size_t l = info.link;
      while (!needed[l]) {
        needed[l] = 1;
        if (!links[l].parent_joint) break;
        l = joints[*links[l].parent_joint].parent_link;
      }
    }
    root = model->root_link();
    for (std::size_t l : model->links_in_tree_order()) {
      if (!needed[l] || !links[l].parent_joint) continue;
      const robot::Joint& j = joints[*links[l].parent_joint];
      FkStep step{j.origin, j.axis, l, j.parent_link, -1, 1.0, 0.0, j.type == robot::JointType::Prismatic};
      step.translation_only = j.origin.linear() == Eigen::Matrix3d::Identity();
      step.axis_kind = axis_kind_of(j.axis);
      if (step.axis_kind >= 0) step.axis_sign = j.axis[step.axis_kind] > 0 ? 1.0 : -1.0;
      if (j.is_moving()) {
        if (j.mimic) {
          step.dof = static_cast<Eigen::Index>(*joints[j.mimic->joint].dof);
          step.mult = j.mimic->multiplier;
          step.offset = j.mimic->offset;
        } else {
          step.dof = static_cast<Eigen::Index>(*j.dof);
        }
      }
      fk.push_back(step);
    }
    for (std::size_t j = 0; j < joints.size(); ++j) {
      if (joints[j].mimic && joints[j].limits.has_position_limits()) limited_mimics.push_back(j);
    }
    link_poses.resize(links.size(), Eigen::Isometry3d::Identity());
    links1.resize(links.size(), Eigen::Isometry3d::Identity());
    link_dirty.assign(links.size(), 1);
    body_poses.resize(infos.size());
    body_bt.resize(infos.size());
    body_centres.resize(infos.size());
    poses1.resize(infos.size());
    bt1.resize(infos.size());
    centres1.resize(infos.size());
  }

  // --- geometry at a configuration ----------------------------------------------------
  // One FK step: the child link's pose from its parent's. Every path (pose check, motion,
  // stream) goes through it, so all of them see the same poses for the same q.
  static void step_pose(const FkStep& st, const Eigen::Isometry3d& P, const Eigen::Ref<const Eigen::VectorXd>& q,
                        Eigen::Isometry3d& T) {
    if (st.translation_only) {
      T.linear() = P.linear();
      T.translation() = P.translation() + P.linear() * st.origin.translation();
    } else {
      T = P * st.origin;
    }
    if (st.dof < 0) return;
    const double x = st.mult * q[st.dof] + st.offset;
    if (st.prismatic) {
      T.translation() += T.linear() * (st.axis * x);
    } else if (st.axis_kind >= 0) {
      // T.linear() * R(axis, x) for a coordinate axis: two columns turn.
      const double a = st.axis_sign * x;
      const double c = std::cos(a), sn = std::sin(a);
      const int i = (st.axis_kind + 1) % 3, k = (st.axis_kind + 2) % 3;
      const Eigen::Vector3d ci = T.linear().col(i), ck = T.linear().col(k);
      T.linear().col(i) = c * ci + sn * ck;
      T.linear().col(k) = c * ck - sn * ci;
    } else {
      T.linear() = T.linear() * Eigen::AngleAxisd(x, st.axis).toRotationMatrix();
    }
  }

  void forward(const Eigen::Ref<const Eigen::VectorXd>& q) {
    link_poses[root] = options.base;
    for (const FkStep& st : fk) step_pose(st, link_poses[st.parent], q, link_poses[st.link]);
  }

  void place(const Eigen::Ref<const Eigen::VectorXd>& q) {
    forward(q);
    for (std::size_t i = 0; i < infos.size(); ++i) {
      body_poses[i] = link_poses[infos[i].link] * infos[i].origin;
      body_centres[i] = body_poses[i] * shapes[i].centre;
      body_bt[i] = to_bt(body_poses[i]);
    }
  }

  // Incremental FK and body placement: the poses at q into (links, poses, bt, centres),
  // reusing those at q0 (links0, poses0, bt0, centres0) for every link whose joints up to
  // the root all have the same value in q and q0 (bit for bit: the reused pose is the one
  // step_pose computes for q). Sets link_dirty to the links recomputed.
  void place_from(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& q0,
                  const std::vector<Eigen::Isometry3d>& links0, const std::vector<Eigen::Isometry3d>& poses0,
                  const std::vector<btTransform>& bt0, const std::vector<Eigen::Vector3d>& centres0,
                  std::vector<Eigen::Isometry3d>& links, std::vector<Eigen::Isometry3d>& poses,
                  std::vector<btTransform>& bt, std::vector<Eigen::Vector3d>& centres) {
    links[root] = options.base;
    link_dirty[root] = 0;
    for (const FkStep& st : fk) {
      const bool dirty = link_dirty[st.parent] || (st.dof >= 0 && q[st.dof] != q0[st.dof]);
      link_dirty[st.link] = dirty;
      if (dirty) {
        step_pose(st, links[st.parent], q, links[st.link]);
      } else {
        links[st.link] = links0[st.link];
      }
    }
    for (std::size_t i = 0; i < infos.size(); ++i) {
      if (link_dirty[infos[i].link]) {
        if (origin_identity[i]) {
          poses[i] = links[infos[i].link];
        } else {
          poses[i] = links[infos[i].link] * infos[i].origin;
        }
        centres[i] = poses[i] * shapes[i].centre;
        bt[i] = to_bt(poses[i]);
      } else {
        poses[i] = poses0[i];
        centres[i] = centres0[i];
        bt[i] = bt0[i];
      }
    }
  }

  double sphere_gap(std::size_t a, std::size_t b) const {
    return (body_centres[a] - body_centres[b]).norm() - shapes[a].radius - shapes[b].radius;
  }
  double object_gap(std::size_t a, const Object& o) const {
    return (body_centres[a] - o.def.pose * o.shape.centre).norm() - shapes[a].radius - o.shape.radius;
  }
  // Nothing when the query failed (signed_distance).
  std::optional<double> exact(std::size_t a, std::size_t b) {
    ++stats.narrow_phase;
    return signed_distance(shapes[a], body_bt[a], shapes[b], body_bt[b]);
  }
  std::optional<double> exact_object(std::size_t a, const Object& o) {
    ++stats.narrow_phase;
    return signed_distance(shapes[a], body_bt[a], o.shape, o.bt);
  }

  // Self pair p's signed distance with body transforms T, or a lower bound on it when one
  // at least `threshold` is proven (proven_separation, warm-started from the pair's last
  // proving direction): enough wherever the distance serves as a lower bound or is
  // compared with a threshold. Nothing when Bullet's query failed.
  std::optional<double> bounded(std::uint32_t p, const std::vector<btTransform>& T, double threshold) {
    ++stats.narrow_phase;
    const SelfPair& pair = pairs[p];
    const ShapeData &sa = shapes[pair.a], &sb = shapes[pair.b];
    const btVector3 ca = T[pair.a](btVector3(sa.centre.x(), sa.centre.y(), sa.centre.z()));
    const btVector3 cb = T[pair.b](btVector3(sb.centre.x(), sb.centre.y(), sb.centre.z()));
    if (auto bound =
            proven_separation(sa.support(), T[pair.a], sb.support(), T[pair.b], ca, cb, threshold, pair_direction[p])) {
      return bound;
    }
    return signed_distance(sa, T[pair.a], sb, T[pair.b]);
  }

  // The same for body a and world object k.
  std::optional<double> bounded_object(std::size_t k, std::uint32_t a, const std::vector<btTransform>& T,
                                       double threshold) {
    ++stats.narrow_phase;
    Object& o = objects[k];
    const ShapeData& sa = shapes[a];
    const btVector3 ca = T[a](btVector3(sa.centre.x(), sa.centre.y(), sa.centre.z()));
    const btVector3 co = o.bt(btVector3(o.shape.centre.x(), o.shape.centre.y(), o.shape.centre.z()));
    if (auto bound =
            proven_separation(sa.support(), T[a], o.shape.support(), o.bt, ca, co, threshold, o.direction[a])) {
      return bound;
    }
    return signed_distance(sa, T[a], o.shape, o.bt);
  }

  Verdict self_verdict(std::size_t a, std::size_t b, double d, double m, double s) const {
    return Verdict::make_collision(VerdictKind::SelfCollision, infos[a].name, infos[b].name, d, m, s);
  }
  Verdict world_verdict(std::size_t a, const Object& o, double d, double s) const {
    return Verdict::make_collision(VerdictKind::WorldCollision, infos[a].name, o.def.name, d, o.margin, s);
  }
  // A failed distance query of body a and body b (object < 0) or world object `object`, at s.
  Verdict failed_query_verdict(std::size_t a, std::int64_t object, std::size_t b, double s) const {
    if (object < 0) return Verdict::make_query_failed(infos[a].name, infos[b].name, false, s);
    return Verdict::make_query_failed(infos[a].name, objects[static_cast<std::size_t>(object)].def.name, true, s);
  }

  // --- NaN and limits -------------------------------------------------------------------
  void check_size(const Eigen::Ref<const Eigen::VectorXd>& q) const {
    if (static_cast<std::size_t>(q.size()) != model->dof()) {
      throw GuardError("a joint vector of size " + std::to_string(q.size()) + " for robot '" + model->name() +
                       "', which has " + std::to_string(model->dof()) + " degrees of freedom");
    }
  }

  std::optional<Verdict> nan_check(const Eigen::Ref<const Eigen::VectorXd>& q) const {
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      if (!std::isfinite(q[i]))
        return Verdict::make_nan(model->joints()[model->dof_joints()[static_cast<std::size_t>(i)]].name);
    }
    return std::nullopt;
  }

  // Position limits; with clamp, clamps `q` in place and sets `clamped`.
  std::optional<Verdict> limit_check(Eigen::VectorXd& q, bool clamp, bool& clamped) const {
    const auto& lo = model->lower_limits();
    const auto& hi = model->upper_limits();
    constexpr double tol = 1e-9;
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      if (q[i] < lo[i] - tol || q[i] > hi[i] + tol) {
        if (clamp) {
          q[i] = std::clamp(q[i], lo[i], hi[i]);
          clamped = true;
        } else {
          const auto& name = model->joints()[model->dof_joints()[static_cast<std::size_t>(i)]].name;
          return Verdict::make_limit(name, q[i], q[i] < lo[i] ? lo[i] : hi[i]);
        }
      }
    }
    // Mimic joints (never clamped: their leader is within its own limits).
    const auto& joints = model->joints();
    for (std::size_t j : limited_mimics) {
      const double p = model->joint_position(q, j);
      if (p < joints[j].limits.lower - tol || p > joints[j].limits.upper + tol) {
        return Verdict::make_limit(joints[j].name, p,
                                   p < joints[j].limits.lower ? joints[j].limits.lower : joints[j].limits.upper);
      }
    }
    return std::nullopt;
  }

  // --- pose check (stateless) -------------------------------------------------------------
  Verdict collisions_at_current(double self_margin) {
    for (std::uint32_t i = 0; i < pairs.size(); ++i) {
      const SelfPair& p = pairs[i];
      // sphere_gap(a, b) >= m, squared (no square root): both sides are >= 0.
      const double reach = shapes[p.a].radius + shapes[p.b].radius + self_margin;
      if ((body_centres[p.a] - body_centres[p.b]).squaredNorm() >= reach * reach) {
        ++stats.pairs_skipped;
        continue;
      }
      const std::optional<double> d = bounded(i, body_bt, self_margin);
      if (!d) return failed_query_verdict(p.a, -1, p.b, 1.0);
      if (*d < self_margin) return self_verdict(p.a, p.b, *d, self_margin, 1.0);
    }
    for (std::size_t k = 0; k < objects.size(); ++k) {
      const Object& o = objects[k];
      for (std::uint32_t a = 0; a < infos.size(); ++a) {
        if (o.skip[a]) continue;
        if (object_gap(a, o) >= o.margin) {
          ++stats.pairs_skipped;
          continue;
        }
        const std::optional<double> d = bounded_object(k, a, body_bt, o.margin);
        if (!d) return failed_query_verdict(a, static_cast<std::int64_t>(k), 0, 1.0);
        if (*d < o.margin) return world_verdict(a, o, *d, 1.0);
      }
    }
    return Verdict::make_ok();
  }

  Verdict check_pose(const Eigen::Ref<const Eigen::VectorXd>& q_in, double self_margin) {
    check_size(q_in);
    if (auto v = nan_check(q_in)) return *v;
    Eigen::VectorXd q = q_in;
    bool clamped = false;
    if (auto v = limit_check(q, false, clamped)) return *v;
    place(q);
    return collisions_at_current(self_margin);
  }

  // --- motion (conservative advancement): motion_check.cpp -------------------------------
  // A pair the first pass could not certify, followed along the segment: margin m,
  // tolerance tol, sweep bound D, and a lower bound d on its distance at s.
  struct Active {
    std::uint32_t a;
    std::int32_t object;  // -1: self pair; else object index
    std::uint32_t index;  // pair index (self) or body index (world)
    double m, tol, D, s, d;

    // Up to where the pair cannot come closer than m - tol (see the header).
    [[nodiscard]] double advancement_limit() const { return s + (d - m + tol) / D; }
  };
  std::vector<Active> active;
  std::vector<double> e_body;
  std::vector<Eigen::Isometry3d> poses1, links1;
  std::vector<btTransform> bt1;
  std::vector<Eigen::Vector3d> centres1;

  Eigen::VectorXd dq_scratch, qs_scratch;

  // Checks the segment from query.start_configuration (q0) to query.target_configuration
  // (q1). On success leaves the poses at q1 in links1 / poses1 / bt1 / centres1 and writes
  // lower bounds on each pair's distance at q1 into `target_self_pair_bounds` (per entry of
  // `pairs`) and `target_world_pair_bounds[k]` (per body, for object k).
  Verdict check_motion(const MotionQuery& query, std::vector<double>& target_self_pair_bounds,
                       std::vector<std::vector<double>>& target_world_pair_bounds);
  // Its steps (motion_check.cpp). Those returning an optional verdict return the collision
  // they found, if any.
  void bound_body_motions(const MotionQuery& query);
  void accumulate_crude_sweep_bounds(std::size_t body);
  void compute_tight_sweep_bounds(std::size_t body, const MotionQuery& query);
  std::optional<Verdict> certify_self_pairs(const MotionQuery& query, std::vector<double>& target_bounds);
  std::optional<Verdict> certify_self_pair_along_motion(std::uint32_t pair_index, const MotionQuery& query,
                                                        std::vector<double>& target_bounds);
  double self_pair_sweep_bound(const SelfPair& pair, double distance_bound, double m, const MotionQuery& query);
  std::optional<Verdict> check_self_pair_at_target(std::uint32_t pair_index, const MotionQuery& query,
                                                   std::vector<double>& target_bounds);
  std::optional<Verdict> certify_world_pairs(const MotionQuery& query, std::vector<std::vector<double>>& target_bounds);
  std::optional<Verdict> certify_world_pair_along_motion(std::size_t object_index, std::uint32_t body,
                                                         const Eigen::Vector3d& object_centre, const MotionQuery& query,
                                                         std::vector<double>& target_bounds);
  std::optional<Verdict> check_world_pair_at_target(std::size_t object_index, std::uint32_t body,
                                                    const Eigen::Vector3d& object_centre, const MotionQuery& query,
                                                    std::vector<double>& target_bounds);
  Verdict advance_over_active_pairs(const MotionQuery& query, std::vector<double>& target_self_pair_bounds,
                                    std::vector<std::vector<double>>& target_world_pair_bounds);
  [[nodiscard]] double next_sample_parameter() const;
  [[nodiscard]] Verdict unconverged_verdict(std::size_t samples, double certified) const;
  const std::vector<btTransform>& place_motion_sample(double s, const MotionQuery& query);
  std::optional<Verdict> advance_active_pairs_to(double s_next, bool at_end, const std::vector<btTransform>& transforms,
                                                 std::vector<double>& target_self_pair_bounds,
                                                 std::vector<std::vector<double>>& target_world_pair_bounds);
  std::optional<Verdict> measure_active_pair(Active& pair, double s_next, const std::vector<btTransform>& transforms);
  bool retire_if_certified(const Active& pair, std::vector<double>& target_self_pair_bounds,
                           std::vector<std::vector<double>>& target_world_pair_bounds);

  void refresh_object_skips(Object& o) {
    o.skip.assign(infos.size(), 0);
    for (std::size_t a = 0; a < infos.size(); ++a) {
      if (allowed_contacts.count({infos[a].name, o.def.name})) o.skip[a] = 1;
    }
  }

  Object* find_object(std::string_view name) {
    for (auto& o : objects) {
      if (o.def.name == name) return &o;
    }
    return nullptr;
  }
  Object& object(std::string_view name) {
    if (Object* o = find_object(name)) return *o;
    std::vector<std::string> names;
    for (const auto& o : objects) names.push_back(o.def.name);
    std::string msg = "no world object named '" + std::string(name) + "'";
    if (auto near = nearest_name(name, names)) msg += "; did you mean '" + *near + "'?";
    throw GuardError(msg);
  }
};

}  // namespace selfsim::guard
