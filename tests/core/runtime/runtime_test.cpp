// The runtime: a config run end to end, deterministic event logs, hot-add off the tick
// thread (the tick thread never waits on a load), the watched folder, the control socket.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <filesystem>
#include <thread>

#include "../../support/files.hpp"
#include "selfsim/control/control_server.hpp"
#include "selfsim/runtime/runtime.hpp"

using ::testing::HasSubstr;
using namespace selfsim;
using test_support::read_text;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("selfsim_runtime_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string run_demo_to_jsonl(const fs::path& out, std::uint64_t seed) {
  EventLog log;
  log.write_jsonl(out.string());
  RuntimeOptions options;
  options.seed = seed;
  Runtime runtime(load_config(std::string(SELFSIM_SOURCE_DIR) + "/configs/demo.yaml"), log, options);
  runtime.run();
  log.flush();
  return read_text(out);
}

Config real_clock_config(const std::string& extra_components = "") {
  return parse_config(std::string(R"(plugins:
  search_paths: [)") + SELFSIM_TEST_PLUGIN_DIR +
                          R"(]
  load: [example]
scheduler: {rate_hz: 200, clock: real, duration_s: 0}
components:
  - {name: sine, type: sensor.example_sine}
)" + extra_components,
                      "hot.yaml");
}

// Runs the runtime on its own thread; stops and joins on destruction.
class Background {
 public:
  explicit Background(Runtime& runtime) : runtime_(runtime), thread_([this] { runtime_.run(); }) {}
  ~Background() {
    runtime_.request_stop();
    thread_.join();
  }
  void wait_for_ticks(std::uint64_t n) {
    while (runtime_.scheduler().ticks() < n) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }

 private:
  Runtime& runtime_;
  std::thread thread_;
};

}  // namespace

TEST(Runtime, SameConfigAndSeedGiveTheSameEventLogByteForByte) {
  auto dir = temp_dir("determinism");
  const std::string a = run_demo_to_jsonl(dir / "a.jsonl", 7);
  const std::string b = run_demo_to_jsonl(dir / "b.jsonl", 7);
  const std::string c = run_demo_to_jsonl(dir / "c.jsonl", 8);
  EXPECT_GT(std::count(a.begin(), a.end(), '\n'), 10);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);  // the seed reaches the components' noise
  EXPECT_THAT(a, HasSubstr(R"({"t":0.0,"type":"run_started","source":"runtime","payload":{"clock":"sim")"));
  EXPECT_THAT(a, HasSubstr(R"("type":"run_finished","source":"runtime","payload":{"reason":"duration","ticks":500}})"));
}

TEST(Runtime, HotLoadNeverMakesTheTickThreadWait) {
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(real_clock_config("  - {name: late, type: actions.fixture_late, await_plugin: true}\n"), log);
  runtime.prepare();
  Background running(runtime);
  running.wait_for_ticks(5);

  // The slow fixture sleeps 300 ms in its register function. At 200 Hz, ~60 ticks fit in that time.
  const std::uint64_t before = runtime.scheduler().ticks();
  const auto begin = std::chrono::steady_clock::now();
  PluginInfo info = runtime.hot_load("fixture_slow");
  const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  const std::uint64_t during = runtime.scheduler().ticks() - before;
  EXPECT_EQ(info.name, "fixture_slow");
  EXPECT_GE(load_s, 0.3);
  EXPECT_GE(during, 30u) << "the tick thread stalled while a plugin was loading";

  // The awaiting component joins at a boundary and ticks.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  bool ticking = false;
  while (!ticking && std::chrono::steady_clock::now() < deadline) {
    for (const auto& e : log.events()) ticking = ticking || e.type == "late_ticking";
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(ticking);
}

TEST(Runtime, HotLoadOfABrokenPluginLeavesTheRunningSystemAlone) {
  EventLog log;
  Runtime runtime(real_clock_config(), log);
  runtime.prepare();
  Background running(runtime);
  running.wait_for_ticks(2);
  const auto types = runtime.registry().type_names();
  EXPECT_THROW(runtime.hot_load("fixture_half_throws"), Error);
  EXPECT_EQ(runtime.registry().type_names(), types);
  const auto ticks = runtime.scheduler().ticks();
  running.wait_for_ticks(ticks + 3);  // still ticking
}

TEST(Runtime, WatchedFolderHotAddsANewPlugin) {
  auto dir = temp_dir("watch");
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(real_clock_config("  - {name: late, type: actions.fixture_late, await_plugin: true}\n"), log);
  runtime.prepare();
  runtime.watch_folder(dir.string(), 0.02);
  Background running(runtime);
  running.wait_for_ticks(2);
  // Copy aside, then rename in: the watcher never sees a half-written file.
  fs::copy_file(std::string(SELFSIM_TEST_PLUGIN_DIR) + "/selfsim_fixture_slow.so", dir / "incoming.tmp");
  fs::rename(dir / "incoming.tmp", dir / "selfsim_fixture_slow.so");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!runtime.registry().find("actions.fixture_late") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_NE(runtime.registry().find("actions.fixture_late"), nullptr);
}

Config timeline_config(const std::string& timeline) {
  return parse_config(std::string(R"(plugins:
  search_paths: [)") + SELFSIM_TEST_PLUGIN_DIR +
                          R"(]
  load: [example]
scheduler: {rate_hz: 100, clock: sim, duration_s: 1.0}
components:
  - {name: sine, type: sensor.example_sine}
  - {name: late, type: actions.fixture_late, await_plugin: true}
timeline:
)" + timeline,
                      "timeline.yaml");
}

std::vector<Event> events_of(const EventLog& log, const std::string& type) {
  std::vector<Event> out;
  for (const auto& e : log.events()) {
    if (e.type == type) out.push_back(e);
  }
  return out;
}

TEST(Runtime, ATimelineHotLoadsAPluginAtExactlyItsTickWithTheSimulatedClock) {
  // The plugin takes 300 ms to register; the simulated run waits for it at 0.5 s, every time.
  for (int run = 0; run < 2; ++run) {
    EventLog log;
    log.keep_in_memory();
    Runtime runtime(timeline_config("  - {at_s: 0.5, load: [fixture_slow]}\n"), log);
    EXPECT_EQ(runtime.run(), 100u);
    const auto ticking = events_of(log, "late_ticking");
    ASSERT_EQ(ticking.size(), 1u);
    EXPECT_EQ(ticking[0].payload["tick"], 50);
    const auto entries = events_of(log, "timeline_entry");
    ASSERT_EQ(entries.size(), 1u);
    EXPECT_DOUBLE_EQ(entries[0].t, 0.5);
    EXPECT_EQ(entries[0].payload["loaded"], nlohmann::json::array({"fixture_slow"}));
  }
}

TEST(Runtime, ATimelineAddsAComponentAtItsTick) {
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(
      timeline_config(
          "  - {at_s: 0.25, add: [{name: sine2, type: sensor.example_sine, params: {channel: signal2}}]}\n"),
      log);
  runtime.run();
  const auto joined = events_of(log, "component_joined");
  ASSERT_EQ(joined.size(), 1u);
  EXPECT_EQ(joined[0].payload["component"], "sine2");
  EXPECT_DOUBLE_EQ(joined[0].t, 0.25);
}

TEST(Runtime, ATimelineComponentThatCannotBeBuiltIsRejectedAndTheRunGoesOn) {
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(timeline_config("  - {at_s: 0.25, add: [{name: sine2, type: sensor.example_sine, "
                                  "params: {channel: signal2, no_such_param: 1}}]}\n"),
                  log);
  EXPECT_EQ(runtime.run(), 100u);
  const auto rejected = events_of(log, "component_rejected");
  ASSERT_EQ(rejected.size(), 1u);
  EXPECT_THAT(rejected[0].payload["error"].get<std::string>(), HasSubstr("no_such_param"));
}

TEST(Runtime, ATimelinePluginThatIsNotThereIsAProblemBeforeTheRun) {
  EventLog log;
  Runtime runtime(timeline_config("  - {at_s: 0.5, load: [no_such_plugin]}\n"), log);
  try {
    runtime.prepare();
    FAIL() << "a missing timeline plugin was accepted";
  } catch (const ValidationError& e) {
    EXPECT_THAT(e.what(), HasSubstr("timeline.yaml:9:"));
    EXPECT_THAT(e.what(), HasSubstr("no_such_plugin"));
  }
}

TEST(ControlServer, LoadAddStatusAndStopOverTheSocket) {
  auto dir = temp_dir("control");
  const std::string socket_path = (dir / "control.sock").string();
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(real_clock_config(), log);
  runtime.prepare();
  ControlServer control(runtime);
  control.listen(socket_path);
  std::thread running([&] { runtime.run(); });

  int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, socket_path.c_str(), sizeof(address.sun_path) - 1);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  auto ask = [&](const std::string& line) {
    std::string request = line + "\n";
    EXPECT_EQ(::write(fd, request.data(), request.size()), static_cast<ssize_t>(request.size()));
    std::string reply;
    char ch;
    while (::read(fd, &ch, 1) == 1 && ch != '\n') reply += ch;
    return reply;
  };
  EXPECT_THAT(ask("status"), HasSubstr("ok tick="));
  EXPECT_THAT(ask("load fixture_good"), HasSubstr("ok loaded fixture_good 2.1.0 sensor.fixture_counter"));
  EXPECT_THAT(ask("load fixture_wrong_abi"), HasSubstr("error plugin"));
  EXPECT_EQ(ask("add {name: counter, type: sensor.fixture_counter, params: {step: 2}}"), "ok added counter");
  EXPECT_THAT(ask("add {name: c2, type: sensor.fixture_counter, params: {step: 99}}"),
              HasSubstr("error control:1:57: parameter 'step'"));
  EXPECT_THAT(ask("frobnicate"), HasSubstr("error unknown command 'frobnicate'"));
  EXPECT_EQ(ask("stop"), "ok stopping");
  ::close(fd);
  running.join();
  bool joined = false;
  for (const auto& e : log.events())
    joined = joined || (e.type == "component_joined" && e.payload["component"] == "counter");
  EXPECT_TRUE(joined);
}

// `selfsim run --control -`: the stdin reader is the server's own thread, and the server's
// destructor ends and joins it even while it waits for a line that never comes. (It was a
// detached thread that outlived the server and the runtime: a use after free at exit.)
TEST(ControlServer, StdinReaderIsJoinedWhenTheServerIsDestroyedWhileItWaits) {
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const int saved_stdin = ::dup(STDIN_FILENO);
  ASSERT_GE(saved_stdin, 0);
  ASSERT_EQ(::dup2(pipe_fds[0], STDIN_FILENO), STDIN_FILENO);
  auto send = [&](const std::string& line) {
    EXPECT_EQ(::write(pipe_fds[1], line.data(), line.size()), static_cast<ssize_t>(line.size()));
  };

  EventLog log;
  Runtime runtime(real_clock_config(), log);
  runtime.prepare();
  auto control = std::make_unique<ControlServer>(runtime);
  control->read_stdin();
  send("stop\n");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!runtime.scheduler().stop_requested() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_TRUE(runtime.scheduler().stop_requested()) << "the stdin reader never ran 'stop'";
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the reader waits for the next line
  const auto begin = std::chrono::steady_clock::now();
  control.reset();  // with the write end still open
  const double destroy_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  EXPECT_LT(destroy_s, 2.0) << "the destructor waited for a line";

  // Nothing reads stdin once the server is gone: a line sent now stays in the pipe.
  send("status\n");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  int unread = -1;
  EXPECT_EQ(::ioctl(pipe_fds[0], FIONREAD, &unread), 0);
  EXPECT_EQ(unread, 7) << "a reader outlived its control server (and would use it after it was freed)";

  ::dup2(saved_stdin, STDIN_FILENO);
  ::close(saved_stdin);
  ::close(pipe_fds[0]);
  ::close(pipe_fds[1]);
}

TEST(Runtime, ComponentSeedsDifferByNameAndRunSeed) {
  EXPECT_NE(Runtime::component_seed(1, "a"), Runtime::component_seed(1, "b"));
  EXPECT_NE(Runtime::component_seed(1, "a"), Runtime::component_seed(2, "a"));
  EXPECT_EQ(Runtime::component_seed(5, "arm"), Runtime::component_seed(5, "arm"));
}
