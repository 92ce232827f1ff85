// CollisionGuard: see the header for what is checked and the bounds the motion check and
// the stream optimisation rely on.
#include "selfsim/guard/collision_guard.hpp"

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
#include <limits>
#include <map>
#include <set>

#include "selfsim/util/nearest.hpp"

namespace selfsim::guard {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

btTransform to_bt(const Eigen::Isometry3d& T) {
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
  double core_margin = 0.0;  // Bullet's own margin of the shape (a sphere's radius; else 0)
};

ShapeData make_box(const Eigen::Vector3d& size, const std::string& what) {
  if (!(size.minCoeff() > 0.0) || !size.allFinite()) throw GuardError(what + ": a box needs positive finite sizes");
  ShapeData s;
  auto box = std::make_shared<btBoxShape>(btVector3(size.x() / 2, size.y() / 2, size.z() / 2));
  box->setMargin(0.0);  // explicit: no inflation (Bullet's default is 4 cm)
  s.shape = box;
  s.radius = size.norm() / 2;
  return s;
}

ShapeData make_cylinder(double radius, double length, const std::string& what) {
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

ShapeData make_sphere(double radius, const std::string& what) {
  if (!(radius > 0.0) || !std::isfinite(radius)) throw GuardError(what + ": a sphere needs a positive finite radius");
  ShapeData s;
  s.shape = std::make_shared<btSphereShape>(radius);  // a point with margin = radius: exact
  s.radius = radius;
  s.core_margin = radius;
  return s;
}

ShapeData make_hull(std::shared_ptr<const ConvexHull> hull) {
  ShapeData s;
  std::vector<btVector3> pts;
  pts.reserve(hull->vertices.size());
  Eigen::AlignedBox3d box;
  for (const auto& v : hull->vertices) {
    pts.emplace_back(v.x(), v.y(), v.z());
    box.extend(v);
  }
  auto shape = std::make_shared<btConvexHullShape>(&pts[0][0], static_cast<int>(pts.size()), sizeof(btVector3));
  shape->setMargin(0.0);
  s.shape = shape;
  s.centre = box.center();
  for (const auto& v : hull->vertices) s.radius = std::max(s.radius, (v - s.centre).norm());
  s.hull = std::move(hull);
  return s;
}

// Signed distance between two convex shapes (negative: penetration depth). Where GJK and
// EPA both fail the pair is reported in contact (distance 0): the guard errs on the safe
// side.
double signed_distance(const ShapeData& a, const btTransform& ta, const ShapeData& b, const btTransform& tb) {
  btGjkEpaSolver2::sResults r;
  const btVector3 guess = tb.getOrigin() - ta.getOrigin();
  if (btGjkEpaSolver2::Distance(a.shape.get(), ta, b.shape.get(), tb, guess, r)) {
    return r.distance - a.core_margin - b.core_margin;
  }
  btGjkEpaSolver2::sResults p;
  if (btGjkEpaSolver2::Penetration(a.shape.get(), ta, b.shape.get(), tb, guess, p, true)) {
    return -std::abs(p.distance);
  }
  return 0.0;
}

// Upper bound on how far any point within `radius` of the centre c (world positions c0,
// c1 at the two poses) moved between body rotations R0 and R1: |c1 - c0| + r |R1 - R0|,
// with the spectral norm |R1 - R0| = 2 sin(theta / 2) = |R1 - R0|_F / sqrt(2) (R1 - R0 =
// R0 (R0^T R1 - I) has two equal singular values and a zero one), computed from the
// difference itself (no cancellation near theta = 0).
double rigid_displacement(const Eigen::Matrix3d& R0, const Eigen::Matrix3d& R1, const Eigen::Vector3d& c0,
                          const Eigen::Vector3d& c1, double radius) {
  return (c1 - c0).norm() + radius * std::sqrt(0.5 * (R1 - R0).squaredNorm());
}
double rigid_displacement(const Eigen::Isometry3d& T0, const Eigen::Isometry3d& T1, const Eigen::Vector3d& centre,
                          double radius) {
  return rigid_displacement(T0.linear(), T1.linear(), T0 * centre, T1 * centre, radius);
}

// 0, 1, 2 when `axis` is exactly +-x, +-y, +-z; else -1.
int axis_kind_of(const Eigen::Vector3d& axis) {
  for (int k = 0; k < 3; ++k) {
    if (std::abs(axis[k]) == 1.0 && axis[(k + 1) % 3] == 0.0 && axis[(k + 2) % 3] == 0.0) return k;
  }
  return -1;
}

}  // namespace

struct CollisionGuard::Impl {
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
  // Sweep bound, per body: prefix sums of its path terms (see motion()): entry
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

  struct Object {
    WorldObject def;
    ShapeData shape;
    btTransform bt;
    double margin = 0.0;
    std::vector<double> lb;  // stream: lower bound per robot body at the last safe pose
    std::vector<char> skip;  // allowed contact per robot body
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
  double exact(std::size_t a, std::size_t b) {
    ++stats.narrow_phase;
    return signed_distance(shapes[a], body_bt[a], shapes[b], body_bt[b]);
  }
  double exact_object(std::size_t a, const Object& o) {
    ++stats.narrow_phase;
    return signed_distance(shapes[a], body_bt[a], o.shape, o.bt);
  }

  Verdict self_verdict(std::size_t a, std::size_t b, double d, double m, double s) const {
    return Verdict::make_collision(VerdictKind::SelfCollision, infos[a].name, infos[b].name, d, m, s);
  }
  Verdict world_verdict(std::size_t a, const Object& o, double d, double s) const {
    return Verdict::make_collision(VerdictKind::WorldCollision, infos[a].name, o.def.name, d, o.margin, s);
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
    for (const auto& p : pairs) {
      if (sphere_gap(p.a, p.b) >= self_margin) {
        ++stats.pairs_skipped;
        continue;
      }
      const double d = exact(p.a, p.b);
      if (d < self_margin) return self_verdict(p.a, p.b, d, self_margin, 1.0);
    }
    for (auto& o : objects) {
      for (std::size_t a = 0; a < infos.size(); ++a) {
        if (o.skip[a]) continue;
        if (object_gap(a, o) >= o.margin) {
          ++stats.pairs_skipped;
          continue;
        }
        const double d = exact_object(a, o);
        if (d < o.margin) return world_verdict(a, o, d, 1.0);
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

  // --- motion (conservative advancement) --------------------------------------------------
  // Checks the segment from q0 (body poses `poses0`, `bt0`) to q1. `self_lb` / object
  // `lb_in` are lower bounds of each pair's distance at q0 (may be -inf: unknown). On
  // success leaves body poses of q1 in body_poses/body_bt and writes lower bounds at q1
  // into `self_out` and `world_out[k]`.
  struct Active {
    std::uint32_t a;
    std::int32_t object;  // -1: self pair; else object index
    std::uint32_t index;  // pair index (self) or body index (world)
    double m, tol, D, s, d;
  };
  std::vector<Active> active;
  std::vector<double> e_body;
  std::vector<Eigen::Isometry3d> poses1, links1;
  std::vector<btTransform> bt1;
  std::vector<Eigen::Vector3d> centres1;

  Eigen::VectorXd dq_scratch, qs_scratch;

  Verdict motion(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                 const std::vector<Eigen::Isometry3d>& link_poses0, const std::vector<Eigen::Isometry3d>& poses0,
                 const std::vector<btTransform>& bt0, const std::vector<Eigen::Vector3d>& centres0,
                 const std::vector<double>& self_lb, const std::vector<std::vector<double>>& world_lb,
                 std::vector<double>& self_out, std::vector<std::vector<double>>& world_out, double self_margin,
                 bool sweep) {
    const std::size_t nb = infos.size();
    // The poses at q1, incrementally from q0's (links whose joints did not move keep theirs).
    place_from(q1, q0, link_poses0, poses0, bt0, centres0, links1, poses1, bt1, centres1);
    dq_scratch = (q1 - q0).cwiseAbs();
    const Eigen::VectorXd& dq = dq_scratch;
    // Along the segment a point of body i moves at most D_i (see the header): each joint
    // contributes |dq| times a bound on the point's distance from its axis, the distance
    // at q0 (link_poses0) plus how far the joints below can move the point relative to
    // the axis, and never more than the configuration-free bound (crude). Prefix sums:
    // D_pref[path_off[i] + k] is the sum of the k nearest terms, the bound relative to the
    // frame of the link above those k joints. Dc_pref holds the same sums with the crude
    // bound of every term (no square root); the tight sums are computed only for the
    // bodies of a pair the crude ones do not clear.
    e_body.assign(nb, 0.0);
    for (std::size_t i = 0; i < nb; ++i) {
      double* pref = &D_pref[path_off[i]];
      double* cpref = &Dc_pref[path_off[i]];
      const std::size_t n = path[i].size();
      if (!link_dirty[infos[i].link]) {  // no joint above the body moved: it did not move
        std::fill(pref, pref + n + 1, 0.0);
        std::fill(cpref, cpref + n + 1, 0.0);
        D_done[i] = 1;
        continue;
      }
      e_body[i] =
          rigid_displacement(poses0[i].linear(), poses1[i].linear(), centres0[i], centres1[i], shapes[i].radius);
      D_done[i] = 0;
      if (!sweep) continue;
      double Dc = 0.0;
      cpref[0] = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        const PathEntry& e = path[i][k];
        const double dqj = e.mult * dq[e.dof];
        Dc += e.prismatic ? dqj : dqj * e.crude;
        cpref[k + 1] = Dc;
      }
    }
    auto tight = [&](std::size_t i) {
      if (D_done[i]) return;
      D_done[i] = 1;
      double* pref = &D_pref[path_off[i]];
      const Eigen::Vector3d& c = centres0[i];
      const std::size_t n = path[i].size();
      // The distances of the centre from the axes first (independent square roots), in
      // pref[1..n]; then the sums, in place.
      for (std::size_t k = 0; k < n; ++k) {
        const PathEntry& e = path[i][k];
        const Eigen::Isometry3d& J = link_poses0[e.child_link];
        const Eigen::Vector3d ax =
            e.axis_kind >= 0 ? Eigen::Vector3d(J.linear().col(e.axis_kind)) : J.linear() * e.axis;
        pref[k + 1] = (c - J.translation()).cross(ax).norm();
      }
      double D = 0.0;
      pref[0] = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        const PathEntry& e = path[i][k];
        const double dqj = e.mult * dq[e.dof];
        if (e.prismatic) {
          D += dqj;
        } else if (dqj != 0.0) {
          D += dqj * std::min(pref[k + 1] + shapes[i].radius + D, e.crude);
        }
        pref[k + 1] = D;
      }
    };
    self_out.resize(pairs.size());
    world_out.resize(objects.size());
    active.clear();

    auto gap1 = [&](std::uint32_t a, std::uint32_t b) {
      return (centres1[a] - centres1[b]).norm() - shapes[a].radius - shapes[b].radius;
    };
    // Exact distance at q0.
    auto exact_at0 = [&](std::uint32_t a, std::int32_t obj, std::uint32_t b) {
      ++stats.narrow_phase;
      if (obj < 0) return signed_distance(shapes[a], bt0[a], shapes[b], bt0[b]);
      return signed_distance(shapes[a], bt0[a], objects[static_cast<std::size_t>(obj)].shape,
                             objects[static_cast<std::size_t>(obj)].bt);
    };
    // Exact distance with body transforms `bt`.
    auto exact_with = [&](const std::vector<btTransform>& bt, std::uint32_t a, std::int32_t obj, std::uint32_t b) {
      ++stats.narrow_phase;
      if (obj < 0) return signed_distance(shapes[a], bt[a], shapes[b], bt[b]);
      return signed_distance(shapes[a], bt[a], objects[static_cast<std::size_t>(obj)].shape,
                             objects[static_cast<std::size_t>(obj)].bt);
    };

    // First pass: certify what the bounds prove clear; the rest is measured.
    const double* pref = D_pref.data();
    const double* cpref = Dc_pref.data();
    for (std::uint32_t p = 0; p < pairs.size(); ++p) {
      const SelfPair& pr = pairs[p];
      const std::uint32_t a = pr.a, b = pr.b;
      const double m = self_margin;
      double lb = self_lb[p];
      double D = 0.0, e = e_body[a] + e_body[b];
      if (sweep) {
        // The pair's relative sweep bound: the joints both bodies hang from move them
        // together and cannot change their distance (see the header). The crude sums
        // first; the tight ones when those do not clear the pair.
        D = cpref[pr.ia] + cpref[pr.ib];
        if (lb - D < m) {
          tight(a);
          tight(b);
          D = pref[pr.ia] + pref[pr.ib];
        }
        // How much the distance can have dropped from q0 to q1: both bodies' rigid
        // displacements; the relative sweep bound bounds it too.
        e = std::min(e, D);
        if (lb - D >= m) {  // the common case in a stream: no square root
          ++stats.pairs_skipped;
          self_out[p] = lb - e;
          continue;
        }
      }
      const double g1 = gap1(a, b);
      if (sweep) {
        lb = std::max(lb, (centres0[a] - centres0[b]).norm() - shapes[a].radius - shapes[b].radius);
        if (lb - D >= m) {
          ++stats.pairs_skipped;
          self_out[p] = std::max(lb - e, g1);
          continue;
        }
        if (lb < m) {
          lb = exact_at0(a, -1, b);
          if (lb < m) return self_verdict(a, b, lb, m, 0.0);
          if (lb - D >= m) {
            self_out[p] = std::max(lb - e, g1);
            continue;
          }
        }
        active.push_back({a, -1, p, m, tolerance(m), D, 0.0, lb});
      } else {
        const double bound = std::max(lb - e, g1);
        if (bound >= m) {
          ++stats.pairs_skipped;
          self_out[p] = bound;
          continue;
        }
        const double d = exact_with(bt1, a, -1, b);
        if (d < m) return self_verdict(a, b, d, m, 1.0);
        self_out[p] = d;
      }
    }
    for (std::size_t k = 0; k < objects.size(); ++k) {
      Object& o = objects[k];
      world_out[k].assign(nb, kInf);
      const Eigen::Vector3d oc = o.def.pose * o.shape.centre;
      for (std::uint32_t a = 0; a < nb; ++a) {
        if (o.skip[a]) continue;
        const double m = o.margin;
        const double g1 = (centres1[a] - oc).norm() - shapes[a].radius - o.shape.radius;
        double D = 0.0;
        if (sweep) {
          tight(a);
          D = pref[path_off[a] + path[a].size()];  // the world-frame bound: the whole path
        }
        const double e = sweep ? std::min(e_body[a], D) : e_body[a];
        double lb = world_lb[k][a];
        if (sweep) {
          if (lb - D < m) lb = std::max(lb, (centres0[a] - oc).norm() - shapes[a].radius - o.shape.radius);
          if (lb - D >= m) {
            ++stats.pairs_skipped;
            world_out[k][a] = std::max(lb - e, g1);
            continue;
          }
          if (lb < m) {
            lb = exact_at0(a, static_cast<std::int32_t>(k), 0);
            if (lb < m) return world_verdict(a, o, lb, 0.0);
            if (lb - D >= m) {
              world_out[k][a] = std::max(lb - e, g1);
              continue;
            }
          }
          active.push_back({a, static_cast<std::int32_t>(k), a, m, tolerance(m), D, 0.0, lb});
        } else {
          const double bound = std::max(lb - e, g1);
          if (bound >= m) {
            ++stats.pairs_skipped;
            world_out[k][a] = bound;
            continue;
          }
          const double d = exact_with(bt1, a, static_cast<std::int32_t>(k), 0);
          if (d < m) return world_verdict(a, o, d, 1.0);
          world_out[k][a] = d;
        }
      }
    }

    // Conservative advancement over the pairs left. Intermediate poses go to body_poses /
    // body_bt / body_centres (incrementally from q0's); the endpoint's are bt1.
    qs_scratch.resize(q0.size());
    int iterations = 0;
    while (!active.empty()) {
      double s_next = 1.0;
      for (const auto& x : active) s_next = std::min(s_next, x.s + (x.d - x.m + x.tol) / x.D);
      s_next = std::min(1.0, s_next);
      const bool at_end = s_next >= 1.0 - 1e-12 || ++iterations > 100000;
      const std::vector<btTransform>* bt = &bt1;
      if (at_end) {
        s_next = 1.0;
      } else {
        qs_scratch = q0 + s_next * (q1 - q0);
        place_from(qs_scratch, q0, link_poses0, poses0, bt0, centres0, link_poses, body_poses, body_bt, body_centres);
        bt = &body_bt;
      }
      ++stats.motion_samples;
      std::size_t kept = 0;
      for (std::size_t i = 0; i < active.size(); ++i) {
        Active x = active[i];
        const bool due = at_end || x.s + (x.d - x.m + x.tol) / x.D <= s_next + 1e-12;
        if (due) {
          const std::uint32_t b = x.object < 0 ? pairs[x.index].b : 0;
          const double d = exact_with(*bt, x.a, x.object, b);
          if (d < x.m) {
            if (x.object < 0) return self_verdict(x.a, b, d, x.m, s_next);
            return world_verdict(x.a, objects[static_cast<std::size_t>(x.object)], d, s_next);
          }
          x.s = s_next;
          x.d = d;
        }
        const double rest = x.d - x.D * (1.0 - x.s);
        if (x.s >= 1.0 || rest >= x.m) {
          const double out = x.s >= 1.0 ? x.d : rest;
          if (x.object < 0) {
            self_out[x.index] = out;
          } else {
            world_out[static_cast<std::size_t>(x.object)][x.index] = out;
          }
          continue;
        }
        active[kept++] = x;
      }
      active.resize(kept);
    }
    return Verdict::make_ok();
  }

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

CollisionGuard::CollisionGuard(const robot::RobotModel& model, AllowedCollisions allowed, GuardOptions options)
    : impl_(std::make_unique<Impl>()) {
  if (!(options.margin >= 0) || !(options.world_margin >= 0)) throw GuardError("guard margins must be >= 0");
  impl_->model = &model;
  impl_->allowed = std::move(allowed);
  impl_->options = options;
  impl_->build();
}
CollisionGuard::~CollisionGuard() = default;
CollisionGuard::CollisionGuard(CollisionGuard&&) noexcept = default;
CollisionGuard& CollisionGuard::operator=(CollisionGuard&&) noexcept = default;

const robot::RobotModel& CollisionGuard::model() const { return *impl_->model; }
const GuardOptions& CollisionGuard::options() const { return impl_->options; }
const AllowedCollisions& CollisionGuard::allowed() const { return impl_->allowed; }

void CollisionGuard::add_object(const WorldObject& def) {
  if (impl_->find_object(def.name)) throw GuardError("a world object named '" + def.name + "' already exists");
  if (def.name.empty()) throw GuardError("a world object needs a name");
  if (!def.pose.matrix().allFinite()) throw GuardError("world object '" + def.name + "': its pose is not finite");
  Impl::Object o;
  o.def = def;
  const std::string what = "world object '" + def.name + "'";
  if (const auto* box = std::get_if<robot::Box>(&def.shape)) {
    o.shape = make_box(box->size, what);
  } else if (const auto* cyl = std::get_if<robot::Cylinder>(&def.shape)) {
    o.shape = make_cylinder(cyl->radius, cyl->length, what);
  } else if (const auto* sph = std::get_if<robot::Sphere>(&def.shape)) {
    o.shape = make_sphere(sph->radius, what);
  } else {
    const auto& mesh = std::get<ConvexMesh>(def.shape);
    try {
      o.shape = make_hull(std::make_shared<const ConvexHull>(compute_convex_hull(mesh.points, what)));
    } catch (const GuardError&) {
      throw;
    } catch (const Error& e) {
      throw GuardError(e.what());
    }
  }
  o.margin = def.margin >= 0 ? def.margin : impl_->options.world_margin;
  o.bt = to_bt(def.pose);
  o.lb.assign(impl_->infos.size(), -kInf);  // unknown: measured on the next submit
  impl_->refresh_object_skips(o);
  impl_->objects.push_back(std::move(o));
}

void CollisionGuard::set_object_pose(std::string_view name, const Eigen::Isometry3d& pose) {
  if (!pose.matrix().allFinite()) throw GuardError("world object '" + std::string(name) + "': its pose is not finite");
  Impl::Object& o = impl_->object(name);
  const double e = rigid_displacement(o.def.pose, pose, o.shape.centre, o.shape.radius);
  for (double& lb : o.lb) lb -= e;
  o.def.pose = pose;
  o.bt = to_bt(pose);
}

void CollisionGuard::set_object_margin(std::string_view name, double margin) {
  if (!(margin >= 0)) throw GuardError("world object '" + std::string(name) + "': margin must be >= 0");
  impl_->object(name).margin = margin;
}

void CollisionGuard::remove_object(std::string_view name) {
  impl_->object(name);  // throws for an unknown name
  std::erase_if(impl_->objects, [&](const Impl::Object& o) { return o.def.name == name; });
}

bool CollisionGuard::has_object(std::string_view name) const { return impl_->find_object(name) != nullptr; }

std::vector<std::string> CollisionGuard::object_names() const {
  std::vector<std::string> names;
  for (const auto& o : impl_->objects) names.push_back(o.def.name);
  return names;
}

void CollisionGuard::allow_contact(std::string_view link, std::string_view object) {
  (void)impl_->model->link_index(link);  // throws naming the nearest link
  impl_->allowed_contacts.emplace(std::string(link), std::string(object));
  if (Impl::Object* o = impl_->find_object(object)) impl_->refresh_object_skips(*o);
}

void CollisionGuard::disallow_contact(std::string_view link, std::string_view object) {
  impl_->allowed_contacts.erase({std::string(link), std::string(object)});
  if (Impl::Object* o = impl_->find_object(object)) {
    impl_->refresh_object_skips(*o);
    std::fill(o->lb.begin(), o->lb.end(), -kInf);
  }
}

Verdict CollisionGuard::check_pose(const Eigen::Ref<const Eigen::VectorXd>& q) {
  return impl_->check_pose(q, impl_->options.margin);
}

Verdict CollisionGuard::check_pose(const Eigen::Ref<const Eigen::VectorXd>& q, double self_margin) {
  return impl_->check_pose(q, self_margin);
}

Verdict CollisionGuard::check_motion(const Eigen::Ref<const Eigen::VectorXd>& q0_in,
                                     const Eigen::Ref<const Eigen::VectorXd>& q1_in) {
  Impl& I = *impl_;
  I.check_size(q0_in);
  I.check_size(q1_in);
  for (const auto* q : {&q0_in, &q1_in}) {
    if (auto v = I.nan_check(*q)) return *v;
    Eigen::VectorXd tmp = *q;
    bool clamped = false;
    if (auto v = I.limit_check(tmp, false, clamped)) return *v;
  }
  const Eigen::VectorXd q0 = q0_in, q1 = q1_in;
  I.place(q0);
  const std::vector<Eigen::Isometry3d> links0 = I.link_poses;
  const std::vector<Eigen::Isometry3d> poses0 = I.body_poses;
  const std::vector<btTransform> bt0 = I.body_bt;
  const std::vector<Eigen::Vector3d> centres0 = I.body_centres;
  const std::vector<double> self_lb(I.pairs.size(), -kInf);
  std::vector<std::vector<double>> world_lb;
  world_lb.assign(I.objects.size(), std::vector<double>(I.infos.size(), -kInf));
  std::vector<double> self_out;
  std::vector<std::vector<double>> world_out;
  return I.motion(q0, q1, links0, poses0, bt0, centres0, self_lb, world_lb, self_out, world_out, I.options.margin,
                  true);
}

CollisionGuard::Closest CollisionGuard::closest_pair(const Eigen::Ref<const Eigen::VectorXd>& q) {
  Impl& I = *impl_;
  I.check_size(q);
  if (!q.allFinite()) throw GuardError("closest_pair: the configuration is not finite");
  I.place(q);
  Closest best{kInf, "", ""};
  for (const auto& p : I.pairs) {
    const double d = I.exact(p.a, p.b);
    if (d < best.distance) best = {d, I.infos[p.a].name, I.infos[p.b].name};
  }
  for (auto& o : I.objects) {
    for (std::size_t a = 0; a < I.infos.size(); ++a) {
      if (o.skip[a]) continue;
      const double d = I.exact_object(a, o);
      if (d < best.distance) best = {d, I.infos[a].name, o.def.name};
    }
  }
  return best;
}

std::vector<Contact> CollisionGuard::contacts(const Eigen::Ref<const Eigen::VectorXd>& q, double self_margin,
                                              bool include_allowed) {
  Impl& I = *impl_;
  I.check_size(q);
  if (!q.allFinite()) throw GuardError("contacts: the configuration is not finite");
  I.place(q);
  std::vector<Contact> out;
  auto test = [&](std::size_t a, std::size_t b) {
    if (I.sphere_gap(a, b) >= self_margin) return;
    const double d = I.exact(a, b);
    if (d < self_margin) out.push_back({a, b, d});
  };
  if (include_allowed) {
    for (std::size_t a = 0; a < I.infos.size(); ++a) {
      for (std::size_t b = a + 1; b < I.infos.size(); ++b) {
        if (I.infos[a].link != I.infos[b].link) test(a, b);
      }
    }
  } else {
    for (const auto& p : I.pairs) test(p.a, p.b);
  }
  return out;
}

Verdict CollisionGuard::start(const Eigen::Ref<const Eigen::VectorXd>& q) {
  Impl& I = *impl_;
  Verdict v = I.check_pose(q, I.options.margin);
  if (!v.ok()) return v;
  I.started = true;
  I.safe_q = q;
  I.safe_poses = I.body_poses;
  I.safe_links = I.link_poses;
  I.safe_bt = I.body_bt;
  I.safe_centres = I.body_centres;
  I.pair_lb.assign(I.pairs.size(), -kInf);  // measured on demand
  for (auto& o : I.objects) std::fill(o.lb.begin(), o.lb.end(), -kInf);
  return v;
}

bool CollisionGuard::started() const { return impl_->started; }

GuardDecision CollisionGuard::submit(const Eigen::Ref<const Eigen::VectorXd>& target, double dt) {
  Impl& I = *impl_;
  if (!I.started) throw GuardError("CollisionGuard::submit before an accepted start(q)");
  I.check_size(target);
  ++I.sequence;
  auto reject = [&](Verdict v) {
    return GuardDecision{std::move(v), GuardedCommand(I.safe_q, I.safe_q, 0.0, I.sequence, true), false};
  };
  if (auto v = I.nan_check(target)) return reject(*v);
  if (!std::isfinite(dt) || !(dt > 0)) {
    Verdict v = Verdict::make_nan("dt");
    v.value = dt;
    return reject(v);
  }
  const bool clamp = I.options.limits == LimitPolicy::Clamp;
  Eigen::VectorXd q = target;
  bool clamped = false;
  if (auto v = I.limit_check(q, clamp, clamped)) return reject(*v);
  if (I.options.check_velocity) {
    const auto& vel = I.model->velocity_limits();
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      if (!(vel[i] > 0) || !std::isfinite(vel[i])) continue;
      const double step = q[i] - I.safe_q[i];
      const double max_step = vel[i] * dt;
      if (std::abs(step) > max_step * (1 + 1e-9) + 1e-12) {
        if (clamp) {
          q[i] = I.safe_q[i] + std::copysign(max_step, step);
          clamped = true;
        } else {
          const auto& name = I.model->joints()[I.model->dof_joints()[static_cast<std::size_t>(i)]].name;
          return reject(Verdict::make_velocity(name, std::abs(step) / dt, vel[i]));
        }
      }
    }
    if (clamped) {
      bool again = false;
      if (auto v = I.limit_check(q, false, again)) return reject(*v);  // mimic limits
    }
  }
  std::vector<std::vector<double>>& world_lb = I.scratch_world_lb;
  world_lb.resize(I.objects.size());
  for (std::size_t k = 0; k < I.objects.size(); ++k) world_lb[k] = I.objects[k].lb;
  std::vector<double>& self_out = I.scratch_self_out;
  std::vector<std::vector<double>>& world_out = I.scratch_world_out;
  Verdict v = I.motion(I.safe_q, q, I.safe_links, I.safe_poses, I.safe_bt, I.safe_centres, I.pair_lb, world_lb,
                       self_out, world_out, I.options.margin, I.options.check_motion);
  if (!v.ok()) return reject(std::move(v));
  // Approved: the new target becomes the safe pose, with its bounds.
  Eigen::VectorXd previous = I.safe_q;
  I.safe_q = q;
  // The poses at q are in the *1 buffers: swap them in (the old ones become scratch,
  // which the next motion() overwrites entirely).
  I.safe_poses.swap(I.poses1);
  I.safe_links.swap(I.links1);
  I.safe_bt.swap(I.bt1);
  I.safe_centres.swap(I.centres1);
  I.pair_lb.swap(self_out);
  for (std::size_t k = 0; k < I.objects.size(); ++k) I.objects[k].lb.swap(world_out[k]);
  return GuardDecision{Verdict::make_ok(), GuardedCommand(q, std::move(previous), dt, I.sequence, false), clamped};
}

GuardedCommand CollisionGuard::hold() const {
  if (!impl_->started) throw GuardError("CollisionGuard::hold before an accepted start(q)");
  return GuardedCommand(impl_->safe_q, impl_->safe_q, 0.0, impl_->sequence, true);
}

const Eigen::VectorXd& CollisionGuard::last_safe() const { return impl_->safe_q; }
const std::vector<BodyInfo>& CollisionGuard::bodies() const { return impl_->infos; }
const ConvexHull* CollisionGuard::hull(std::size_t body) const { return impl_->shapes.at(body).hull.get(); }

std::vector<std::pair<std::size_t, std::size_t>> CollisionGuard::checked_self_pairs() const {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (const auto& p : impl_->pairs) out.emplace_back(p.a, p.b);
  return out;
}

const GuardStats& CollisionGuard::stats() const { return impl_->stats; }
void CollisionGuard::reset_stats() { impl_->stats = {}; }

}  // namespace selfsim::guard
