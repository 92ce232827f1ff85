// bench_guard: CollisionGuard against FCL on the same hulls and allowed set, for Leo and
// any URDF given with --urdf. See CMakeLists.txt for the workloads. Each checker sees every
// pose of a workload once per run (Iterations = poses); per-call times give the median
// and 99th percentile; the summary prints the ratio guard / FCL and the agreement of
// verdicts (random and collision-free poses, margin 0: true contact, as FCL checks).
#include <benchmark/benchmark.h>

#include <fcl/fcl.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "selfsim/guard/allowed_collisions.hpp"
#include "selfsim/guard/collision_guard.hpp"
#include "selfsim/robot/robot_model.hpp"

using namespace selfsim;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::size_t kPoses = 10000;
constexpr double kDt = 0.01;  // 100 Hz ticks

// --- FCL baseline ----------------------------------------------------------------------
class FclChecker {
 public:
  FclChecker(const robot::RobotModel& model, guard::CollisionGuard& guard) : model_(&model) {
    const auto& bodies = guard.bodies();
    const auto& links = model.links();
    allowed_.assign(bodies.size() * bodies.size(), 1);
    for (const auto& [a, b] : guard.checked_self_pairs())
      allowed_[a * bodies.size() + b] = allowed_[b * bodies.size() + a] = 0;
    n_ = bodies.size();
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const auto& geom = links[bodies[i].link].collisions[bodies[i].geometry];
      std::shared_ptr<fcl::CollisionGeometryd> g;
      if (const auto* box = std::get_if<robot::Box>(&geom.shape)) {
        g = std::make_shared<fcl::Boxd>(box->size.x(), box->size.y(), box->size.z());
      } else if (const auto* cyl = std::get_if<robot::Cylinder>(&geom.shape)) {
        g = std::make_shared<fcl::Cylinderd>(cyl->radius, cyl->length);
      } else if (const auto* sph = std::get_if<robot::Sphere>(&geom.shape)) {
        g = std::make_shared<fcl::Sphered>(sph->radius);
      } else {
        const guard::ConvexHull* hull = guard.hull(i);  // the guard's own hull
        auto verts = std::make_shared<std::vector<fcl::Vector3d>>(hull->vertices.begin(), hull->vertices.end());
        auto faces = std::make_shared<std::vector<int>>();
        for (const auto& f : hull->faces) {
          faces->push_back(static_cast<int>(f.size()));
          for (auto v : f) faces->push_back(static_cast<int>(v));
        }
        g = std::make_shared<fcl::Convexd>(verts, static_cast<int>(hull->faces.size()), faces);
      }
      g->computeLocalAABB();
      objects_.push_back(std::make_unique<fcl::CollisionObjectd>(g));
      objects_.back()->setUserData(reinterpret_cast<void*>(i));
      link_of_.push_back(bodies[i].link);
      origin_.push_back(bodies[i].origin);
    }
    std::vector<fcl::CollisionObjectd*> raw;
    for (auto& o : objects_) raw.push_back(o.get());
    manager_.registerObjects(raw);
    manager_.setup();
    request_.gjk_solver_type = fcl::GJKSolverType::GST_LIBCCD;
    request_.num_max_contacts = 1;
  }

  // True when some checked pair is in contact.
  bool in_collision(const Eigen::VectorXd& q, bool stop_at_first) {
    model_->forward_kinematics(q, poses_);
    for (std::size_t i = 0; i < objects_.size(); ++i) {
      const Eigen::Isometry3d T = poses_[link_of_[i]] * origin_[i];
      objects_[i]->setTransform(T);
      objects_[i]->computeAABB();
    }
    manager_.update();
    Data data{this, stop_at_first, false};
    manager_.collide(&data, &FclChecker::callback);
    return data.collision;
  }

 private:
  struct Data {
    FclChecker* self;
    bool stop;
    bool collision;
  };
  static bool callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* cdata) {
    auto* d = static_cast<Data*>(cdata);
    const auto a = reinterpret_cast<std::size_t>(o1->getUserData());
    const auto b = reinterpret_cast<std::size_t>(o2->getUserData());
    if (d->self->allowed_[a * d->self->n_ + b]) return false;
    fcl::CollisionResultd result;
    fcl::collide(o1, o2, d->self->request_, result);
    if (result.isCollision()) {
      d->collision = true;
      return d->stop;
    }
    return false;
  }

  const robot::RobotModel* model_;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects_;
  std::vector<std::size_t> link_of_;
  std::vector<Eigen::Isometry3d> origin_;
  std::vector<char> allowed_;
  std::size_t n_ = 0;
  fcl::DynamicAABBTreeCollisionManagerd manager_;
  fcl::CollisionRequestd request_;
  std::vector<Eigen::Isometry3d> poses_;
};

// --- workloads --------------------------------------------------------------------------
struct Robot {
  std::string name;
  std::unique_ptr<robot::RobotModel> model;
  std::unique_ptr<guard::CollisionGuard> guard;         // margin 0: true contact, like FCL
  std::unique_ptr<guard::CollisionGuard> stream_guard;  // the guard's default margin
  std::unique_ptr<FclChecker> fcl;
  std::vector<Eigen::VectorXd> random, free, stream;
  std::size_t random_collisions = 0;
  // Agreement.
  std::size_t agree_random = 0, agree_free = 0;
  double worst_disagreement = 0.0;  // largest |signed distance| of a disagreeing pose (m)
  std::size_t stream_rejected = 0;
};

Eigen::VectorXd random_pose(const robot::RobotModel& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd q(static_cast<Eigen::Index>(m.dof()));
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double lo = std::isfinite(m.lower_limits()[i]) ? m.lower_limits()[i] : -M_PI;
    const double hi = std::isfinite(m.upper_limits()[i]) ? m.upper_limits()[i] : M_PI;
    q[i] = lo + (hi - lo) * u(rng);
  }
  return q;
}

void prepare(Robot& r) {
  std::mt19937_64 rng(2024);
  for (std::size_t i = 0; i < kPoses; ++i) r.random.push_back(random_pose(*r.model, rng));
  // Collision-free poses: both checkers agree there is no contact.
  for (std::size_t tries = 0; r.free.size() < kPoses && tries < 40 * kPoses; ++tries) {
    Eigen::VectorXd q = random_pose(*r.model, rng);
    if (r.guard->check_pose(q).ok() && !r.fcl->in_collision(q, true)) r.free.push_back(std::move(q));
  }
  // The stream: the robot's own movements, toward free goals at 90 % of each joint's
  // velocity limit, one command per tick; segments that would collide (at the guard's
  // margin) are replaced by another goal.
  const auto& vel = r.model->velocity_limits();
  Eigen::VectorXd q = r.model->neutral_configuration();
  std::size_t goal_index = 0;
  while (r.stream.size() < kPoses && !r.free.empty()) {
    const Eigen::VectorXd& goal = r.free[goal_index++ % r.free.size()];
    std::vector<Eigen::VectorXd> segment;
    Eigen::VectorXd p = q;
    bool ok = true;
    for (int t = 0; t < 2000 && (p - goal).cwiseAbs().maxCoeff() > 1e-9; ++t) {
      for (Eigen::Index i = 0; i < p.size(); ++i) {
        const double v = std::isfinite(vel[i]) && vel[i] > 0 ? vel[i] : 1.0;
        p[i] += std::clamp(goal[i] - p[i], -0.9 * v * kDt, 0.9 * v * kDt);
      }
      if (!r.stream_guard->check_pose(p).ok()) {
        ok = false;
        break;
      }
      segment.push_back(p);
    }
    if (!ok) continue;
    for (auto& s : segment) {
      if (r.stream.size() < kPoses) r.stream.push_back(std::move(s));
    }
    q = r.stream.empty() ? q : r.stream.back();
    if (goal_index > 50 * kPoses) break;
  }
  // Agreement (not timed).
  for (const auto& p : r.random) {
    const bool g = !r.guard->check_pose(p).ok();
    const bool f = r.fcl->in_collision(p, true);
    r.random_collisions += f ? 1 : 0;
    if (g == f) {
      ++r.agree_random;
    } else {
      r.worst_disagreement = std::max(r.worst_disagreement, std::abs(r.guard->closest_pair(p).distance));
    }
  }
  for (const auto& p : r.free) {
    const bool g = !r.guard->check_pose(p).ok();
    const bool f = r.fcl->in_collision(p, false);
    if (g == f) ++r.agree_free;
  }
}

struct Timing {
  double median = 0, p99 = 0;
};
std::map<std::string, Timing> timings;

Timing summarise(std::vector<double>& us) {
  std::sort(us.begin(), us.end());
  if (us.empty()) return {};
  return {us[us.size() / 2], us[std::min(us.size() - 1, static_cast<std::size_t>(0.99 * us.size()))]};
}

void record(benchmark::State& state, const std::string& key, std::vector<double>& us) {
  const Timing t = summarise(us);
  timings[key] = t;
  state.counters["median_us"] = t.median;
  state.counters["p99_us"] = t.p99;
}

std::vector<std::unique_ptr<Robot>> robots;

void register_robot(Robot& r) {
  auto add = [&](const std::string& workload, const std::string& checker, auto body, std::size_t n) {
    const std::string key = r.name + "/" + workload + "/" + checker;
    benchmark::RegisterBenchmark(key.c_str(),
                                 [key, body, n](benchmark::State& state) {
                                   std::vector<double> us;
                                   us.reserve(n);
                                   std::size_t i = 0;
                                   for (auto _ : state) {
                                     const auto t0 = Clock::now();
                                     body(i % n);
                                     us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
                                     ++i;
                                   }
                                   record(state, key, us);
                                 })
        ->Iterations(static_cast<benchmark::IterationCount>(n))
        ->Unit(benchmark::kMicrosecond);
  };
  Robot* rp = &r;
  add(
      "random", "guard", [rp](std::size_t i) { benchmark::DoNotOptimize(rp->guard->check_pose(rp->random[i])); },
      r.random.size());
  add(
      "random", "fcl", [rp](std::size_t i) { benchmark::DoNotOptimize(rp->fcl->in_collision(rp->random[i], true)); },
      r.random.size());
  if (!r.free.empty()) {
    add(
        "free", "guard", [rp](std::size_t i) { benchmark::DoNotOptimize(rp->guard->check_pose(rp->free[i])); },
        r.free.size());
    add(
        "free", "fcl", [rp](std::size_t i) { benchmark::DoNotOptimize(rp->fcl->in_collision(rp->free[i], false)); },
        r.free.size());
  }
  if (!r.stream.empty()) {
    add(
        "stream", "guard",
        [rp](std::size_t i) {
          if (i == 0) {
            (void)rp->stream_guard->start(rp->model->neutral_configuration());
            rp->stream_guard->reset_stats();
          }
          const auto d = rp->stream_guard->submit(rp->stream[i], kDt);
          if (!d.approved()) ++rp->stream_rejected;
          benchmark::DoNotOptimize(d);
        },
        r.stream.size());
    add(
        "stream", "fcl", [rp](std::size_t i) { benchmark::DoNotOptimize(rp->fcl->in_collision(rp->stream[i], false)); },
        r.stream.size());
  }
}

void print_summary() {
  std::printf("\n== collision guard vs FCL (median / p99 microseconds per pose or command) ==\n");
  for (const auto& r : robots) {
    std::printf(
        "%s: %zu dof, %zu bodies, %zu checked pairs; %zu random poses (%zu in contact by FCL), %zu free, %zu stream "
        "commands\n",
        r->name.c_str(), r->model->dof(), r->guard->bodies().size(), r->guard->checked_self_pairs().size(),
        r->random.size(), r->random_collisions, r->free.size(), r->stream.size());
    std::printf("  %-8s %10s %10s %10s %10s %8s  %s\n", "workload", "guard med", "guard p99", "fcl med", "fcl p99",
                "ratio", "agreement");
    for (const char* w : {"random", "free", "stream"}) {
      const std::string k = r->name + "/" + w + "/";
      if (!timings.count(k + "guard")) continue;
      const Timing g = timings[k + "guard"], f = timings[k + "fcl"];
      std::string agreement;
      if (std::string(w) == "random") {
        char buf[128];
        std::snprintf(buf, sizeof buf, "%.2f %% (%zu/%zu; worst disagreement %.2f mm from contact)",
                      100.0 * static_cast<double>(r->agree_random) / static_cast<double>(r->random.size()),
                      r->agree_random, r->random.size(), 1000 * r->worst_disagreement);
        agreement = buf;
      } else if (std::string(w) == "free") {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.2f %% (%zu/%zu)",
                      100.0 * static_cast<double>(r->agree_free) / static_cast<double>(r->free.size()), r->agree_free,
                      r->free.size());
        agreement = buf;
      } else {
        char buf[192];
        const auto& st = r->stream_guard->stats();
        const double n = static_cast<double>(r->stream.size());
        std::snprintf(
            buf, sizeof buf,
            "guard margin %.3f m, %zu rejected; per command %.1f GJK, %.1f pairs skipped, %.2f motion samples",
            r->stream_guard->options().margin, r->stream_rejected, static_cast<double>(st.narrow_phase) / n,
            static_cast<double>(st.pairs_skipped) / n, static_cast<double>(st.motion_samples) / n);
        agreement = buf;
      }
      std::printf("  %-8s %10.2f %10.2f %10.2f %10.2f %8.2f  %s\n", w, g.median, g.p99, f.median, f.p99,
                  f.median > 0 ? g.median / f.median : 0.0, agreement.c_str());
    }
  }
}

std::unique_ptr<Robot> make_robot(const std::string& urdf, const robot::PackagePaths& packages) {
  auto r = std::make_unique<Robot>();
  robot::LoadOptions load;
  load.package_paths = packages;
  r->model = std::make_unique<robot::RobotModel>(robot::RobotModel::load(urdf, load));
  r->name = r->model->name();
  guard::AllowedCollisions allowed = guard::adjacent_pairs(*r->model);
  const auto file = guard::default_allowed_file(urdf);
  if (std::filesystem::exists(file)) {
    allowed.merge(guard::load_allowed_collisions(file).allowed);
  } else {
    std::fprintf(stderr, "%s: no %s; computing the allowed set (10000 samples)\n", r->name.c_str(), file.c_str());
    allowed.merge(guard::compute_allowed_collisions(*r->model));
  }
  guard::GuardOptions exact;
  exact.margin = 0.0;
  r->guard = std::make_unique<guard::CollisionGuard>(*r->model, allowed, exact);
  r->stream_guard = std::make_unique<guard::CollisionGuard>(*r->model, allowed);
  r->fcl = std::make_unique<FclChecker>(*r->model, *r->guard);
  prepare(*r);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  std::vector<std::pair<std::string, robot::PackagePaths>> urdfs;
  urdfs.emplace_back(std::string(SELFSIM_SOURCE_DIR) + "/configs/robots/leo/leo.urdf", robot::PackagePaths{});
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--urdf" && i + 1 < argc) {
      urdfs.emplace_back(argv[++i], robot::PackagePaths{});
    } else if (a == "--package-path" && i + 1 < argc && urdfs.size() > 1) {
      robot::add_package_path(urdfs.back().second, argv[++i]);
    } else {
      std::fprintf(stderr, "usage: bench_guard [benchmark flags] [--urdf FILE [--package-path NAME=DIR]...]...\n");
      return 2;
    }
  }
  try {
    for (const auto& [urdf, packages] : urdfs) robots.push_back(make_robot(urdf, packages));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_guard: %s\n", e.what());
    return 1;
  }
  for (auto& r : robots) register_robot(*r);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_summary();
  return 0;
}
