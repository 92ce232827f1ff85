// bench_guard: CollisionGuard against FCL on the same hulls and allowed set, for Leo and
// any URDF given with --urdf. See CMakeLists.txt for the workloads. Each checker sees every
// pose of a workload once per run (Iterations = poses); per-call times give the median
// and 99th percentile; the summary prints the ratio guard / FCL and the agreement of
// verdicts (random and collision-free poses, margin 0: true contact, as FCL checks).
// --summary-json OUT writes one robot's figures as JSON, to compare them run to run.
#include <benchmark/benchmark.h>

#include <fcl/fcl.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "selfsim/guard/allowed_collisions.hpp"
#include "selfsim/guard/collision_guard.hpp"
#include "selfsim/guard/srdf.hpp"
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
  std::string summary_json;                             // --summary-json: where its figures go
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
    // Like for like: the guard at margin 0 on each stream pose afresh, as FCL checks it.
    add(
        "stream-pose", "guard", [rp](std::size_t i) { benchmark::DoNotOptimize(rp->guard->check_pose(rp->stream[i])); },
        r.stream.size());
  }
}

double ratio(const Timing& g, const Timing& f) { return f.median > 0 ? g.median / f.median : 0.0; }

// FCL checks every pose at margin 0; the stream row's guard checks the motion from the
// previous command at its own margin, the stream-pose row's each pose at margin 0.
const char* const kWorkloads[] = {"random", "free", "stream", "stream-pose"};
Timing fcl_timing(const Robot& r, const std::string& workload) {
  return timings[r.name + "/" + (workload == "stream-pose" ? "stream" : workload) + "/fcl"];
}

void print_summary() {
  std::printf("\n== collision guard vs FCL (median / p99 microseconds per pose or command) ==\n");
  std::printf(
      "FCL checks each pose afresh at margin 0 (random: up to the first contact; free, stream: every pair).\n"
      "The guard: random, free and stream-pose check each pose at margin 0; stream checks the motion from the\n"
      "previous command to the new one at its default margin, reusing its bounds (the real workload).\n");
  for (const auto& r : robots) {
    std::printf(
        "%s: %zu dof, %zu bodies, %zu checked pairs; %zu random poses (%zu in contact by FCL), %zu free, %zu stream "
        "commands\n",
        r->name.c_str(), r->model->dof(), r->guard->bodies().size(), r->guard->checked_self_pairs().size(),
        r->random.size(), r->random_collisions, r->free.size(), r->stream.size());
    std::printf("  %-11s %10s %10s %10s %10s %8s  %s\n", "workload", "guard med", "guard p99", "fcl med", "fcl p99",
                "ratio", "agreement");
    for (const std::string w : kWorkloads) {
      const std::string k = r->name + "/" + w + "/";
      if (!timings.count(k + "guard")) continue;
      const Timing g = timings[k + "guard"], f = fcl_timing(*r, w);
      std::string agreement;
      if (w == "random") {
        char buf[128];
        std::snprintf(buf, sizeof buf, "%.2f %% (%zu/%zu; worst disagreement %.2f mm from contact)",
                      100.0 * static_cast<double>(r->agree_random) / static_cast<double>(r->random.size()),
                      r->agree_random, r->random.size(), 1000 * r->worst_disagreement);
        agreement = buf;
      } else if (w == "free") {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.2f %% (%zu/%zu)",
                      100.0 * static_cast<double>(r->agree_free) / static_cast<double>(r->free.size()), r->agree_free,
                      r->free.size());
        agreement = buf;
      } else if (w == "stream") {
        char buf[192];
        const auto& st = r->stream_guard->stats();
        const double n = static_cast<double>(r->stream.size());
        std::snprintf(buf, sizeof buf,
                      "guard margin %.3f m, %zu rejected; per command %.1f narrow-phase queries, %.1f pairs skipped, "
                      "%.2f motion samples",
                      r->stream_guard->options().margin, r->stream_rejected, static_cast<double>(st.narrow_phase) / n,
                      static_cast<double>(st.pairs_skipped) / n, static_cast<double>(st.motion_samples) / n);
        agreement = buf;
      } else {
        agreement = "guard margin 0, each pose afresh (like for like)";
      }
      std::printf("  %-11s %10.2f %10.2f %10.2f %10.2f %8.2f  %s\n", w.c_str(), g.median, g.p99, f.median, f.p99,
                  ratio(g, f), agreement.c_str());
    }
  }
}

// {"random": {"guard_median_us", "guard_p99_us", "fcl_median_us", "fcl_p99_us", "ratio",
// "agreement"}, "free": {...}, "stream": {...}, "stream-pose": {...}}, with what describes
// the run. Agreement is a fraction (random, free), null for the stream rows.
void write_summary_json(const Robot& r, const std::string& machine) {
  std::ostringstream out;
  out.precision(6);
  out << "{\n  \"robot\": \"" << r.name << "\",\n  \"dof\": " << r.model->dof()
      << ",\n  \"bodies\": " << r.guard->bodies().size()
      << ",\n  \"checked_pairs\": " << r.guard->checked_self_pairs().size()
      << ",\n  \"poses\": {\"random\": " << r.random.size() << ", \"free\": " << r.free.size()
      << ", \"stream\": " << r.stream.size() << "},\n  \"stream_rejected\": " << r.stream_rejected
      << ",\n  \"stream_margin_m\": " << r.stream_guard->options().margin << ",\n  \"machine\": \"" << machine << "\"";
  for (const std::string w : kWorkloads) {
    const std::string k = r.name + "/" + w + "/";
    if (!timings.count(k + "guard")) continue;
    const Timing g = timings[k + "guard"], f = fcl_timing(r, w);
    std::string agreement = "null";
    if (w == "random" || w == "free") {
      const double n = static_cast<double>(w == "random" ? r.random.size() : r.free.size());
      agreement = std::to_string(static_cast<double>(w == "random" ? r.agree_random : r.agree_free) / n);
    }
    out << ",\n  \"" << w << "\": {\"guard_median_us\": " << g.median << ", \"guard_p99_us\": " << g.p99
        << ", \"fcl_median_us\": " << f.median << ", \"fcl_p99_us\": " << f.p99 << ", \"ratio\": " << ratio(g, f)
        << ", \"agreement\": " << agreement << "}";
  }
  out << "\n}\n";
  std::ofstream file(r.summary_json);
  file << out.str();
  if (!file) std::fprintf(stderr, "bench_guard: could not write %s\n", r.summary_json.c_str());
}

struct RobotArgs {
  std::string urdf;
  robot::PackagePaths packages;
  std::vector<std::string> srdfs;
  std::string summary_json;
};

std::unique_ptr<Robot> make_robot(const RobotArgs& args) {
  const std::string& urdf = args.urdf;
  auto r = std::make_unique<Robot>();
  r->model =
      std::make_unique<robot::RobotModel>(robot::RobotModel::load(urdf, robot::LoadOptions{args.packages, nullptr}));
  r->name = r->model->name();
  r->summary_json = args.summary_json;
  guard::AllowedCollisions allowed = guard::adjacent_pairs(*r->model);
  // The robot's SRDF when given (as MoveIt would check it); else its allowed file, or the
  // set `selfsim guard allowed` would compute.
  for (const auto& srdf : args.srdfs) allowed.merge(guard::load_srdf_disabled_collisions(srdf));
  const auto file = guard::default_allowed_file(urdf);
  if (!args.srdfs.empty()) {
    // nothing more
  } else if (std::filesystem::exists(file)) {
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
  std::vector<RobotArgs> urdfs;
  urdfs.push_back({std::string(SELFSIM_SOURCE_DIR) + "/configs/robots/leo/leo.urdf", {}, {}, {}});
  std::string machine;
  bool leo = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--urdf" && i + 1 < argc) {
      urdfs.push_back({argv[++i], {}, {}, {}});
    } else if (a == "--package-path" && i + 1 < argc && urdfs.size() > 1) {
      robot::add_package_path(urdfs.back().packages, argv[++i]);
    } else if (a == "--srdf" && i + 1 < argc && urdfs.size() > 1) {
      urdfs.back().srdfs.emplace_back(argv[++i]);
    } else if (a == "--summary-json" && i + 1 < argc) {
      urdfs.back().summary_json = argv[++i];
    } else if (a == "--machine" && i + 1 < argc) {
      machine = argv[++i];
    } else if (a == "--no-leo") {
      leo = false;
    } else {
      std::fprintf(
          stderr,
          "usage: bench_guard [benchmark flags] [--no-leo] [--machine TEXT] [--summary-json OUT]\n"
          "                   [--urdf FILE [--package-path NAME=DIR]... [--srdf FILE]... [--summary-json OUT]]...\n"
          "  --summary-json after --urdf: that robot's figures; before any --urdf: Leo's\n"
          "  --machine: a description of the machine, written into the summaries\n");
      return 2;
    }
  }
  if (!leo) urdfs.erase(urdfs.begin());
  try {
    for (const auto& args : urdfs) robots.push_back(make_robot(args));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_guard: %s\n", e.what());
    return 1;
  }
  for (auto& r : robots) register_robot(*r);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_summary();
  for (const auto& r : robots) {
    if (!r->summary_json.empty()) write_summary_json(*r, machine);
  }
  return 0;
}
