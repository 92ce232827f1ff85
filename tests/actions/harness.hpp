// For the action library tests: loads action library plugins into a Registry, makes and
// configures their components against one Services (so they share one Action System),
// and binds a test world as the world view and motion port. Also a Runtime config
// helper for end-to-end runs with a test world component.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "selfsim/context/context_tree.hpp"
#include "selfsim/plugin/loader.hpp"
#include "selfsim/registry/registry.hpp"
#include "selfsim/segmentable_actions/service.hpp"
#include "selfsim/segmentable_actions/testing/test_world.hpp"

namespace selfsim::actions_test {

namespace sa = selfsim::segmentable_actions;
using TestWorld = sa::testing::TestWorld;

class LibraryHarness {
 public:
  LibraryHarness() = default;
  LibraryHarness(const LibraryHarness&) = delete;
  LibraryHarness& operator=(const LibraryHarness&) = delete;
  ~LibraryHarness() {
    components.clear();  // they remove their libraries
    services.clear();    // the action system, before the plugins' code goes
  }

  // Loads plugin `plugin` (once) and adds a configured component of `type`.
  Component& add(const std::string& plugin, const std::string& type, std::map<std::string, ParamValue> params = {}) {
    if (!registry.find(type)) PluginLoader(registry).load(PluginLoader::resolve(plugin, {SELFSIM_PLUGIN_DIR}));
    auto info = registry.find(type);
    ComponentArgs args;
    args.name = type + "_" + std::to_string(components.size());
    args.type = type;
    for (const ParamSpec& spec : info->info.params) {
      if (spec.default_value) args.params.set(spec.name, *spec.default_value);
    }
    for (auto& [name, value] : params) args.params.set(name, value);
    auto component = registry.create(args);
    Setup setup(bus, services, args.name, args.type);
    component->configure(setup);
    components.push_back(component);
    return *component;
  }

  sa::ActionSystemService& system() { return *services.get<sa::ActionSystemService>(); }
  sa::Repertoire& repertoire() { return system().repertoire(); }
  sa::Executive& executive() { return system().bind(world, world); }

  // Activates `condition` in the robot context and runs it (ticking the world) to the end.
  const sa::ActivationReport& run(const std::string& condition, std::vector<std::pair<std::string, Value>> params,
                                  std::uint64_t max_ticks = 500) {
    sa::Executive& e = executive();
    const auto id = e.activate(condition, system().robot_context(), std::move(params));
    return e.run_until_done(id, max_ticks, [this] { world->tick(); });
  }

  std::shared_ptr<TestWorld> world = std::make_shared<TestWorld>();
  Registry registry;  // first: destroyed last
  Bus bus;
  Services services;
  std::vector<std::shared_ptr<Component>> components;
};

// A world.action_test_world type backed by `world`, for Runtime runs: provides it as the
// run's WorldView and MotionPort, and ticks it each tick.
inline void register_test_world(Registry& registry, std::shared_ptr<TestWorld> world) {
  class WorldComponent final : public Component {
   public:
    explicit WorldComponent(std::shared_ptr<TestWorld> w) : world_(std::move(w)) {}
    void configure(Setup& setup) override {
      setup.provide<sa::WorldView>(world_);
      setup.provide<sa::MotionPort>(world_);
    }
    void tick(TickContext&) override { world_->tick(); }

   private:
    std::shared_ptr<TestWorld> world_;
  };
  TypeInfo info{
      "world.action_test_world",
      "A test world for action libraries",
      Stage::Motor,
      {},
      [world](const ComponentArgs&) -> std::unique_ptr<Component> { return std::make_unique<WorldComponent>(world); }};
  registry.commit(PluginInfo{"action_test_world", "1.0.0", "", "", "", {info.name}}, nullptr, {info});
}

inline ObjectRef ref(const char* id) { return ObjectRef{id}; }

}  // namespace selfsim::actions_test
