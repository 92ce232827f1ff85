// percept.tree with a percept kind from a plugin (tests/plugins/perception/pressure_plugin):
// a tree file that says `kind: pressure` uses percept.pressure in a run (datum in, match
// and extracted value out), a misspelt kind is named at file:line:column with the nearest
// kind, and `selfsim plugins` lists and describes the kind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "selfsim/runtime/runtime.hpp"

using namespace selfsim;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

fs::path write(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("selfsim_percept_kinds_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

Config config(const std::string& tree_text) {
  const fs::path tree = write("tree.yaml", tree_text);
  return parse_config(std::string(R"(plugins: {load: [perception, perception_test_pressure]}
scheduler: {rate_hz: 10, clock: sim, duration_s: 0.5}
components:
  - {name: pad, type: sensor.pressure_pad, params: {readings: [5, 20, 40]}}
  - {name: perception, type: percept.tree, params: {file: )") +
                          tree.string() + R"(}}
  - {name: probe, type: belief.collection_probe}
)",
                      "percept_kinds_test.yaml");
}

RuntimeOptions test_plugins() {
  RuntimeOptions options;
  options.extra_plugin_paths = {SELFSIM_TEST_PLUGIN_DIR};
  return options;
}

std::string test_plugin_file() {
  return (std::filesystem::path(SELFSIM_TEST_PLUGIN_DIR) / "selfsim_perception_test_pressure.so").string();
}

struct Result {
  int status;
  std::string output;
};

// Runs the selfsim command line; `merge_stderr` adds its error output to `output`.
Result run_cli(const std::string& args, bool merge_stderr) {
  const std::string command = std::string(SELFSIM_CLI) + " " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  FILE* pipe = ::popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

}  // namespace

TEST(PerceptTreePluginKinds, ATreeUsesAKindFromAPlugin) {
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(config(R"(percepts:
  - kind: modality
    modality: other
    children:
      - {kind: pressure, name: firm, full: 20}
)"),
                  log, test_plugins());
  runtime.run();
  std::vector<Event> seen;
  for (const auto& e : log.events()) {
    if (e.type == "collection_seen") seen.push_back(e);
  }
  ASSERT_EQ(seen.size(), 3u);  // one datum per reading
  const std::array<double, 3> readings{5, 20, 40};
  const std::array<double, 3> matches{0.25, 1.0, 1.0};
  for (std::size_t i = 0; i < seen.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(seen[i].payload["sensor"], "pad");
    EXPECT_DOUBLE_EQ(seen[i].payload["matches"]["modality"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(seen[i].payload["matches"]["firm"].get<double>(), matches[i]);
    EXPECT_DOUBLE_EQ(seen[i].payload["values"]["pressure"].get<double>(), readings[i]);
  }
}

TEST(PerceptTreePluginKinds, AnUnknownKindNamesItsLocationAndTheNearestPluginKind) {
  EventLog log;
  Runtime runtime(
      config("percepts:\n  - kind: modality\n    modality: other\n    children:\n      - {kind: presure}\n"), log,
      test_plugins());
  try {
    runtime.prepare();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("tree.yaml:5:9"));
    EXPECT_THAT(e.what(), HasSubstr("unknown percept kind 'presure'; did you mean 'pressure'?"));
  }
}

TEST(PerceptTreePluginKinds, WithoutThePluginTheKindIsUnknown) {
  EventLog log;
  Config c = parse_config(std::string(R"(plugins: {load: [perception]}
components:
  - {name: perception, type: percept.tree, params: {tree: [{kind: pressure}]}}
)"),
                          "no_plugin.yaml");
  Runtime runtime(std::move(c), log, test_plugins());
  try {
    runtime.prepare();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown percept kind 'pressure'"));
  }
}

TEST(PerceptTreePluginKinds, PluginsCommandListsAndDescribesTheKind) {
  const Result json = run_cli("plugins --json --load " + test_plugin_file(), false);
  ASSERT_EQ(json.status, 0) << json.output;
  const nlohmann::json out = nlohmann::json::parse(json.output);
  const nlohmann::json* plugin = nullptr;
  for (const auto& p : out["plugins"]) {
    if (p["name"] == "perception_test_pressure") plugin = &p;
  }
  ASSERT_NE(plugin, nullptr) << json.output;
  ASSERT_EQ((*plugin)["percept_kinds"].size(), 1u);
  const auto& kind = (*plugin)["percept_kinds"][0];
  EXPECT_EQ(kind["kind"], "percept.pressure");
  EXPECT_EQ(kind["tree_kind"], "pressure");
  EXPECT_EQ(kind["summary"], "pad pressure over a full scale {full: newtons > 0, default 10}");
  EXPECT_EQ(kind["plugin"], "perception_test_pressure");
  bool core_has_colour = false;
  for (const auto& k : out["core_percept_kinds"]) core_has_colour = core_has_colour || k["kind"] == "percept.colour";
  EXPECT_TRUE(core_has_colour);

  const Result text = run_cli("plugins --load " + test_plugin_file(), true);
  EXPECT_EQ(text.status, 0) << text.output;
  EXPECT_THAT(text.output,
              HasSubstr("percept.pressure [percept kind, 'kind: pressure' in a percept.tree's tree] — pad pressure"));

  const Result describe = run_cli("plugins --describe percept.pressure --load " + test_plugin_file(), true);
  EXPECT_EQ(describe.status, 0) << describe.output;
  EXPECT_THAT(describe.output, HasSubstr("percept.pressure — pad pressure over a full scale {full: newtons > 0"));
  EXPECT_THAT(describe.output, HasSubstr("from plugin perception_test_pressure 1.0.0"));

  const Result near = run_cli("plugins --describe percept.presure --load " + test_plugin_file(), true);
  EXPECT_EQ(near.status, 1);
  EXPECT_THAT(near.output, HasSubstr("did you mean 'percept.pressure'?"));
}
