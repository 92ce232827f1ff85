// Issue 6 end to end: the virtual human plays configs/scenarios/buttons.yaml in the button
// world (pushes red off, slips off blue, presses green, presses the air, waves, points,
// smiles) while its suit's readings are recorded to BVH (record_bvh). The recording played
// back through sensor.bvh_file, and streamed over loopback TCP to sensor.bvh_stream, gives
// the live readings again: the same channels and every value within 1e-9, at the same
// ticks (file) or in order with none lost (stream). Then `selfsim bvh export` and
// `selfsim bvh info` on the command line, and what the live run's event log says the
// person did.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <regex>
#include <sstream>

#include "../../support/component_rig.hpp"
#include "../../support/events.hpp"
#include "../../support/files.hpp"
#include "../../support/mocap_probe.hpp"
#include "../../support/paced_line_server.hpp"
#include "selfsim/mocap/bvh.hpp"
#include "selfsim/runtime/runtime.hpp"

using namespace selfsim;
using test_support::CapturedFrame;
using test_support::of_type;
using test_support::read_text;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

const std::string kConfigs = std::string(SELFSIM_SOURCE_DIR) + "/configs";
const std::string kScenario = kConfigs + "/scenarios/buttons.yaml";
constexpr double kTolerance = 1e-9;

fs::path scratch(const std::string& name) { return test_support::scratch_dir("virtual_human_bvh") / name; }

// Removes this test program's scratch folder when it ends.
class ScratchCleanup final : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(test_support::scratch_dir("virtual_human_bvh"), ignored);
  }
};
[[maybe_unused]] ::testing::Environment* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

std::string quoted(const std::string& text) { return nlohmann::json(text).dump(); }

struct RunRecord {
  std::vector<CapturedFrame> frames;  // every MocapFrame percept.mocap_probe received
  std::vector<Event> events;
  std::uint64_t ticks = 0;
  std::string error;  // what the run was refused with, if it was
};

// Runs a config (YAML text, read as if it were configs/<file_name>) on the built plugins,
// with percept.mocap_probe registered.
RunRecord run_config(const std::string& yaml, const std::string& file_name) {
  auto capture = std::make_shared<test_support::FrameCapture>();
  EventLog log;
  log.keep_in_memory();
  RuntimeOptions options;
  options.extra_plugin_paths = {SELFSIM_PLUGIN_DIR};
  RunRecord out;
  try {
    Runtime runtime(parse_config(yaml, kConfigs + "/" + file_name), log, options);
    test_support::register_mocap_probe(runtime.registry(), capture);
    out.ticks = runtime.run();
    capture->forget_producer();
  } catch (const std::exception& e) {
    out.error = e.what();
    if (const auto* v = dynamic_cast<const ValidationError*>(&e)) {
      for (const auto& p : v->problems()) out.error += "\n" + p;
    }
  }
  out.frames = capture->frames();
  out.events = log.events();
  return out;
}

// What went wrong in a run: its refusal, or the errors of components that failed.
std::string failures(const RunRecord& run) {
  std::string text = run.error;
  for (const auto& e : of_type(run.events, "component_failed")) text += e.payload.value("error", "") + "\n";
  return text;
}

fs::path recording() { return scratch("rec.bvh"); }

// The person of buttons.yaml in its world, seeded, on the simulated clock at 100 Hz,
// recorded to rec.bvh. Named as `selfsim bvh export` names them, so it is the same run.
std::string live_config() {
  return "description: the virtual human's button scenario, recorded to BVH\n"
         "seed: 1\n"
         "plugins: {load: [virtual_world, virtual_human]}\n"
         "scheduler: {rate_hz: 100, clock: sim, duration_s: 600}\n"
         "components:\n"
         "  - {name: world, type: world.virtual, params: {file: worlds/buttons.yaml, robot: false}}\n"
         "  - name: human\n"
         "    type: sensor.virtual_human\n"
         "    params: {scenario: scenarios/buttons.yaml, world: world, stop_at_end: true, record_bvh: " +
         quoted(recording().string()) +
         "}\n"
         "  - {name: probe, type: percept.mocap_probe, params: {input: mocap}}\n";
}

// The live run, once per test program (each test needs it; ctest runs each in a process).
const RunRecord& live() {
  static const RunRecord run = run_config(live_config(), "virtual_human_bvh_live.yaml");
  return run;
}

bool is_position(const std::string& channel) { return channel.ends_with("position"); }

// Whether `other` is the reading `live` is: the same channel names, every value within
// kTolerance; else the first difference.
::testing::AssertionResult same_reading(const CapturedFrame& live_frame, const CapturedFrame& other) {
  if (!live_frame.channels || !other.channels) return ::testing::AssertionFailure() << "a frame has no channel names";
  if (*live_frame.channels != *other.channels) {
    std::string a, b;
    for (const auto& c : *live_frame.channels) a += c + " ";
    for (const auto& c : *other.channels) b += c + " ";
    return ::testing::AssertionFailure() << "the channels differ: live [" << a << "], played back [" << b << "]";
  }
  if (live_frame.values.size() != other.values.size()) {
    return ::testing::AssertionFailure() << live_frame.values.size() << " live values, " << other.values.size()
                                         << " played back";
  }
  for (std::size_t k = 0; k < live_frame.values.size(); ++k) {
    if (!(std::abs(live_frame.values[k] - other.values[k]) <= kTolerance)) {
      return ::testing::AssertionFailure() << std::setprecision(17) << (*live_frame.channels)[k] << ": live "
                                           << live_frame.values[k] << ", played back " << other.values[k];
    }
  }
  return ::testing::AssertionSuccess();
}

// Runs the selfsim command line; returns its exit status, with its stdout and stderr.
int cli(const std::string& args, std::string* out, std::string* err) {
  static int calls = 0;
  const std::string stem = "cli_" + std::to_string(++calls);
  const fs::path out_file = scratch(stem + ".out");
  const fs::path err_file = scratch(stem + ".err");
  const std::string command =
      "'" + std::string(SELFSIM_CLI) + "' " + args + " > '" + out_file.string() + "' 2> '" + err_file.string() + "'";
  const int status = std::system(command.c_str());
  *out = read_text(out_file);
  *err = read_text(err_file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string in_quotes(const fs::path& path) { return "'" + path.string() + "'"; }

// A payload field, null if the event has none (a const json's operator[] must not miss).
nlohmann::json field(const Event& e, const std::string& key) {
  return e.payload.contains(key) ? e.payload.at(key) : nlohmann::json();
}

}  // namespace

TEST(VirtualHumanBvh, TheLiveRunPublishesAReadingEveryTickAndRecordsEachInCentimetres) {
  const RunRecord& run = live();
  ASSERT_EQ(failures(run), "");
  // The scenario ended the run (stop_at_end), long before the 600 s limit.
  const auto stops = of_type(run.events, "run_stop_requested");
  ASSERT_EQ(stops.size(), 1u);
  EXPECT_EQ(stops[0].source, "human");
  EXPECT_LT(run.ticks, 60000u);
  EXPECT_TRUE(of_type(run.events, "mocap_dropped").empty());

  ASSERT_EQ(run.frames.size(), run.ticks);  // one suit reading per tick
  for (std::size_t i = 0; i < run.frames.size(); ++i) ASSERT_EQ(run.frames[i].tick, i) << "frame " << i;
  const auto& channels = *run.frames.front().channels;
  ASSERT_EQ(channels.size(), 30u);  // hips: 3 positions and 3 rotations, 8 joints of 3 rotations
  EXPECT_EQ(channels.front(), "hips.Xposition");

  const mocap::BvhClip clip = mocap::BvhClip::load(recording());
  EXPECT_EQ(clip.frame_time(), 0.01);
  EXPECT_EQ(clip.channel_count(), channels.size());
  ASSERT_EQ(clip.frame_count(), run.frames.size()) << "the recording should hold every live reading";
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    const auto values = clip.frame(f);
    for (std::size_t k = 0; k < channels.size(); ++k) {
      const double expected = run.frames[f].values[k] * (is_position(channels[k]) ? 100.0 : 1.0);
      ASSERT_NEAR(values[k], expected, kTolerance)
          << "frame " << f << ", " << channels[k] << (is_position(channels[k]) ? " (cm in the file, m live)" : "");
    }
  }
}

TEST(VirtualHumanBvh, TheRecordingPlayedThroughBvhFileGivesTheLiveReadingsAtTheSameTicks) {
  const RunRecord& run = live();
  ASSERT_EQ(failures(run), "");
  ASSERT_FALSE(run.frames.empty());
  const std::size_t n = run.frames.size();
  const std::string yaml =
      "description: the virtual human's recording played back\n"
      "seed: 1\n"
      "plugins: {load: [bvh]}\n"
      "scheduler: {rate_hz: 100, clock: sim, duration_s: " +
      nlohmann::json(static_cast<double>(n + 20) / 100.0).dump() +
      "}\n"
      "components:\n"
      "  - {name: suit, type: sensor.bvh_file, params: {file: " +
      quoted(recording().string()) +
      ", units: cm}}\n"
      "  - {name: probe, type: percept.mocap_probe, params: {input: mocap}}\n";
  const RunRecord played = run_config(yaml, "virtual_human_bvh_file.yaml");
  ASSERT_EQ(failures(played), "");
  EXPECT_EQ(played.ticks, n + 20);
  ASSERT_EQ(played.frames.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(played.frames[i].tick, run.frames[i].tick) << "frame " << i;
    ASSERT_TRUE(same_reading(run.frames[i], played.frames[i])) << "frame " << i;
  }
  const auto ended = of_type(played.events, "mocap_playback_ended");
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(field(ended[0], "frames"), n);
}

TEST(VirtualHumanBvh, TheRecordingStreamedOverLoopbackGivesTheLiveReadingsInOrderNoneLost) {
  const RunRecord& run = live();
  ASSERT_EQ(failures(run), "");
  ASSERT_FALSE(run.frames.empty());

  // The file as a motion-capture server streams it: the header, then one frame per line.
  std::istringstream text(read_text(recording()));
  std::string header, line;
  while (std::getline(text, line)) {
    header += line + "\n";
    if (line.starts_with("Frame Time:")) break;
  }
  std::vector<std::string> lines;
  while (std::getline(text, line)) {
    if (!line.empty()) lines.push_back(line);
  }
  ASSERT_EQ(lines.size(), run.frames.size());

  test_support::PacedLineServer server(header, lines, 100);
  test_support::ComponentRig rig(
      std::string(SELFSIM_PLUGIN_DIR) + "/selfsim_bvh.so", "sensor.bvh_stream",
      {{"port", server.port()}, {"units", "cm"}, {"reconnect_s", 0.05}, {"stale_after_s", 60.0}}, "suit");
  auto frames = rig.consume<mocap::MocapFrame>("mocap");
  rig.start();
  test_support::FrameCapture capture;
  // Liveness only: the server is paced by what arrives, so this is never what ends a pass.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(180);
  for (std::uint64_t i = 0; capture.frames().size() < lines.size() && std::chrono::steady_clock::now() < give_up; ++i) {
    rig.tick(i, 0.01);
    for (const auto& f : frames.events()) capture.add(i, f);
    server.acknowledge(capture.frames().size());
    if (frames.events().empty()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  rig.stop();
  capture.forget_producer();

  ASSERT_EQ(capture.frames().size(), lines.size()) << "the server sent " << server.sent() << " lines";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    ASSERT_TRUE(same_reading(run.frames[i], capture.frames()[i])) << "frame " << i;
  }
  EXPECT_EQ(server.connections(), 1);
  const auto events = rig.events();
  EXPECT_EQ(of_type(events, "mocap_stream_connected").size(), 1u);
  EXPECT_TRUE(of_type(events, "mocap_stream_dropped").empty());
  EXPECT_TRUE(of_type(events, "mocap_stream_disconnected").empty());
}

TEST(VirtualHumanBvh, BvhExportWritesTheScenarioThatBvhInfoReads) {
  const fs::path out = scratch("export.bvh");
  std::string output, errors;
  ASSERT_EQ(cli("bvh export " + in_quotes(kScenario) + " " + in_quotes(out), &output, &errors), 0) << output << errors;
  std::smatch said;
  ASSERT_TRUE(
      std::regex_search(output, said, std::regex(R"(9 joints, (\d+) frames at 100 Hz \(([0-9.]+) s, (\d+) ticks\))")))
      << output;
  const std::size_t ticks = std::stoul(said[3].str());
  EXPECT_EQ(std::stoul(said[1].str()), ticks);  // a frame every tick

  ASSERT_EQ(cli("bvh info " + in_quotes(out) + " --json", &output, &errors), 0) << output << errors;
  nlohmann::json info = nlohmann::json::parse(output, nullptr, false);
  ASSERT_FALSE(info.is_discarded()) << output;
  ASSERT_EQ(info["joints"].size(), 9u);
  std::map<std::string, std::string> orders;
  for (const auto& j : info["joints"]) orders[j["name"].get<std::string>()] = j["rotation_order"].get<std::string>();
  EXPECT_EQ(orders["right_shoulder"], "XZY");
  EXPECT_EQ(orders["right_elbow"], "XYZ");
  EXPECT_EQ(orders["hips"], "ZXY");
  EXPECT_EQ(info["channels"], 30);
  EXPECT_DOUBLE_EQ(info["frame_time_s"].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(info["frame_rate_hz"].get<double>(), 100.0);
  const auto frames = info["frames"].get<std::size_t>();
  EXPECT_EQ(frames, ticks);
  EXPECT_EQ(static_cast<std::size_t>(std::llround(info["duration_s"].get<double>() * 100.0)), frames);

  // The export is the live run of this test program (the same person, world, seed and
  // rate), so it is as long as the scenario is, and the same file.
  const RunRecord& run = live();
  ASSERT_EQ(failures(run), "");
  EXPECT_EQ(frames, run.ticks);
  EXPECT_TRUE(read_text(out) == read_text(recording())) << "bvh export and record_bvh wrote different files";
}

TEST(VirtualHumanBvh, BvhExportIsTheSameForTheSameSeedAndDiffersForAnother) {
  std::string output, errors;
  const fs::path a = scratch("seed5_a.bvh");
  const fs::path b = scratch("seed5_b.bvh");
  const fs::path c = scratch("seed6.bvh");
  ASSERT_EQ(cli("bvh export " + in_quotes(kScenario) + " " + in_quotes(a) + " --seed 5", &output, &errors), 0)
      << errors;
  ASSERT_EQ(cli("bvh export " + in_quotes(kScenario) + " " + in_quotes(b) + " --seed 5", &output, &errors), 0)
      << errors;
  ASSERT_EQ(cli("bvh export " + in_quotes(kScenario) + " " + in_quotes(c) + " --seed 6", &output, &errors), 0)
      << errors;
  const std::string first = read_text(a);
  ASSERT_FALSE(first.empty());
  EXPECT_TRUE(first == read_text(b)) << "two exports with --seed 5 differ";
  EXPECT_FALSE(first == read_text(c)) << "--seed 5 and --seed 6 wrote the same file";
}

TEST(VirtualHumanBvh, BvhExportRefusesAScenarioThatImitatesTheRobot) {
  const std::string scenario = kConfigs + "/scenarios/calibration_then_buttons.yaml";
  const fs::path out = scratch("imitate.bvh");
  std::string output, errors;
  EXPECT_NE(cli("bvh export " + in_quotes(scenario) + " " + in_quotes(out), &output, &errors), 0);
  EXPECT_THAT(errors, HasSubstr("calibration_then_buttons.yaml imitates the robot, which `bvh export` does not run"));
  EXPECT_THAT(errors, HasSubstr("record_bvh"));  // says how to record it instead
  EXPECT_FALSE(fs::exists(out));
}

TEST(VirtualHumanBvh, TheEventLogSaysTheHumanPressedRedAndGreenSlippedOffBlueAndEndedEveryStep) {
  const RunRecord& run = live();
  ASSERT_EQ(failures(run), "");

  struct Step {
    const char* motion;
    const char* object;
  };
  const std::vector<Step> steps = {{"press", "red"},  {"pause", ""}, {"press", "blue"}, {"press", "green"},
                                   {"press_air", ""}, {"wave", ""},  {"point", "blue"}, {"face", ""}};
  std::vector<Event> motions;
  for (const auto& e : run.events) {
    if (e.type == "human_motion_started" || e.type == "human_motion_ended") motions.push_back(e);
  }
  ASSERT_EQ(motions.size(), 2 * steps.size());
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const Event& started = motions[2 * k];
    const Event& ended = motions[2 * k + 1];
    EXPECT_EQ(started.type, "human_motion_started") << "step " << k;
    EXPECT_EQ(ended.type, "human_motion_ended") << "step " << k;
    for (const Event* e : {&started, &ended}) {
      EXPECT_EQ(e->source, "human");
      EXPECT_EQ(field(*e, "step"), k) << e->type;
      EXPECT_EQ(field(*e, "motion"), steps[k].motion) << e->type << " of step " << k;
      EXPECT_EQ(field(*e, "object"), steps[k].object) << e->type << " of step " << k;
    }
    EXPECT_LT(started.t, ended.t) << "step " << k;
    EXPECT_EQ(field(ended, "slipped"), k == 2) << "step " << k;  // only the press on blue slips
  }
  EXPECT_EQ(of_type(run.events, "human_scenario_finished").size(), 1u);

  // The person's hand toggled red (off) during step 0 and green (on) during step 3; blue,
  // slipped off, never toggled.
  const auto toggled = of_type(run.events, "button_toggled");
  ASSERT_EQ(toggled.size(), 2u);
  EXPECT_EQ(field(toggled[0], "button"), "red");
  EXPECT_EQ(field(toggled[0], "on"), false);
  EXPECT_EQ(field(toggled[0], "agent"), "human");
  EXPECT_EQ(field(toggled[1], "button"), "green");
  EXPECT_EQ(field(toggled[1], "on"), true);
  EXPECT_EQ(field(toggled[1], "agent"), "human");
  EXPECT_GE(toggled[0].t, motions[0].t);
  EXPECT_LE(toggled[0].t, motions[1].t);
  EXPECT_GE(toggled[1].t, motions[6].t);
  EXPECT_LE(toggled[1].t, motions[7].t);
}
