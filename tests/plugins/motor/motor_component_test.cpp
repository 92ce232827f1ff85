// motor.pose_graph in whole runs: a play list naming something the pose graph does not
// have, or a missing pose graph, is refused before the first tick with a sentence naming
// it; each movement is reported when it starts (with its place in the pose view and the
// movement view) and when it ends.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "selfsim/runtime/runtime.hpp"

using namespace selfsim;
using ::testing::HasSubstr;

namespace {

const std::string kConfigs = std::string(SELFSIM_SOURCE_DIR) + "/configs";

std::string config_text(const std::string& motor_params) {
  return R"(
seed: 1
plugins: {load: [virtual_world, motor, collision_guard, virtual_robot]}
robot: {model: robots/leo/leo.urdf}
scheduler: {rate_hz: 100, clock: sim, duration_s: 4}
components:
  - {name: world, type: world.virtual, params: {file: worlds/buttons.yaml}}
  - {name: motor, type: motor.pose_graph, params: )" +
         motor_params + R"(}
  - {name: guard, type: guard.collision, params: {world: world}}
  - {name: robot, type: actuator.virtual_robot}
)";
}

std::string prepare_error(const std::string& text) {
  EventLog log;
  Runtime runtime(parse_config(text, kConfigs + "/motor_test.yaml"), log);
  try {
    runtime.prepare();
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST(MotorComponent, APlayListNamingAnUnknownMovementIsRefused) {
  EXPECT_THAT(prepare_error(config_text("{graph: robots/leo/posegraph.yaml, play: [wave, wavve]}")),
              HasSubstr("parameter play names 'wavve', which is neither a movement nor a pose"));
}

TEST(MotorComponent, AMissingPoseGraphIsRefused) {
  EXPECT_THAT(prepare_error(config_text("{graph: robots/leo/no_such_graph.yaml}")), HasSubstr("no_such_graph.yaml"));
}

TEST(MotorComponent, ReportsEachMovementWithItsPlaceInThePoseGraph) {
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(
      parse_config(config_text("{graph: robots/leo/posegraph.yaml, play: [nod, rest]}"), kConfigs + "/motor_test.yaml"),
      log);
  runtime.run();
  std::vector<std::string> seen;
  for (const auto& e : log.events()) {
    if (e.type == "movement_started") {
      seen.push_back("started " + e.payload["movement"].get<std::string>() + " toward " +
                     e.payload["position"]["to_pose"].get<std::string>());
    } else if (e.type == "movement_finished" || e.type == "movement_failed" || e.type == "repertoire_played") {
      seen.push_back(e.type + (e.payload.contains("movement") && e.payload["movement"].is_string()
                                   ? " " + e.payload["movement"].get<std::string>()
                                   : ""));
    }
  }
  EXPECT_THAT(seen, ::testing::ElementsAre("started nod toward nod_down", "movement_finished nod",
                                           "started rest toward rest", "movement_finished rest", "repertoire_played"));
}
