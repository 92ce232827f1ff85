// CollisionGuard: see the header for what is checked and the bounds the motion check and
// the stream optimisation rely on. The guard's state is CollisionGuard::Impl
// (collision_guard_internal.hpp); its motion check is in motion_check.cpp.
#include "selfsim/guard/collision_guard.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "collision_guard_internal.hpp"
#include "motion_check.hpp"

namespace selfsim::guard {

CollisionGuard::CollisionGuard(const robot::RobotModel& model, AllowedCollisions allowed, GuardOptions options)
    : impl_(std::make_unique<Impl>()) {
  if (!(options.margin >= 0) || !(options.world_margin >= 0)) throw GuardError("guard margins must be >= 0");
  if (!(options.velocity_peak_factor >= 1.0) || !std::isfinite(options.velocity_peak_factor)) {
    throw GuardError(
        "the velocity peak factor must be a finite number >= 1 (the actuator's time law never peaks "
        "below its mean speed), not " +
        std::to_string(options.velocity_peak_factor));
  }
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
  o.direction.assign(impl_->infos.size(), btVector3(0, 0, 0));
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
  const MotionQuery query{.start_configuration = q0,
                          .target_configuration = q1,
                          .start_link_poses = links0,
                          .start_body_poses = poses0,
                          .start_body_transforms = bt0,
                          .start_body_centres = centres0,
                          .start_self_pair_bounds = self_lb,
                          .start_world_pair_bounds = world_lb,
                          .self_margin = I.options.margin,
                          .sweep = true};
  return I.check_motion(query, self_out, world_out);
}

CollisionGuard::Closest CollisionGuard::closest_pair(const Eigen::Ref<const Eigen::VectorXd>& q) {
  Impl& I = *impl_;
  I.check_size(q);
  if (!q.allFinite()) throw GuardError("closest_pair: the configuration is not finite");
  I.place(q);
  Closest best{kInf, "", ""};
  constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  for (const auto& p : I.pairs) {
    const std::optional<double> d = I.exact(p.a, p.b);
    if (!d) return {kUnknown, I.infos[p.a].name, I.infos[p.b].name};
    if (*d < best.distance) best = {*d, I.infos[p.a].name, I.infos[p.b].name};
  }
  for (auto& o : I.objects) {
    for (std::size_t a = 0; a < I.infos.size(); ++a) {
      if (o.skip[a]) continue;
      const std::optional<double> d = I.exact_object(a, o);
      if (!d) return {kUnknown, I.infos[a].name, o.def.name};
      if (*d < best.distance) best = {*d, I.infos[a].name, o.def.name};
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
    // A failed query counts as a contact (its distance unknown: NaN).
    const double d = I.exact(a, b).value_or(std::numeric_limits<double>::quiet_NaN());
    if (!(d >= self_margin)) out.push_back({a, b, d});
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
    return GuardDecision{
        std::move(v), GuardedCommand(I.safe_q, I.safe_q, 0.0, I.sequence, true, I.options.velocity_peak_factor), false};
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
    // The actuator plays the step over dt with a time law that peaks at
    // velocity_peak_factor times the step's mean speed: the peak must keep the limit.
    const auto& vel = I.model->velocity_limits();
    const double peak = I.options.velocity_peak_factor;
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      if (!(vel[i] > 0) || !std::isfinite(vel[i])) continue;
      const double step = q[i] - I.safe_q[i];
      const double max_step = vel[i] * dt / peak;
      if (std::abs(step) > max_step * (1 + 1e-9) + 1e-12) {
        if (clamp) {
          q[i] = I.safe_q[i] + std::copysign(max_step, step);
          clamped = true;
        } else {
          const auto& name = I.model->joints()[I.model->dof_joints()[static_cast<std::size_t>(i)]].name;
          return reject(Verdict::make_velocity(name, peak * std::abs(step) / dt, vel[i]));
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
  const MotionQuery query{.start_configuration = I.safe_q,
                          .target_configuration = q,
                          .start_link_poses = I.safe_links,
                          .start_body_poses = I.safe_poses,
                          .start_body_transforms = I.safe_bt,
                          .start_body_centres = I.safe_centres,
                          .start_self_pair_bounds = I.pair_lb,
                          .start_world_pair_bounds = world_lb,
                          .self_margin = I.options.margin,
                          .sweep = I.options.check_motion};
  Verdict v = I.check_motion(query, self_out, world_out);
  if (!v.ok()) return reject(std::move(v));
  // Approved: the new target becomes the safe pose, with its bounds.
  Eigen::VectorXd previous = I.safe_q;
  I.safe_q = q;
  // The poses at q are in the *1 buffers: swap them in (the old ones become scratch,
  // which the next check_motion() overwrites entirely).
  I.safe_poses.swap(I.poses1);
  I.safe_links.swap(I.links1);
  I.safe_bt.swap(I.bt1);
  I.safe_centres.swap(I.centres1);
  I.pair_lb.swap(self_out);
  for (std::size_t k = 0; k < I.objects.size(); ++k) I.objects[k].lb.swap(world_out[k]);
  return GuardDecision{Verdict::make_ok(),
                       GuardedCommand(q, std::move(previous), dt, I.sequence, false, I.options.velocity_peak_factor),
                       clamped};
}

GuardedCommand CollisionGuard::hold() const {
  if (!impl_->started) throw GuardError("CollisionGuard::hold before an accepted start(q)");
  return GuardedCommand(impl_->safe_q, impl_->safe_q, 0.0, impl_->sequence, true, impl_->options.velocity_peak_factor);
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
