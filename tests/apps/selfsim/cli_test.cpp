// The `selfsim` command line as a user runs it: exit codes, messages, --events, --stats,
// SIGINT ending a real-clock run cleanly.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "run_cli.hpp"

using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

struct Result {
  int status;
  std::string output;  // stdout and stderr together
};

Result run(const std::string& args) {
  auto r = selfsim::cli_test::run_cli(args);
  return {r.status, std::move(r.text)};
}

std::string demo() { return std::string(SELFSIM_SOURCE_DIR) + "/configs/demo.yaml"; }

fs::path temp_dir(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("selfsim_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST(Cli, VersionNamesTheAbi) {
  Result r = run("version");
  EXPECT_EQ(r.status, 0);
  EXPECT_THAT(r.output, HasSubstr("selfsim 0."));
  EXPECT_THAT(r.output, HasSubstr("plugin ABI 4"));
}

TEST(Cli, PluginsListsTheExamplePluginWithParameters) {
  Result r = run("plugins");
  EXPECT_EQ(r.status, 0);
  EXPECT_THAT(r.output, HasSubstr("sensor.example_sine [sense]"));
  EXPECT_THAT(r.output, HasSubstr("hz (double), default 0.5, [0, 1000]"));
  Result json = run("plugins --json");
  EXPECT_EQ(json.status, 0);
  EXPECT_THAT(json.output, HasSubstr("\"type\": \"percept.example_threshold\""));
}

TEST(Cli, DescribeUnknownTypeSuggestsTheNearest) {
  Result r = run("plugins --describe percept.example_treshold");
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.output, HasSubstr("did you mean 'percept.example_threshold'?"));
  Result ok = run("plugins --describe percept.example_threshold");
  EXPECT_EQ(ok.status, 0);
  EXPECT_THAT(ok.output, HasSubstr("hysteresis (double), default 0.05, >= 0"));
}

TEST(Cli, ValidateAcceptsTheDemoAndRefusesABadConfig) {
  Result good = run("validate " + demo());
  EXPECT_EQ(good.status, 0) << good.output;
  EXPECT_THAT(good.output, HasSubstr(": ok (1 plugins, 3 components, 2 channels)"));

  auto dir = temp_dir("validate");
  std::ofstream(dir / "bad.yaml")
      << "plugins: {load: [example]}\ncomponents:\n  - {type: sensor.example_sine, params: {hz: -3}}\n";
  Result bad = run("validate " + (dir / "bad.yaml").string());
  EXPECT_EQ(bad.status, 1);
  EXPECT_THAT(bad.output, HasSubstr("bad.yaml:3:46: parameter 'hz' of component 'sensor.example_sine'"));
  EXPECT_THAT(bad.output, HasSubstr("1 problem found"));
}

TEST(Cli, ValidateRefusesAnActionLibraryWithoutAWorldViewProvider) {
  auto dir = temp_dir("validate_services");
  std::ofstream(dir / "no_world.yaml") << "plugins: {load: [actions_buttons]}\ncomponents:\n"
                                          "  - {name: buttons, type: actions.buttons}\n";
  Result r = run("validate " + (dir / "no_world.yaml").string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("no_world.yaml:3:5: component 'buttons' (actions.buttons) requires the service "
                                  "segmentable_actions::WorldView, which no component of this config provides "
                                  "(belief.system with world_view: true (the world as believed) or world.virtual with "
                                  "world_view: true (the simulator's ground truth) provides it)"));
  EXPECT_THAT(r.output, HasSubstr("requires the service segmentable_actions::MotionPort, which no component of this "
                                  "config provides (motor.pose_graph provides it)"));
  EXPECT_THAT(r.output, HasSubstr("2 problems found"));
}

TEST(Cli, RunWritesTheEventLogAndStats) {
  auto dir = temp_dir("run");
  const auto events = dir / "events.jsonl";
  Result r = run("run " + demo() + " --duration 2 --stats --events " + events.string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("threshold_crossed"));    // the transcript
  EXPECT_THAT(r.output, HasSubstr("sensor.example_sine"));  // the stats table
  EXPECT_THAT(r.output, HasSubstr("ticks 200 at 100.0 Hz (sim clock)"));
  std::ifstream in(events);
  std::string first;
  std::getline(in, first);
  EXPECT_THAT(first, HasSubstr(R"({"t":0.0,"type":"plugin_loaded","source":"runtime")"));
}

TEST(Cli, MotorPathFaultIsReportedAndTheRunFinishes) {
  auto dir = temp_dir("fault");
  std::ofstream(dir / "fault.yaml")
      << "plugins: {load: [example]}\nscheduler: {duration_s: 1}\ncomponents:\n"
         "  - {name: sine, type: sensor.example_sine}\n"
         "  - {name: thr, type: percept.example_threshold}\n"
         "  - {name: display, type: actuator.example_counter_display, params: {fail_at_s: 0.5}}\n";
  Result r = run("run " + (dir / "fault.yaml").string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("component_failed component=display"));
  EXPECT_THAT(r.output, HasSubstr("motor_hold"));
  EXPECT_THAT(r.output, HasSubstr("run_finished reason=duration ticks=100"));
}

TEST(Cli, SigintFinishesTheTickStopsAndExitsZero) {
  auto dir = temp_dir("sigint");
  const auto events = dir / "events.jsonl";
  pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::execl(SELFSIM_CLI, SELFSIM_CLI, "run", demo().c_str(), "--clock", "real", "--duration", "0", "-q", "--events",
            events.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait until it is running (the event log has its first line, which is flushed at once).
  bool started = false;
  for (int i = 0; i < 500 && !started; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::ifstream in(events);
    std::stringstream s;
    s << in.rdbuf();
    started = s.str().find("plugin_loaded") != std::string::npos;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ::kill(child, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::ifstream in(events);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_THAT(s.str(), HasSubstr(R"("type":"run_finished","source":"runtime","payload":{"reason":"stopped")"));
}
