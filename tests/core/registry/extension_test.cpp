// The registry's generic extension point, with no system behind it: an extension carries a
// factory of any type that only its system reads back, shares the types' namespace, and
// is committed all or nothing like the types.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <any>
#include <functional>

#include "selfsim/registry/registry.hpp"

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using namespace selfsim;

namespace {

ExtensionInfo gait(const std::string& name, int steps) {
  return ExtensionInfo{"gait", name, "a way to walk", std::function<int()>([steps] { return steps; }),
                       "'gait: " + name.substr(name.find('.') + 1) + "' in a walker"};
}

TypeInfo type(const std::string& name) {
  return TypeInfo{
      name, "", std::nullopt, {}, [](const ComponentArgs&) -> std::unique_ptr<Component> { return nullptr; }};
}

PluginInfo plugin(const std::string& name) { return PluginInfo{name, "1.0.0", "", "", "", {}}; }

std::string commit_error(Registry& registry, const std::string& name, std::vector<TypeInfo> types,
                         std::vector<ExtensionInfo> extensions) {
  try {
    registry.commit(plugin(name), nullptr, std::move(types), std::move(extensions));
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "commit of " << name << " did not fail";
  return "";
}

}  // namespace

TEST(RegistryExtensions, CarriesAFactoryOfTheSystemsOwnTypeByPoint) {
  Registry registry;
  PluginRegistrar registrar;
  registrar.add_extension(gait("gait.trot", 4));
  registrar.add_extension(gait("gait.amble", 2));
  registry.commit(plugin("legs"), nullptr, {type("sensor.feet")}, std::move(registrar.extensions()));
  EXPECT_THAT(registry.extension_names(), ElementsAre("gait.amble", "gait.trot"));
  EXPECT_THAT(registry.find_plugin("legs")->extensions, ElementsAre("gait.trot", "gait.amble"));
  EXPECT_EQ(registry.size(), 1u);  // component types only
  ASSERT_EQ(registry.extensions("gait").size(), 2u);
  EXPECT_TRUE(registry.extensions("percept kind").empty());
  auto trot = registry.find_extension("gait.trot");
  ASSERT_NE(trot, nullptr);
  EXPECT_EQ(trot->info.short_name(), "trot");
  EXPECT_EQ(std::any_cast<std::function<int()>>(trot->info.factory)(), 4);
  EXPECT_EQ(std::any_cast<int>(&trot->info.factory), nullptr);  // only its system's type reads it back
}

TEST(RegistryExtensions, RefusesMalformedOnesAndClashesLeavingTheRegistryAsItWas) {
  Registry registry;
  registry.commit(plugin("first"), nullptr, {type("sensor.pad")}, {gait("gait.trot", 4)});
  for (const char* bad : {"trot", ".trot", "gait.", "gait.a.b", "gait.with space"}) {
    EXPECT_THAT(commit_error(registry, "second", {}, {gait(bad, 1)}), HasSubstr("not of the form PREFIX.NAME")) << bad;
  }
  ExtensionInfo no_factory = gait("gait.pace", 2);
  no_factory.factory.reset();
  EXPECT_THAT(commit_error(registry, "second", {}, {no_factory}),
              HasSubstr("registers gait 'gait.pace' without a factory"));
  ExtensionInfo no_point = gait("gait.pace", 2);
  no_point.point.clear();
  EXPECT_THAT(commit_error(registry, "second", {}, {no_point}), HasSubstr("without naming its extension point"));
  EXPECT_THAT(commit_error(registry, "second", {type("sensor.fresh")}, {gait("sensor.pad", 1)}),
              HasSubstr("registers gait 'sensor.pad', which plugin 'first' already registered as a component type; "
                        "nothing from 'second' was registered"));
  registry.commit(plugin("third"), nullptr, {}, {gait("motor.amble", 2)});
  EXPECT_THAT(commit_error(registry, "second", {type("motor.amble")}, {}),
              HasSubstr("registers type 'motor.amble', which plugin 'third' already registered as a gait"));
  EXPECT_THAT(commit_error(registry, "second", {}, {gait("gait.pace", 1), gait("gait.pace", 1)}),
              HasSubstr("registers gait 'gait.pace' twice"));
  EXPECT_THAT(commit_error(registry, "second", {type("motor.pace")}, {gait("motor.pace", 1)}),
              HasSubstr("registers 'motor.pace' both as a type and as a gait"));
  EXPECT_THAT(registry.extension_names(), ElementsAre("gait.trot", "motor.amble"));
  EXPECT_THAT(registry.type_names(), ElementsAre("sensor.pad"));
  EXPECT_EQ(registry.plugins().size(), 2u);
}

TEST(RegistryExtensions, AnExtensionIsNotAComponentType) {
  Registry registry;
  registry.commit(plugin("legs"), nullptr, {}, {gait("gait.trot", 4)});
  ComponentArgs args;
  args.name = "walker";
  args.type = "gait.trot";
  try {
    (void)registry.create(args);
    FAIL() << "create did not throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("it is a gait (from plugin 'legs'), not a component type; use it as 'gait: trot' "
                                    "in a walker"));
  }
}
