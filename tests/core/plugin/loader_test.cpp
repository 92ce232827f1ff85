// The plugin loader and registry: manifests checked, refusals that name the file and
// what was wrong, all-or-nothing registration, libraries kept alive by their objects.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "selfsim/events/event_log.hpp"
#include "selfsim/plugin/abi.hpp"
#include "selfsim/plugin/loader.hpp"

using ::testing::HasSubstr;
using namespace selfsim;

namespace {

std::string fixture(const std::string& name) {
  return std::string(SELFSIM_TEST_PLUGIN_DIR) + "/" + PluginLoader::file_name_for(name);
}

std::string load_error(Registry& registry, const std::string& path) {
  PluginLoader loader(registry);
  try {
    loader.load(path);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "loading " << path << " did not fail";
  return "";
}

ComponentArgs args_for(const std::string& type, Params params = {}) {
  ComponentArgs args;
  args.name = "c";
  args.type = type;
  args.params = std::move(params);
  return args;
}

}  // namespace

TEST(PluginLoader, LoadsAPluginAndRegistersItsTypes) {
  Registry registry;
  PluginLoader loader(registry);
  PluginInfo info = loader.load(fixture("fixture_good"));
  EXPECT_EQ(info.name, "fixture_good");
  EXPECT_EQ(info.version, "2.1.0");
  EXPECT_EQ(info.selfsim_version, SELFSIM_VERSION_STRING);
  EXPECT_THAT(info.types, ::testing::ElementsAre("sensor.fixture_counter", "sensor.fixture_factory_throws"));
  auto type = registry.find("sensor.fixture_counter");
  ASSERT_NE(type, nullptr);
  EXPECT_EQ(type->info.effective_stage(), Stage::Sense);
  ASSERT_EQ(type->info.params.size(), 1u);
  EXPECT_EQ(type->info.params[0].name, "step");
  EXPECT_EQ(type->info.params[0].range_text(), "[-10, 10]");
}

TEST(PluginLoader, MissingFileIsNamed) {
  Registry registry;
  EXPECT_THAT(load_error(registry, "/nonexistent/selfsim_nothing.so"),
              HasSubstr("plugin file '/nonexistent/selfsim_nothing.so' does not exist"));
}

TEST(PluginLoader, TextFileIsNotASharedObject) {
  Registry registry;
  const std::string path = fixture("fixture_not_elf");
  std::string message = load_error(registry, path);
  EXPECT_THAT(message, HasSubstr(path));
  EXPECT_THAT(message, HasSubstr("is not a shared object"));
}

TEST(PluginLoader, SharedObjectWithoutEntryPointIsRefused) {
  Registry registry;
  const std::string path = fixture("fixture_no_entry");
  std::string message = load_error(registry, path);
  EXPECT_THAT(message, HasSubstr(path));
  EXPECT_THAT(message, HasSubstr("is not a selfsim plugin: it has no entry point selfsim_plugin_entry"));
}

TEST(PluginLoader, AbiMismatchNamesExpectedAndFound) {
  Registry registry;
  const std::string path = fixture("fixture_wrong_abi");
  std::string message = load_error(registry, path);
  EXPECT_THAT(message, HasSubstr(path));
  EXPECT_THAT(message, HasSubstr("built for plugin ABI 99"));
  EXPECT_THAT(message, HasSubstr("expects ABI " + std::to_string(SELFSIM_PLUGIN_ABI_VERSION)));
  EXPECT_EQ(registry.size(), 0u);
}

TEST(PluginLoader, ManifestSizeMismatchIsRefused) {
  Registry registry;
  const std::string path = fixture("fixture_wrong_size");
  std::string message = load_error(registry, path);
  EXPECT_THAT(message, HasSubstr(path));
  EXPECT_THAT(message, HasSubstr("has a manifest of " + std::to_string(sizeof(PluginManifest) - 8) + " bytes"));
  EXPECT_THAT(message, HasSubstr("expects " + std::to_string(sizeof(PluginManifest)) + " bytes"));
}

TEST(PluginLoader, DuplicateTypeLeavesRegistryUnchanged) {
  Registry registry;
  PluginLoader loader(registry);
  loader.load(fixture("fixture_good"));
  const auto before = registry.type_names();
  std::string message = load_error(registry, fixture("fixture_same_types"));
  EXPECT_THAT(message,
              HasSubstr("registers type 'sensor.fixture_counter', which plugin 'fixture_good' already registered"));
  EXPECT_THAT(message, HasSubstr("nothing from 'fixture_same_types' was registered"));
  EXPECT_EQ(registry.type_names(), before);
  EXPECT_EQ(registry.find("sensor.fixture_fresh"), nullptr);
  EXPECT_FALSE(registry.find_plugin("fixture_same_types").has_value());
}

TEST(PluginLoader, LoadingTheSamePluginTwiceIsRefused) {
  Registry registry;
  PluginLoader loader(registry);
  loader.load(fixture("fixture_good"));
  EXPECT_THAT(load_error(registry, fixture("fixture_good")), HasSubstr("plugin 'fixture_good' is already loaded"));
  EXPECT_EQ(registry.plugins().size(), 1u);
}

TEST(PluginLoader, ThrowingRegisterFunctionLeavesRegistryUnchanged) {
  Registry registry;
  std::string message = load_error(registry, fixture("fixture_throws"));
  EXPECT_THAT(message, HasSubstr("plugin 'fixture_throws'"));
  EXPECT_THAT(message, HasSubstr("failed while registering its types: calibration file is missing"));
  EXPECT_EQ(registry.size(), 0u);
}

TEST(PluginLoader, RegistrationIsAllOrNothing) {
  Registry registry;
  std::string message = load_error(registry, fixture("fixture_half_throws"));
  EXPECT_THAT(message, HasSubstr("second half failed; nothing from it was registered"));
  EXPECT_EQ(registry.find("sensor.fixture_half"), nullptr);
  EXPECT_TRUE(registry.plugins().empty());
}

TEST(Registry, FactoryThatThrowsIsReportedWithComponentAndPlugin) {
  Registry registry;
  PluginLoader(registry).load(fixture("fixture_good"));
  try {
    (void)registry.create(args_for("sensor.fixture_factory_throws"));
    FAIL() << "create did not throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("component 'c' (type sensor.fixture_factory_throws from plugin 'fixture_good') "
                                    "could not be created: the device is unplugged"));
  }
}

TEST(Registry, UnknownTypeSuggestsTheNearest) {
  Registry registry;
  PluginLoader(registry).load(fixture("fixture_good"));
  try {
    (void)registry.create(args_for("sensor.fixture_countr"));
    FAIL() << "create did not throw";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown type 'sensor.fixture_countr' (did you mean 'sensor.fixture_counter'?)"));
  }
}

TEST(Registry, RefusesNamesWithoutAKnownRole) {
  Registry registry;
  TypeInfo bad{"gizmo.thing", "", std::nullopt, {}, [](const ComponentArgs&) { return nullptr; }};
  EXPECT_THROW(registry.commit(PluginInfo{"p", "1", "", "", "", {}}, nullptr, {bad}), Error);
  TypeInfo no_role{"thing", "", std::nullopt, {}, [](const ComponentArgs&) { return nullptr; }};
  EXPECT_THROW(registry.commit(PluginInfo{"p", "1", "", "", "", {}}, nullptr, {no_role}), Error);
  EXPECT_EQ(registry.size(), 0u);
}

TEST(Registry, ComponentKeepsItsLibraryLoadedAfterTheRegistryIsGone) {
  std::shared_ptr<Component> echo;
  {
    Registry registry;
    PluginLoader(registry).load(fixture("fixture_lifetime"));
    Params params;
    params.set("text", std::string("still here"));
    echo = registry.create(args_for("percept.fixture_echo", params));
  }
  // The registry (and its handle on the library) is gone; the component's code must still be mapped.
  EventLog log;
  log.keep_in_memory();
  const std::string source = "echo";
  TickContext tick(0.0, 0.01, 0, log, source);
  echo->tick(tick);
  ASSERT_EQ(log.events().size(), 1u);
  EXPECT_EQ(log.events()[0].payload["text"], "still here");
  echo.reset();  // closes the library now; must not crash
}

TEST(PluginLoader, ResolvesNamesInTheSearchPathAndListsFoldersWhenMissing) {
  EXPECT_EQ(PluginLoader::resolve("fixture_good", {"/nonexistent", SELFSIM_TEST_PLUGIN_DIR}), fixture("fixture_good"));
  try {
    (void)PluginLoader::resolve("fixture_nope", {"/nonexistent", SELFSIM_TEST_PLUGIN_DIR});
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("plugin 'fixture_nope' not found: no selfsim_fixture_nope.so in /nonexistent, "));
  }
}

TEST(PluginLoader, DiscoversPluginFilesInFolders) {
  auto found = PluginLoader::discover({SELFSIM_PLUGIN_DIR});
  ASSERT_FALSE(found.empty());
  bool has_example = false;
  for (const auto& f : found) has_example = has_example || f.ends_with("/selfsim_example.so");
  EXPECT_TRUE(has_example);
}
