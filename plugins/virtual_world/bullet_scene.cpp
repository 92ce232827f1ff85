#include "bullet_scene.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <BulletCollision/CollisionDispatch/btCollisionWorld.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpa2.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "selfsim/guard/convex_hull.hpp"
#include "selfsim/world/virtual_world.hpp"

namespace selfsim::world {
namespace {

// Broadphase groups: only press columns and door panels pair, and only with intruders.
constexpr int kPassiveGroup = 1 << 8;
constexpr int kColumnGroup = 1 << 9;
constexpr int kIntruderGroup = 1 << 10;
constexpr int kDoorGroup = 1 << 11;

constexpr int kBisectionSteps = 16;      // a button's height / 2^16: under a micrometre
constexpr int kDoorBisectionSteps = 24;  // a slide of up to the intruder's size / 2^24: well under a micrometre

btTransform to_bt(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d& R = T.linear();
  const Eigen::Vector3d& t = T.translation();
  return btTransform(btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                     btVector3(t.x(), t.y(), t.z()));
}

btTransform translation(const Eigen::Vector3d& t) {
  btTransform T;
  T.setIdentity();
  T.setOrigin(btVector3(t.x(), t.y(), t.z()));
  return T;
}

std::string millimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f mm", metres * 1000.0);
  return text;
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

enum class Kind { Table, Housing, Cap, Column, Door, DoorSweep, RobotBody, HumanPart };

struct Object {
  Kind kind = Kind::Table;
  std::size_t index = 0;  // the button, part or robot body it belongs to
  std::string label;      // "the table", "button 'blue'", "human part 'hand'", "link 'right_hand'"
  SourceLocation where;
  std::unique_ptr<btConvexShape> shape;
  double core_margin = 0.0;  // a sphere is a point with its radius as margin; the rest have none
  std::unique_ptr<btCollisionObject> object;
  // Robot bodies: the link and the geometry's frame in it.
  std::size_t link = 0;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();

  // "button 'a' (file:3:5)", and "file:3:5: button 'a'" to start a sentence with.
  [[nodiscard]] std::string named() const { return where.file.empty() ? label : label + " (" + where.str() + ")"; }
  [[nodiscard]] std::string located() const { return where.file.empty() ? label : where.str() + ": " + label; }
};

std::unique_ptr<btConvexShape> box_shape(const Eigen::Vector3d& size) {
  auto box = std::make_unique<btBoxShape>(btVector3(size.x() / 2, size.y() / 2, size.z() / 2));
  box->setMargin(0.0);  // explicit: no inflation (Bullet's default is 4 cm)
  return box;
}

std::unique_ptr<btConvexShape> cylinder_shape(double radius, double length) {
  auto cyl = std::make_unique<btCylinderShapeZ>(btVector3(radius, radius, length / 2));
  cyl->setMargin(0.0);
  return cyl;
}

std::unique_ptr<btConvexShape> hull_shape(const std::vector<Eigen::Vector3d>& points) {
  auto hull = std::make_unique<btConvexHullShape>();
  for (const auto& p : points) hull->addPoint(btVector3(p.x(), p.y(), p.z()), false);
  hull->setMargin(0.0);
  hull->recalcLocalAabb();  // after the margin change: the cached box was made with the default margin
  return hull;
}

// Exact overlap of two convex shapes (touching is not overlapping).
bool overlaps(const Object& a, const btTransform& ta, const Object& b, const btTransform& tb) {
  btGjkEpaSolver2::sResults r;
  const btVector3 guess = tb.getOrigin() - ta.getOrigin();
  if (btGjkEpaSolver2::Distance(a.shape.get(), ta, b.shape.get(), tb, guess, r)) {
    return r.distance < a.core_margin + b.core_margin;
  }
  return r.status == btGjkEpaSolver2::sResults::Penetrating;
}

// Signed distance of two objects at their poses (negative: penetration depth), as the
// collision guard measures it.
double signed_distance(const Object& a, const Object& b) {
  const btTransform& ta = a.object->getWorldTransform();
  const btTransform& tb = b.object->getWorldTransform();
  btGjkEpaSolver2::sResults r;
  const btVector3 guess = tb.getOrigin() - ta.getOrigin();
  if (btGjkEpaSolver2::Distance(a.shape.get(), ta, b.shape.get(), tb, guess, r)) {
    return r.distance - a.core_margin - b.core_margin;
  }
  btGjkEpaSolver2::sResults p;
  if (btGjkEpaSolver2::Penetration(a.shape.get(), ta, b.shape.get(), tb, guess, p, true)) return -std::abs(p.distance);
  return 0.0;
}

}  // namespace

struct BulletScene::Impl {
  // Declared first, destroyed last: the world below refers to them until it goes.
  std::vector<std::unique_ptr<Object>> objects;
  std::unique_ptr<btDefaultCollisionConfiguration> configuration;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btCollisionWorld> world;

  std::vector<ButtonSpec> buttons;
  std::vector<DoorSpec> doors;
  TableSpec table;
  std::size_t table_object = 0;
  std::vector<std::size_t> housing, cap, column;  // per button
  std::vector<std::size_t> panel, sweep;          // per door
  std::vector<std::size_t> bodies;                // per robot body
  std::vector<std::size_t> parts;                 // per human part
  std::vector<Intruder> intruders;
  std::map<const robot::TriangleMesh*, std::vector<Eigen::Vector3d>> hulls;

  ~Impl() {
    if (world) {
      for (auto& o : objects) world->removeCollisionObject(o->object.get());
    }
  }

  std::size_t add(Kind kind, std::size_t index, std::string label, SourceLocation where,
                  std::unique_ptr<btConvexShape> shape, const btTransform& pose, int group, int mask) {
    auto o = std::make_unique<Object>();
    o->kind = kind;
    o->index = index;
    o->label = std::move(label);
    o->where = std::move(where);
    o->core_margin = shape->getShapeType() == SPHERE_SHAPE_PROXYTYPE ? shape->getMargin() : 0.0;
    o->shape = std::move(shape);
    o->object = std::make_unique<btCollisionObject>();
    o->object->setCollisionShape(o->shape.get());
    o->object->setWorldTransform(pose);
    o->object->setUserIndex(static_cast<int>(objects.size()));
    world->addCollisionObject(o->object.get(), group, mask);
    objects.push_back(std::move(o));
    return objects.size() - 1;
  }

  std::unique_ptr<btConvexShape> part_shape(const PartShape& shape) {
    if (const auto* box = std::get_if<robot::Box>(&shape)) return box_shape(box->size);
    if (const auto* cyl = std::get_if<robot::Cylinder>(&shape)) return cylinder_shape(cyl->radius, cyl->length);
    return std::make_unique<btSphereShape>(std::get<robot::Sphere>(shape).radius);
  }

  std::unique_ptr<btConvexShape> link_shape(const robot::Link& link, const robot::Geometry& geometry) {
    if (const auto* box = std::get_if<robot::Box>(&geometry.shape)) return box_shape(box->size);
    if (const auto* cyl = std::get_if<robot::Cylinder>(&geometry.shape))
      return cylinder_shape(cyl->radius, cyl->length);
    if (const auto* sphere = std::get_if<robot::Sphere>(&geometry.shape)) {
      return std::make_unique<btSphereShape>(sphere->radius);
    }
    const robot::MeshShape& mesh = std::get<robot::MeshShape>(geometry.shape);
    auto& points = hulls[mesh.mesh.get()];
    if (points.empty()) {
      // The hull's vertices only: the same solid as all the mesh's, with fewer support points.
      try {
        points = guard::compute_convex_hull(mesh.mesh->vertices, "link '" + link.name + "' mesh " + mesh.uri).vertices;
      } catch (const Error& e) {
        throw WorldError(e.what());
      }
    }
    return hull_shape(points);
  }

  btTransform cap_pose(std::size_t b, double depth) const {
    const ButtonSpec& s = buttons[b];
    return translation(s.base + Eigen::Vector3d(0, 0, s.height - s.cap_height / 2 - depth));
  }

  // How far intruder object `o` reaches down into button b's press column (see the header).
  double reach(std::size_t b, const Object& o) const {
    const Object& col = *objects[column[b]];
    const btTransform& rest = col.object->getWorldTransform();
    const btTransform& at = o.object->getWorldTransform();
    auto lowered = [&](double t) {
      btTransform T = rest;
      T.getOrigin().setZ(rest.getOrigin().z() - t);
      return T;
    };
    if (!overlaps(col, rest, o, at)) return 0.0;
    const double height = buttons[b].height;
    if (overlaps(col, lowered(height), o, at)) return height;
    double lo = 0.0, hi = height;  // overlapping at lo, not at hi
    for (int i = 0; i < kBisectionSteps; ++i) {
      const double mid = (lo + hi) / 2;
      if (overlaps(col, lowered(mid), o, at))
        lo = mid;
      else
        hi = mid;
    }
    return (lo + hi) / 2;
  }

  // How far door d's panel would have to slide forward (along its direction) and back for
  // intruder object `o` to no longer overlap it; both 0 when it does not overlap it now.
  void escape(std::size_t d, const Object& o, double& forward, double& back) const {
    forward = back = 0.0;
    const Object& door = *objects[panel[d]];
    const btTransform& now = door.object->getWorldTransform();
    const btTransform& at = o.object->getWorldTransform();
    if (!overlaps(door, now, o, at)) return;
    const Eigen::Vector3d dir = doors[d].direction;
    // Slid past the intruder's bounding box (along the direction), the panel is clear of it.
    btVector3 lo, hi;
    o.shape->getAabb(at, lo, hi);
    double reach_min = 0.0, reach_max = 0.0;  // the intruder's box along the direction
    for (int k = 0; k < 3; ++k) {
      reach_min += dir[k] * (dir[k] >= 0.0 ? lo[k] : hi[k]);
      reach_max += dir[k] * (dir[k] >= 0.0 ? hi[k] : lo[k]);
    }
    const btVector3& c = now.getOrigin();
    const double centre = dir.x() * c.x() + dir.y() * c.y() + dir.z() * c.z();
    const double half = doors[d].size.dot(dir.cwiseAbs()) / 2;
    constexpr double kClear = 1e-6;  // past touching
    forward = clear_slide(door, now, o, at, dir, reach_max - (centre - half) + kClear);
    back = clear_slide(door, now, o, at, -dir, (centre + half) - reach_min + kClear);
  }

  // The least slide t along `way` (in [0, bound]) at which the panel no longer overlaps `o`
  // (it overlaps at 0, and at `bound` it is past o's bounding box).
  static double clear_slide(const Object& door, const btTransform& now, const Object& o, const btTransform& at,
                            const Eigen::Vector3d& way, double bound) {
    auto slid = [&](double t) {
      btTransform T = now;
      T.setOrigin(now.getOrigin() + btVector3(way.x(), way.y(), way.z()) * t);
      return T;
    };
    if (!(bound > 0.0) || overlaps(door, slid(bound), o, at)) return std::max(bound, 0.0);
    double lo = 0.0, hi = bound;  // overlapping at lo, not at hi
    for (int i = 0; i < kDoorBisectionSteps; ++i) {
      const double mid = (lo + hi) / 2;
      if (overlaps(door, slid(mid), o, at))
        lo = mid;
      else
        hi = mid;
    }
    return (lo + hi) / 2;
  }
};

BulletScene::BulletScene(const WorldFile& file, const robot::RobotModel* model) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.configuration = std::make_unique<btDefaultCollisionConfiguration>();
  I.dispatcher = std::make_unique<btCollisionDispatcher>(I.configuration.get());
  I.broadphase = std::make_unique<btDbvtBroadphase>();
  I.world = std::make_unique<btCollisionWorld>(I.dispatcher.get(), I.broadphase.get(), I.configuration.get());
  I.buttons = file.buttons;
  I.doors = file.doors;
  I.table = file.table;

  I.table_object = I.add(Kind::Table, 0, "the table", file.table.where, box_shape(file.table.size),
                         translation(file.table.center), kPassiveGroup, 0);
  for (std::size_t b = 0; b < file.buttons.size(); ++b) {
    const ButtonSpec& s = file.buttons[b];
    const std::string label = "button '" + s.id + "'";
    const double housing_height = s.height - s.cap_height;
    I.housing.push_back(I.add(Kind::Housing, b, label, s.where, cylinder_shape(s.radius, housing_height),
                              translation(s.base + Eigen::Vector3d(0, 0, housing_height / 2)), kPassiveGroup, 0));
    I.cap.push_back(I.add(Kind::Cap, b, label, s.where, cylinder_shape(s.radius, s.cap_height), I.cap_pose(b, 0.0),
                          kPassiveGroup, 0));
    I.column.push_back(I.add(Kind::Column, b, label, s.where, cylinder_shape(s.radius, s.height),
                             translation(s.base + Eigen::Vector3d(0, 0, s.height / 2)), kColumnGroup, kIntruderGroup));
  }
  for (std::size_t d = 0; d < file.doors.size(); ++d) {
    const DoorSpec& s = file.doors[d];
    const std::string label = "door '" + s.id + "'";
    I.panel.push_back(I.add(Kind::Door, d, label, s.where, box_shape(s.size), translation(s.center(s.offset)),
                            kDoorGroup, kIntruderGroup));
    I.sweep.push_back(I.add(Kind::DoorSweep, d, label + " over its travel", s.where, box_shape(s.swept_size()),
                            translation(s.swept_center()), kPassiveGroup, 0));
  }
  if (model) {
    for (std::size_t l = 0; l < model->links().size(); ++l) {
      const robot::Link& link = model->links()[l];
      for (const auto& geometry : link.collisions) {
        const std::size_t i = I.bodies.size();
        const std::size_t o =
            I.add(Kind::RobotBody, i, "link '" + link.name + "' of the robot", {}, I.link_shape(link, geometry),
                  to_bt(geometry.origin), kIntruderGroup, kColumnGroup | kDoorGroup);
        I.objects[o]->link = l;
        I.objects[o]->origin = geometry.origin;
        I.bodies.push_back(o);
        I.intruders.push_back({link.name, true});
      }
    }
  }
  for (std::size_t k = 0; k < file.human.size(); ++k) {
    const HumanPartSpec& p = file.human[k];
    I.parts.push_back(I.add(Kind::HumanPart, k, "human part '" + p.name + "'", p.where, I.part_shape(p.shape),
                            to_bt(p.pose), kIntruderGroup, kColumnGroup | kDoorGroup));
    I.intruders.push_back({p.name, false});
  }
}

BulletScene::~BulletScene() = default;

const std::vector<BulletScene::Intruder>& BulletScene::intruders() const { return impl_->intruders; }
std::size_t BulletScene::robot_body_count() const { return impl_->bodies.size(); }

void BulletScene::place_robot(const std::vector<Eigen::Isometry3d>& link_poses) {
  Impl& I = *impl_;
  for (std::size_t o : I.bodies) {
    Object& body = *I.objects[o];
    body.object->setWorldTransform(to_bt(link_poses[body.link] * body.origin));
    I.world->updateSingleAabb(body.object.get());
  }
}

void BulletScene::place_human_part(std::size_t part, const Eigen::Isometry3d& pose) {
  Impl& I = *impl_;
  Object& o = *I.objects[I.parts.at(part)];
  o.object->setWorldTransform(to_bt(pose));
  I.world->updateSingleAabb(o.object.get());
}

void BulletScene::set_cap_depth(std::size_t button, double depth) {
  Impl& I = *impl_;
  Object& o = *I.objects[I.cap.at(button)];
  o.object->setWorldTransform(I.cap_pose(button, depth));
  I.world->updateSingleAabb(o.object.get());
}

void BulletScene::set_door_offset(std::size_t door, double offset) {
  Impl& I = *impl_;
  Object& o = *I.objects[I.panel.at(door)];
  o.object->setWorldTransform(translation(I.doors[door].center(offset)));
  I.world->updateSingleAabb(o.object.get());
}

std::vector<std::string> BulletScene::world_overlaps(double tolerance) const {
  const Impl& I = *impl_;
  std::vector<std::string> out;
  const Object& table = *I.objects[I.table_object];
  const Eigen::Vector3d lo = I.table.center - I.table.size / 2;
  const Eigen::Vector3d hi = I.table.center + I.table.size / 2;
  for (std::size_t b = 0; b < I.buttons.size(); ++b) {
    const ButtonSpec& s = I.buttons[b];
    const Object& col = *I.objects[I.column[b]];
    const double d = signed_distance(col, table);
    if (d < -tolerance) {
      out.push_back(col.located() + " sinks " + millimetres(-d) + " into " + table.named() +
                    "; a button stands on the table top (z = " + number(I.table.top()) + ")");
      continue;
    }
    if (s.base.z() > I.table.top() + tolerance) {
      out.push_back(col.located() + " floats " + millimetres(s.base.z() - I.table.top()) + " above " + table.named() +
                    "; a button stands on the table top (z = " + number(I.table.top()) + ")");
      continue;
    }
    const double overhang = std::max({lo.x() - (s.base.x() - s.radius), (s.base.x() + s.radius) - hi.x(),
                                      lo.y() - (s.base.y() - s.radius), (s.base.y() + s.radius) - hi.y()});
    if (overhang > tolerance) {
      out.push_back(col.located() + " is off " + table.named() + ": it reaches " + millimetres(overhang) +
                    " past the table's edge");
    }
  }
  for (std::size_t a = 0; a < I.buttons.size(); ++a) {
    for (std::size_t b = a + 1; b < I.buttons.size(); ++b) {
      const Object& ca = *I.objects[I.column[a]];
      const Object& cb = *I.objects[I.column[b]];
      const double d = signed_distance(ca, cb);
      if (d < -tolerance) out.push_back(ca.located() + " and " + cb.named() + " overlap by " + millimetres(-d));
    }
  }
  // A door over its whole travel: the box its panel sweeps from closed to open.
  for (std::size_t d = 0; d < I.doors.size(); ++d) {
    const DoorSpec& s = I.doors[d];
    const Object& swept = *I.objects[I.sweep[d]];
    const double dt = signed_distance(swept, table);
    if (dt < -tolerance) {
      out.push_back(swept.located() + " sinks " + millimetres(-dt) + " into " + table.named() +
                    "; a door stands on the table top (z = " + number(I.table.top()) + ")");
    } else if (s.base.z() > I.table.top() + tolerance) {
      out.push_back(swept.located() + " floats " + millimetres(s.base.z() - I.table.top()) + " above " + table.named() +
                    "; a door stands on the table top (z = " + number(I.table.top()) + ")");
    } else {
      const Eigen::Vector3d a = s.swept_center() - s.swept_size() / 2;
      const Eigen::Vector3d b = s.swept_center() + s.swept_size() / 2;
      const double overhang = std::max({lo.x() - a.x(), b.x() - hi.x(), lo.y() - a.y(), b.y() - hi.y()});
      if (overhang > tolerance) {
        out.push_back(swept.located() + " is off " + table.named() + ": it reaches " + millimetres(overhang) +
                      " past the table's edge");
      }
    }
    for (std::size_t b = 0; b < I.buttons.size(); ++b) {
      const Object& col = *I.objects[I.column[b]];
      const double db = signed_distance(swept, col);
      if (db < -tolerance) out.push_back(swept.located() + " reaches " + millimetres(-db) + " into " + col.named());
    }
    for (std::size_t e = d + 1; e < I.doors.size(); ++e) {
      const Object& other = *I.objects[I.sweep[e]];
      const double de = signed_distance(swept, other);
      if (de < -tolerance) out.push_back(swept.located() + " and " + other.named() + " overlap by " + millimetres(-de));
    }
  }
  for (std::size_t k = 0; k < I.parts.size(); ++k) {
    const Object& part = *I.objects[I.parts[k]];
    const double d = signed_distance(part, table);
    if (d < -tolerance) out.push_back(part.located() + " reaches " + millimetres(-d) + " into " + table.named());
    for (std::size_t b = 0; b < I.buttons.size(); ++b) {
      const Object& col = *I.objects[I.column[b]];
      const double db = signed_distance(part, col);
      if (db < -tolerance) out.push_back(part.located() + " reaches " + millimetres(-db) + " into " + col.named());
    }
    for (std::size_t s = 0; s < I.doors.size(); ++s) {
      const Object& swept = *I.objects[I.sweep[s]];
      const double ds = signed_distance(part, swept);
      if (ds < -tolerance) out.push_back(part.located() + " reaches " + millimetres(-ds) + " into " + swept.named());
    }
  }
  return out;
}

std::vector<std::string> BulletScene::robot_overlaps(double tolerance) const {
  const Impl& I = *impl_;
  std::vector<const Object*> others = {I.objects[I.table_object].get()};
  for (std::size_t c : I.column) others.push_back(I.objects[c].get());
  for (std::size_t p : I.panel) others.push_back(I.objects[p].get());
  for (std::size_t p : I.parts) others.push_back(I.objects[p].get());
  std::vector<std::string> out;
  for (std::size_t o : I.bodies) {
    const Object& body = *I.objects[o];
    for (const Object* other : others) {
      const double d = signed_distance(body, *other);
      if (d < -tolerance) out.push_back(body.label + " reaches " + millimetres(-d) + " into " + other->named());
    }
  }
  return out;
}

void BulletScene::measure(std::vector<Reach>& reach, std::vector<Push>& push) {
  Impl& I = *impl_;
  reach.assign(I.buttons.size(), Reach{});
  push.assign(I.doors.size(), Push{});
  I.world->computeOverlappingPairs();
  btBroadphasePairArray& pairs = I.broadphase->getOverlappingPairCache()->getOverlappingPairArray();
  for (int i = 0; i < pairs.size(); ++i) {
    const auto* a = static_cast<const btCollisionObject*>(pairs[i].m_pProxy0->m_clientObject);
    const auto* b = static_cast<const btCollisionObject*>(pairs[i].m_pProxy1->m_clientObject);
    const Object* oa = I.objects[static_cast<std::size_t>(a->getUserIndex())].get();
    const Object* ob = I.objects[static_cast<std::size_t>(b->getUserIndex())].get();
    if (oa->kind != Kind::Column && oa->kind != Kind::Door) std::swap(oa, ob);
    if (oa->kind != Kind::Column && oa->kind != Kind::Door) continue;
    if (ob->kind != Kind::RobotBody && ob->kind != Kind::HumanPart) continue;
    // Intruders are numbered robot bodies first, then human parts; ties go to the lower number
    // so that the result does not depend on the order of the broadphase's pairs.
    const std::ptrdiff_t who =
        static_cast<std::ptrdiff_t>(ob->kind == Kind::RobotBody ? ob->index : I.bodies.size() + ob->index);
    if (oa->kind == Kind::Door) {
      double forward = 0.0, back = 0.0;
      I.escape(oa->index, *ob, forward, back);
      if (forward <= 0.0 && back <= 0.0) continue;
      Push& p = push[oa->index];
      // From the side it reaches in from: the shorter way out (a tie: from the back).
      if (forward <= back) {
        if (forward > p.forward || (forward == p.forward && who < p.forward_by)) {
          p.forward = forward;
          p.forward_by = who;
        }
      } else if (back > p.back || (back == p.back && who < p.back_by)) {
        p.back = back;
        p.back_by = who;
      }
      continue;
    }
    const std::size_t button = oa->index;
    const double depth = I.reach(button, *ob);
    if (depth <= 0.0) continue;
    Reach& r = reach[button];
    if (depth > r.depth || (depth == r.depth && who < r.intruder)) r = Reach{depth, who};
  }
}

}  // namespace selfsim::world
