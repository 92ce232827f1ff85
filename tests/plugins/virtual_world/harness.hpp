// For the world.virtual tests: loads the plugin from the build's plugin folder, makes and
// configures one world.virtual component against a Bus and Services of its own, ticks it
// by hand (collecting its events), and writes world files and a small test robot into a
// per-process temporary folder.
//
// The test robot, "pointer": three prismatic joints x, y, z (in that order, along the
// base frame's axes) carry a link right_fingertip whose collision geometry is a sphere of
// 5 mm radius resting on the link's origin, so its lowest point is exactly (x, y, z).
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "../../support/events.hpp"
#include "../../support/files.hpp"
#include "selfsim/plugin/loader.hpp"
#include "selfsim/registry/registry.hpp"
#include "selfsim/world/virtual_world.hpp"

namespace selfsim::world_test {

namespace fs = std::filesystem;

inline fs::path temp_dir() { return test_support::scratch_dir("virtual_world"); }

inline fs::path write(const std::string& name, const std::string& text) {
  const fs::path path = temp_dir() / name;
  std::ofstream(path) << text;
  return path;
}

inline constexpr double kFingerRadius = 0.005;

inline fs::path pointer_urdf() {
  return write("pointer.urdf", R"(<?xml version="1.0"?>
<robot name="pointer">
  <link name="base_link"/>
  <link name="x_link"/>
  <link name="y_link"/>
  <link name="right_fingertip">
    <collision><origin xyz="0 0 0.005"/><geometry><sphere radius="0.005"/></geometry></collision>
  </link>
  <joint name="x" type="prismatic">
    <parent link="base_link"/><child link="x_link"/><axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" velocity="10" effort="1"/>
  </joint>
  <joint name="y" type="prismatic">
    <parent link="x_link"/><child link="y_link"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" velocity="10" effort="1"/>
  </joint>
  <joint name="z" type="prismatic">
    <parent link="y_link"/><child link="right_fingertip"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" velocity="10" effort="1"/>
  </joint>
</robot>
)");
}

// The button task's world (the geometry of configs/worlds/buttons.yaml), with `extra`
// appended (e.g. a robot: block).
inline std::string buttons_world(const std::string& extra = "") {
  return R"(description: the button task
table: {position: [0.50, 0.0, -0.02], size: [0.80, 1.20, 0.04]}
buttons:
  - {id: green, color: green, position: [0.36, -0.30, 0.0]}
  - {id: blue, color: blue, position: [0.34, -0.17, 0.0], locked_by: red}
  - {id: red, color: red, position: [0.27, -0.06, 0.0], locks: blue}
human:
  - {name: hand, shape: box, size: [0.18, 0.09, 0.03], position: [0.78, 0.15, 0.12]}
  - {name: forearm, shape: cylinder, radius: 0.035, from: [0.87, 0.15, 0.125], to: [1.12, 0.15, 0.21]}
  - {name: upper_arm, shape: cylinder, radius: 0.045, from: [1.12, 0.15, 0.21], to: [1.16, 0.20, 0.48]}
)" + extra;
}

class CollectedEvents final : public EventSink {
 public:
  void publish(Event event) override { events.push_back(std::move(event)); }
  // The events of `type`, in order.
  [[nodiscard]] std::vector<Event> of(const std::string& type) const { return test_support::of_type(events, type); }
  std::vector<Event> events;
};

// The registry with the plugin loaded, once per process: it outlives every harness, so an
// exception thrown by the plugin's code (a refused world) can still be caught and read
// after the harness that made it is gone.
inline Registry& plugin_registry() {
  static Registry* registry = [] {
    auto* r = new Registry;  // never destroyed: the plugin stays loaded until the process ends
    PluginLoader(*r).load(PluginLoader::resolve("virtual_world", {SELFSIM_PLUGIN_DIR}));
    return r;
  }();
  return *registry;
}

class WorldHarness {
 public:
  // Makes world.virtual (named "world") with `world_file`; `urdf` empty: no robot: block.
  explicit WorldHarness(const fs::path& world_file, const fs::path& urdf = {},
                        std::map<std::string, ParamValue> params = {}) {
    auto info = registry.find("world.virtual");
    ComponentArgs args;
    args.name = name;
    args.type = "world.virtual";
    for (const ParamSpec& spec : info->info.params) {
      if (spec.default_value) args.params.set(spec.name, *spec.default_value);
    }
    args.params.set("file", world_file.string());
    if (urdf.empty()) args.params.set("robot", false);
    for (auto& [key, value] : params) args.params.set(key, value);
    args.robot.model_path = urdf.string();
    component = registry.create(args);
    Setup setup(bus, services, name);
    component->configure(setup);
    state = bus.consume<world::WorldState>("test", args.params.get_string("state"));
    world = services.find<world::VirtualWorld>(name);
  }
  WorldHarness(const WorldHarness&) = delete;
  WorldHarness& operator=(const WorldHarness&) = delete;
  ~WorldHarness() {
    world.reset();
    component.reset();
    services.clear();  // the world lives in the plugin's code: gone before the registry
  }

  void step(int n = 1) {
    for (int i = 0; i < n; ++i) {
      bus.begin_tick(ticks);
      TickContext tick(static_cast<double>(ticks) * dt, dt, ticks, events, name);
      component->tick(tick);
      ++ticks;
    }
  }

  // The pointer robot's fingertip to (x, y, z), applied at the next step.
  void finger(double x, double y, double z) {
    Eigen::VectorXd q(3);
    q << x, y, z;
    world->set_robot_joints(q);
  }
  void finger_step(double x, double y, double z) {
    finger(x, y, z);
    step();
  }

  [[nodiscard]] const world::ButtonState& button(const std::string& id) const {
    const world::ButtonState* b = world->state().button(id);
    if (!b) throw Error("no button " + id);
    return *b;
  }

  const std::string name = "world";
  const double dt = 0.01;
  std::uint64_t ticks = 0;
  Registry& registry = plugin_registry();
  Bus bus;
  Services services;
  CollectedEvents events;
  std::shared_ptr<Component> component;
  std::shared_ptr<world::VirtualWorld> world;
  Subscriber<world::WorldState> state;
};

}  // namespace selfsim::world_test
