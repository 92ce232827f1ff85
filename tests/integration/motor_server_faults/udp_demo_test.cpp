// configs/motor_udp_demo.yaml against a separate `selfsim motor-server` process: the same
// motor path as configs/motor_demo.yaml with actuator.udp_motor in place of
// actuator.virtual_robot, on the real clock. The guard starts from the pose the server
// measured, every movement plays through the guard, the server applies the commands in
// order, and the virtual world, following the measured joints, sees red pushed off and
// blue turn on. The link key is made for the test (the demo's configs/motor_link.key is
// each user's own).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "../../support/events.hpp"
#include "../../support/files.hpp"
#include "selfsim/motor_system/udp_auth.hpp"
#include "selfsim/runtime/runtime.hpp"
#include "server_process.hpp"

using namespace selfsim;
using test_support::of_type;
using test_support::read_text;
namespace fs = std::filesystem;

namespace {

const std::string kSource = SELFSIM_SOURCE_DIR;

}  // namespace

TEST(MotorUdpDemo, DrivesASeparateMotorServerThroughTheGuard) {
  const fs::path dir = test_support::scratch_dir("motor_udp");
  const fs::path stats = dir / "stats.json";
  const fs::path key = dir / "motor_link.key";
  fs::remove(key);
  motor_system::udp::write_new_key_file(key.string());
  test_support::ServerProcess server({"--robot", kSource + "/configs/robots/leo/leo.urdf", "--start-pose",
                                      kSource + "/configs/robots/leo/posegraph.yaml", "--stats-json", stats.string(),
                                      "--key", key.string()});
  ASSERT_NE(server.port(), 0) << server.first_line();

  // The demo with the server's port, one movement of the repertoire, and time for the
  // Action System's two pushes.
  std::string config = read_text(kSource + "/configs/motor_udp_demo.yaml");
  config = std::regex_replace(config, std::regex("port: 9750"), "port: " + std::to_string(server.port()));
  config = std::regex_replace(config, std::regex("play: \\[[^\\]]*\\]"), "play: [nod]");
  config = std::regex_replace(config, std::regex("duration_s: 75"), "duration_s: 14");
  config = std::regex_replace(config, std::regex("(robots|worlds)/"), kSource + "/configs/$1/");
  ASSERT_NE(config.find("key: motor_link.key"), std::string::npos);
  config = std::regex_replace(config, std::regex("key: motor_link\\.key"), "key: " + key.string());
  std::ofstream(dir / "config.yaml") << config;

  EventLog log;
  log.keep_in_memory();
  {
    Runtime runtime(load_config((dir / "config.yaml").string()), log);
    runtime.run();
  }
  const auto events = log.events();
  EXPECT_EQ(server.terminate(), 0);

  ASSERT_EQ(of_type(events, "guard_started").size(), 1u);
  EXPECT_EQ(of_type(events, "guard_started")[0].payload["from"], "joint_state");
  EXPECT_THAT(of_type(events, "guard_rejected"), ::testing::IsEmpty());
  EXPECT_THAT(of_type(events, "movement_failed"), ::testing::IsEmpty());
  EXPECT_THAT(of_type(events, "udp_motor_refused_command"), ::testing::IsEmpty());
  std::vector<std::string> finished;
  for (const auto& e : of_type(events, "movement_finished")) finished.push_back(e.payload["movement"]);
  EXPECT_THAT(finished, ::testing::ElementsAre("nod", "push", "push"));
  std::vector<std::string> toggles;
  for (const auto& e : of_type(events, "button_toggled")) {
    toggles.push_back(e.payload["button"].get<std::string>() + (e.payload["on"].get<bool>() ? ":on" : ":off"));
  }
  EXPECT_THAT(toggles, ::testing::ElementsAre("red:off", "blue:on"));

  const nlohmann::json counters = nlohmann::json::parse(read_text(stats));
  EXPECT_GT(counters["applied"].get<int>(), 1000) << counters.dump();
  EXPECT_EQ(counters["stale"], 0) << counters.dump();
  EXPECT_EQ(counters["unauthenticated_total"], 0) << counters.dump();
  EXPECT_EQ(counters["rejected_total"], 0) << counters.dump();
  EXPECT_EQ(counters["sessions"], 1) << counters.dump();
  fs::remove_all(dir);
}
