// Percept kinds loaded from plugins: registered beside the component types, refused with
// the registry unchanged when the name exists (as a kind or a type), and the percepts a
// plugin's kind builds keep its library loaded after the registry is gone.
#include <dlfcn.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <optional>

#include "selfsim/perception_system/percept_factory.hpp"
#include "selfsim/perception_system/percept_tree.hpp"
#include "selfsim/plugin/loader.hpp"

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using namespace selfsim;
namespace ps = selfsim::perception_system;

namespace {

std::string fixture(const std::string& name) {
  return std::string(SELFSIM_TEST_PLUGIN_DIR) + "/" + PluginLoader::file_name_for(name);
}

std::string load_error(Registry& registry, const std::string& path) {
  try {
    PluginLoader(registry).load(path);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "loading " << path << " did not fail";
  return "";
}

// Whether the dynamic linker has the file loaded (RTLD_NOLOAD opens nothing new).
bool is_loaded(const std::string& path) {
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NOLOAD);
  if (handle) ::dlclose(handle);
  return handle != nullptr;
}

const char* kTree = R"(percepts:
  - kind: modality
    modality: other
    children:
      - {kind: fixture_pressure, name: firm, full: 20}
)";

ps::PerceptDatum pad(double pressure) {
  ps::PerceptDatum datum;
  datum.modality = ps::Modality::Other;
  datum.sensor = "pad";
  datum.values["pressure"] = pressure;
  return datum;
}

}  // namespace

TEST(PerceptKinds, APluginRegistersAPerceptKind) {
  Registry registry;
  const PluginInfo info = PluginLoader(registry).load(fixture("fixture_percept_kind"));
  EXPECT_THAT(info.extensions, ElementsAre("percept.fixture_pressure"));
  EXPECT_TRUE(info.types.empty());
  auto kind = registry.find_extension("percept.fixture_pressure");
  ASSERT_NE(kind, nullptr);
  EXPECT_EQ(kind->info.short_name(), "fixture_pressure");
  EXPECT_THAT(kind->info.summary, HasSubstr("{full: newtons"));
  EXPECT_EQ(kind->plugin.name, "fixture_percept_kind");
  EXPECT_EQ(kind->plugin.version, "1.3.0");
  EXPECT_NE(kind->library, nullptr);
  EXPECT_EQ(registry.find("percept.fixture_pressure"), nullptr);  // a kind, not a component type
}

TEST(PerceptKinds, ADuplicateKindLeavesTheRegistryAsItWas) {
  Registry registry;
  PluginLoader(registry).load(fixture("fixture_percept_kind"));
  const auto types = registry.type_names();
  const auto kinds = registry.extension_names();
  const auto plugins = registry.plugins().size();
  const std::string message = load_error(registry, fixture("fixture_same_percept_kind"));
  EXPECT_THAT(message,
              HasSubstr("plugin 'fixture_same_percept_kind' registers percept kind 'percept.fixture_pressure', "
                        "which plugin 'fixture_percept_kind' already registered"));
  EXPECT_THAT(message, HasSubstr("nothing from 'fixture_same_percept_kind' was registered"));
  EXPECT_EQ(registry.type_names(), types);
  EXPECT_EQ(registry.extension_names(), kinds);
  EXPECT_EQ(registry.plugins().size(), plugins);
  EXPECT_EQ(registry.find("sensor.fixture_kind_fresh"), nullptr);
  EXPECT_EQ(registry.find_extension("percept.fixture_fresh_kind"), nullptr);
  EXPECT_FALSE(registry.find_plugin("fixture_same_percept_kind").has_value());
  // The kind that was there is still fixture_percept_kind's.
  EXPECT_EQ(registry.find_extension("percept.fixture_pressure")->plugin.name, "fixture_percept_kind");
}

TEST(PerceptKinds, AKindNamedLikeAComponentTypeIsRefused) {
  Registry registry;
  PluginLoader(registry).load(fixture("fixture_lifetime"));
  const std::string message = load_error(registry, fixture("fixture_kind_named_like_type"));
  EXPECT_THAT(message, HasSubstr("registers percept kind 'percept.fixture_echo', which plugin 'fixture_lifetime' "
                                 "already registered"));
  EXPECT_THAT(message, HasSubstr("as a component type"));
  EXPECT_TRUE(registry.extensions().empty());
  EXPECT_EQ(registry.plugins().size(), 1u);
}

TEST(PerceptKinds, ATreeKeepsThePluginLoadedAfterTheRegistryIsGone) {
  std::optional<ps::PerceptTree> tree;
  {
    Registry registry;
    PluginLoader(registry).load(fixture("fixture_percept_kind"));
    const auto factory = ps::PerceptFactory::with_registered_kinds(registry);
    tree = ps::parse_percept_tree(kTree, "tree.yaml", factory);
  }
  // The registry, the factory and their handles on the library are gone; the percept's
  // code (a virtual call into the plugin) must still be mapped.
  EXPECT_TRUE(is_loaded(fixture("fixture_percept_kind")));
  ASSERT_EQ(tree->size(), 2u);
  const ps::PerceptCollection c = tree->evaluate(pad(5.0));
  EXPECT_DOUBLE_EQ(c.match("modality"), 1.0);
  EXPECT_DOUBLE_EQ(c.match("firm"), 0.25);
  ASSERT_EQ(c.values.count("pressure"), 1u);
  EXPECT_DOUBLE_EQ(c.values.at("pressure"), 5.0);
  EXPECT_DOUBLE_EQ(tree->evaluate(pad(40.0)).match("firm"), 1.0);
  tree.reset();  // the last owner: closes the library now; must not crash
  EXPECT_FALSE(is_loaded(fixture("fixture_percept_kind")));
}

TEST(PerceptKinds, APluginKindsParameterErrorNamesItsLocation) {
  Registry registry;
  PluginLoader(registry).load(fixture("fixture_percept_kind"));
  const auto factory = ps::PerceptFactory::with_registered_kinds(registry);
  try {
    (void)ps::parse_percept_tree("percepts:\n  - {kind: fixture_pressure, full: -1}\n", "tree.yaml", factory);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("tree.yaml:2:"));
    EXPECT_THAT(e.what(), HasSubstr("'full' must be > 0"));
  }
  try {
    (void)ps::parse_percept_tree("percepts:\n  - {kind: fixture_pressure, fulll: 3}\n", "tree.yaml", factory);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown parameter 'fulll'; did you mean 'full'?"));
  }
}
