// Percept kinds as registry extensions, committed directly (no library): the rules a
// kind's name follows (add_percept_kind), types and kinds sharing one namespace,
// all-or-nothing commits, factories that see the registry, and percept factories built
// from the standard kinds plus the registered ones (with the nearest kind named for a
// misspelt one).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <any>
#include <memory>
#include <stdexcept>

#include "selfsim/perception_system/percept_factory.hpp"
#include "selfsim/perception_system/percept_kind.hpp"
#include "selfsim/perception_system/percept_tree.hpp"
#include "selfsim/registry/registry.hpp"

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using namespace selfsim;
namespace ps = selfsim::perception_system;

namespace {

// Matches data whose named value `key` is present; extracts it under the same name.
class HasValuePercept final : public ps::Percept {
 public:
  HasValuePercept(std::string name, std::string key) : Percept(std::move(name)), key_(std::move(key)) {}
  [[nodiscard]] double evaluate(const ps::PerceptDatum& datum, ps::PerceptCollection& out) const override {
    auto it = datum.values.find(key_);
    if (it == datum.values.end()) return 0.0;
    out.values[key_] = it->second;
    return 1.0;
  }

 private:
  std::string key_;
};

// The extension add_percept_kind registers for `name` with `build`.
ExtensionInfo kind_with(const std::string& name, ps::PerceptFactory::Builder build,
                        const std::string& summary = "has a named value {key: NAME}") {
  PluginRegistrar registrar;
  ps::add_percept_kind(registrar, name, summary, std::move(build));
  return registrar.extensions().at(0);
}

ExtensionInfo kind(const std::string& name) {
  return kind_with(name, [](const std::string& n, const ps::PerceptParams& p) {
    return std::make_unique<HasValuePercept>(n, p.text("key", "pressure"));
  });
}

std::string add_error(const std::string& name, ps::PerceptFactory::Builder build) {
  PluginRegistrar registrar;
  try {
    ps::add_percept_kind(registrar, name, "", std::move(build));
  } catch (const Error& e) {
    EXPECT_TRUE(registrar.extensions().empty());
    return e.what();
  }
  ADD_FAILURE() << "add_percept_kind(" << name << ") did not fail";
  return "";
}

TypeInfo type(const std::string& name) {
  return TypeInfo{
      name, "", std::nullopt, {}, [](const ComponentArgs&) -> std::unique_ptr<Component> { return nullptr; }};
}

PluginInfo plugin(const std::string& name) { return PluginInfo{name, "1.0.0", "", "", "", {}}; }

std::string commit_error(Registry& registry, const std::string& name, std::vector<TypeInfo> types,
                         std::vector<ExtensionInfo> kinds) {
  try {
    registry.commit(plugin(name), nullptr, std::move(types), std::move(kinds));
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "commit of " << name << " did not fail";
  return "";
}

class Counter final : public Component {
 public:
  Counter(const ComponentArgs&, const Registry& registry)
      : kinds_seen(registry.extensions(ps::kPerceptKindPoint).size()) {}
  void tick(TickContext&) override {}
  std::size_t kinds_seen;
};

}  // namespace

TEST(RegistryPerceptKinds, CommitsKindsBesideTypesSortedByName) {
  Registry registry;
  registry.commit(plugin("touch"), nullptr, {type("sensor.pad")}, {kind("percept.slip"), kind("percept.pressure")});
  EXPECT_THAT(registry.extension_names(), ElementsAre("percept.pressure", "percept.slip"));
  EXPECT_THAT(registry.type_names(), ElementsAre("sensor.pad"));
  EXPECT_EQ(registry.size(), 1u);
  auto pressure = registry.find_extension("percept.pressure");
  ASSERT_NE(pressure, nullptr);
  EXPECT_EQ(pressure->info.short_name(), "pressure");
  EXPECT_EQ(pressure->plugin.name, "touch");
  EXPECT_EQ(registry.find_extension("percept.nothing"), nullptr);
  // The plugin lists its kinds in the order it registered them, as it lists its types.
  EXPECT_THAT(registry.find_plugin("touch")->extensions, ElementsAre("percept.slip", "percept.pressure"));
}

TEST(RegistryPerceptKinds, RefusesBadKindNames) {
  Registry registry;
  const auto build = kind("percept.good").factory;
  for (const char* bad : {"pressure", "sensor.pressure", "percept.", "percept.a.b", "percept.with space"}) {
    EXPECT_THAT(add_error(bad, std::any_cast<ps::PerceptFactory::Builder>(build)),
                HasSubstr("not of the form percept.KIND"))
        << bad;
  }
  EXPECT_THAT(add_error("percept.pressure", nullptr), HasSubstr("has no builder"));
  // And the registry itself refuses what the helper would never make.
  ExtensionInfo forged = kind("percept.pressure");
  forged.name = "percept.with space";
  EXPECT_THAT(commit_error(registry, "p", {}, {forged}), HasSubstr("not of the form PREFIX.NAME"));
  EXPECT_TRUE(registry.extensions().empty());
  EXPECT_TRUE(registry.plugins().empty());
}

TEST(RegistryPerceptKinds, RefusesTheCoresStandardKinds) {
  Registry registry;
  EXPECT_THAT(add_error("percept.colour", std::any_cast<ps::PerceptFactory::Builder>(kind("percept.x").factory)),
              HasSubstr("'colour' is one of the core's standard percept kinds"));
  EXPECT_TRUE(registry.extensions().empty());
}

TEST(RegistryPerceptKinds, TypesAndKindsShareOneNamespaceAndCommitsAreAllOrNothing) {
  Registry registry;
  registry.commit(plugin("first"), nullptr, {type("percept.tree")}, {kind("percept.pressure")});
  // A kind named like a type, a type named like a kind, a kind twice, one name as both.
  EXPECT_THAT(commit_error(registry, "second", {type("sensor.fresh")}, {kind("percept.tree")}),
              HasSubstr("registers percept kind 'percept.tree', which plugin 'first' already registered as a "
                        "component type; nothing from 'second' was registered"));
  EXPECT_THAT(
      commit_error(registry, "second", {type("percept.pressure")}, {}),
      HasSubstr("registers type 'percept.pressure', which plugin 'first' already registered as a percept kind"));
  EXPECT_THAT(commit_error(registry, "second", {}, {kind("percept.slip"), kind("percept.slip")}),
              HasSubstr("registers percept kind 'percept.slip' twice"));
  EXPECT_THAT(commit_error(registry, "second", {type("percept.slip")}, {kind("percept.slip")}),
              HasSubstr("registers 'percept.slip' both as a type and as a percept kind"));
  EXPECT_THAT(commit_error(registry, "second", {}, {kind("percept.slip"), kind("percept.pressure")}),
              HasSubstr("registers percept kind 'percept.pressure', which plugin 'first' already registered"));
  EXPECT_THAT(registry.type_names(), ElementsAre("percept.tree"));
  EXPECT_THAT(registry.extension_names(), ElementsAre("percept.pressure"));
  EXPECT_EQ(registry.plugins().size(), 1u);
}

TEST(RegistryPerceptKinds, AKindIsNotAComponentType) {
  Registry registry;
  registry.commit(plugin("touch"), nullptr, {}, {kind("percept.pressure")});
  ComponentArgs args;
  args.name = "pad";
  args.type = "percept.pressure";
  try {
    (void)registry.create(args);
    FAIL() << "create did not throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("it is a percept kind (from plugin 'touch'), not a component type; use it as "
                                    "'kind: pressure' in a percept.tree's tree"));
  }
}

TEST(RegistryFactories, ATypeConstructibleWithTheRegistryIsGivenIt) {
  Registry registry;
  PluginRegistrar registrar;
  registrar.add<Counter>("percept.counter", "sees the registry");
  registrar.add_extension(kind("percept.pressure"));
  ASSERT_EQ(registrar.types().size(), 1u);
  EXPECT_FALSE(registrar.types()[0].factory);
  EXPECT_TRUE(registrar.types()[0].factory_with_registry);
  registry.commit(plugin("touch"), nullptr, std::move(registrar.types()), std::move(registrar.extensions()));
  ComponentArgs args;
  args.name = "c";
  args.type = "percept.counter";
  auto made = registry.create(args);
  EXPECT_EQ(dynamic_cast<Counter&>(*made).kinds_seen, 1u);

  TypeInfo both = type("sensor.both");
  both.factory_with_registry = [](const ComponentArgs& a, const Registry& r) {
    return std::make_unique<Counter>(a, r);
  };
  EXPECT_THAT(commit_error(registry, "other", {both}, {}), HasSubstr("with two factories"));
}

TEST(RegisteredPerceptFactory, HasTheStandardKindsAndTheRegisteredOnes) {
  Registry registry;
  registry.commit(plugin("touch"), nullptr, {}, {kind("percept.pressure")});
  const auto factory = ps::PerceptFactory::with_registered_kinds(registry);
  EXPECT_TRUE(factory.has("pressure"));
  EXPECT_TRUE(factory.has("colour"));
  EXPECT_THAT(factory.describe(), HasSubstr("pressure: has a named value {key: NAME}"));
  const auto tree =
      ps::parse_percept_tree("percepts:\n  - {kind: pressure, name: pad, key: force}\n", "tree.yaml", factory);
  ps::PerceptDatum datum;
  datum.values["force"] = 3.5;
  const auto collection = tree.evaluate(datum);
  EXPECT_DOUBLE_EQ(collection.match("pad"), 1.0);
  EXPECT_DOUBLE_EQ(collection.values.at("force"), 3.5);
  // A factory from the kinds alone: nothing extra in an empty registry.
  EXPECT_EQ(ps::PerceptFactory::with_registered_kinds(Registry()).kinds(),
            ps::PerceptFactory::with_standard_kinds().kinds());
}

TEST(RegisteredPerceptFactory, AnUnknownKindNamesItsLocationAndTheNearestRegisteredKind) {
  Registry registry;
  registry.commit(plugin("touch"), nullptr, {}, {kind("percept.pressure")});
  const auto factory = ps::PerceptFactory::with_registered_kinds(registry);
  try {
    (void)ps::parse_percept_tree("percepts:\n  - kind: visual\n    children:\n      - {kind: presure}\n", "tree.yaml",
                                 factory);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("tree.yaml:4:9"));
    EXPECT_THAT(e.what(), HasSubstr("unknown percept kind 'presure'; did you mean 'pressure'?"));
  }
  try {
    (void)ps::parse_percept_tree("percepts:\n  - {kind: percept.pressure}\n", "tree.yaml", factory);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("write 'kind: pressure'"));
  }
}

TEST(RegisteredPerceptFactory, ABuilderThatFailsOrBuildsNothingIsAnErrorAtTheNode) {
  Registry registry;
  registry.commit(
      plugin("touch"), nullptr, {},
      {kind_with("percept.broken",
                 [](const std::string&, const ps::PerceptParams&) -> std::unique_ptr<ps::Percept> {
                   throw std::runtime_error("the calibration table is empty");
                 }),
       kind_with("percept.empty", [](const std::string&, const ps::PerceptParams&) -> std::unique_ptr<ps::Percept> {
         return nullptr;
       })});
  const auto factory = ps::PerceptFactory::with_registered_kinds(registry);
  try {
    (void)ps::parse_percept_tree("percepts:\n  - {kind: broken}\n", "tree.yaml", factory);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("tree.yaml:2:"));
    EXPECT_THAT(e.what(), HasSubstr("percept kind 'broken' (percept.broken from plugin 'touch') could not build "
                                    "'broken': the calibration table is empty"));
  }
  try {
    (void)ps::parse_percept_tree("percepts:\n  - {kind: empty}\n", "tree.yaml", factory);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("its builder returned nothing"));
  }
}
