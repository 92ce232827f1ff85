// bench_world: one tick of world.virtual (loaded from its plugin, configured against its
// own bus and services, ticked as the scheduler does: step, events, the WorldState
// published) with Leo and the human of configs/worlds/buttons.yaml. Each step every one of
// Leo's 63 joints moves a little (a seeded sinusoid per joint inside its limits) and the
// human's hand, forearm and upper arm move too. Workloads:
//   AtRest        Leo about its neutral pose (arms hanging, nothing near a button)
//   Pressing      Leo's right hand over the table, the fingertip dipping in and out of
//                 the blue button (locked by red at the start: blocked presses), the
//                 human's palm dipping in and out of the green one (toggles)
// Target: under 200 microseconds per step.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <random>

#include "selfsim/plugin/loader.hpp"
#include "selfsim/registry/registry.hpp"
#include "selfsim/robot/model_cache.hpp"
#include "selfsim/world/virtual_world.hpp"

namespace {

using namespace selfsim;
namespace fs = std::filesystem;

class CountingSink final : public EventSink {
 public:
  void publish(Event event) override {
    if (event.type == "button_toggled") ++toggles;
  }
  std::uint64_t toggles = 0;
};

// The world component and everything it needs, made once per benchmark.
struct Scene {
  Scene() {
    PluginLoader(registry).load(PluginLoader::resolve("virtual_world", {SELFSIM_PLUGIN_DIR}));
    ComponentArgs args;
    args.name = name;
    args.type = "world.virtual";
    for (const ParamSpec& spec : registry.find(args.type)->info.params) {
      if (spec.default_value) args.params.set(spec.name, *spec.default_value);
    }
    args.params.set("file", (fs::path(SELFSIM_SOURCE_DIR) / "configs/worlds/buttons.yaml").string());
    args.robot.model_path = (fs::path(SELFSIM_SOURCE_DIR) / "configs/robots/leo/leo.urdf").string();
    component = registry.create(args);
    Setup setup(bus, services, name);
    component->configure(setup);
    world = services.find<world::VirtualWorld>(name);
    model = services.get<robot::RobotModelCache>()->load(args.robot, "bench");
  }
  ~Scene() {
    world.reset();
    component.reset();
    services.clear();
  }

  void tick() {
    bus.begin_tick(ticks);
    TickContext context(static_cast<double>(ticks) * 0.01, 0.01, ticks, sink, name);
    component->tick(context);
    ++ticks;
  }

  const std::string name = "world";
  Registry registry;  // first: destroyed last
  Bus bus;
  Services services;
  CountingSink sink;
  std::shared_ptr<Component> component;
  std::shared_ptr<world::VirtualWorld> world;
  std::shared_ptr<const robot::RobotModel> model;
  std::uint64_t ticks = 0;
};

// Joint targets: `base` plus a small sinusoid per joint (seeded phases), inside the limits.
class JointWiggle {
 public:
  JointWiggle(const robot::RobotModel& model, Eigen::VectorXd base, double amplitude)
      : model_(model), base_(std::move(base)), amplitude_(amplitude), phase_(base_.size()), q_(base_.size()) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> phase(0.0, 6.283185307179586);
    for (Eigen::Index i = 0; i < phase_.size(); ++i) phase_[i] = phase(rng);
  }
  const Eigen::VectorXd& at(std::uint64_t k) {
    for (Eigen::Index i = 0; i < q_.size(); ++i) {
      const double range = std::min(amplitude_, 0.1 * (model_.upper_limits()[i] - model_.lower_limits()[i]));
      q_[i] = std::clamp(base_[i] + range * std::sin(0.05 * static_cast<double>(k) + phase_[i]),
                         model_.lower_limits()[i], model_.upper_limits()[i]);
    }
    return q_;
  }

 private:
  const robot::RobotModel& model_;
  Eigen::VectorXd base_;
  double amplitude_;
  Eigen::VectorXd phase_;
  Eigen::VectorXd q_;
};

// The human's three parts about their rest poses (hand around `hand_at`).
void move_human(world::VirtualWorld& w, const world::WorldState& rest, const Eigen::Vector3d& hand_at,
                std::uint64_t k) {
  const double a = 0.05 * static_cast<double>(k);
  const Eigen::Vector3d sway(0.01 * std::sin(a), 0.01 * std::cos(a), 0.0);
  for (const auto& part : rest.human) {
    Eigen::Isometry3d pose = part.pose;
    if (part.name == "hand") {
      pose.translation() = hand_at + Eigen::Vector3d(0.0, 0.0, 0.006 * std::sin(1.3 * a));
    } else {
      pose.translation() += sway;
    }
    w.set_human_part(part.name, pose);
  }
}

void step_loop(benchmark::State& state, Scene& scene, JointWiggle& joints, const Eigen::Vector3d& hand_at) {
  const world::WorldState rest = scene.world->state();
  std::uint64_t k = 0;
  for (auto _ : state) {
    scene.world->set_robot_joints(joints.at(k));
    move_human(*scene.world, rest, hand_at, k);
    scene.tick();
    ++k;
  }
  state.counters["toggles"] = static_cast<double>(scene.sink.toggles);
}

void AtRest(benchmark::State& state) {
  Scene scene;
  JointWiggle joints(*scene.model, scene.model->neutral_configuration(), 0.02);
  step_loop(state, scene, joints, Eigen::Vector3d(0.78, 0.15, 0.12));
}

void Pressing(benchmark::State& state) {
  Scene scene;
  // Leo's README reach (fingertip 1 cm above the table at (0.325, -0.165)), lifted a little
  // so that the wiggle of the shoulder and the elbow dips the fingertip in and out of blue.
  const Eigen::VectorXd reach = scene.model->configuration(
      {{"torso_pitch", 0.2}, {"right_shoulder_pitch", 0.39}, {"right_elbow", 0.6}, {"right_wrist_pitch", 0.0}});
  JointWiggle joints(*scene.model, reach, 0.02);
  // The human's palm dipping into the green button's cap.
  step_loop(state, scene, joints, Eigen::Vector3d(0.36, -0.30, 0.03 + 0.015 - 0.003));
}

}  // namespace

BENCHMARK(AtRest)->Unit(benchmark::kMicrosecond);
BENCHMARK(Pressing)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
