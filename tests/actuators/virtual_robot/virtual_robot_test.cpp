// actuator.virtual_robot: it needs its world (the config is refused when the world it names
// is not in the run), publishes the world robot's initial joints when it starts (the pose the
// guard starts from), and applies each guarded command to the world's robot.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "selfsim/runtime/runtime.hpp"

using namespace selfsim;
using ::testing::HasSubstr;

namespace {

const std::string kConfigs = std::string(SELFSIM_SOURCE_DIR) + "/configs";

std::string config_text(const std::string& robot_params) {
  return R"(
seed: 1
plugins: {load: [virtual_world, motor, collision_guard, virtual_robot]}
robot: {model: robots/leo/leo.urdf}
scheduler: {rate_hz: 100, clock: sim, duration_s: 3}
components:
  - {name: room, type: world.virtual, params: {file: worlds/buttons.yaml}}
  - {name: motor, type: motor.pose_graph, params: {graph: robots/leo/posegraph.yaml, play: [nod]}}
  - {name: guard, type: guard.collision, params: {world: room}}
  - {name: robot, type: actuator.virtual_robot, params: )" +
         robot_params + "}\n";
}

}  // namespace

TEST(VirtualRobot, AWorldThatIsNotInTheRunIsAClearError) {
  EventLog log;
  Runtime runtime(parse_config(config_text("{}"), kConfigs + "/virtual_robot_test.yaml"), log);
  try {
    runtime.prepare();  // so `selfsim validate` says it too
    FAIL() << "a virtual robot without its world was accepted";
  } catch (const ValidationError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_THAT(e.problems()[0], HasSubstr("component 'robot' (actuator.virtual_robot) requires the service "
                                           "world::VirtualWorld 'world', which no component of this config provides "
                                           "(a world.virtual component named 'world' provides it; the run has one "
                                           "named 'room')"));
  }
}

TEST(VirtualRobot, StartsTheGuardAtTheWorldsPoseAndPlaysTheNod) {
  EventLog log;
  log.keep_in_memory();
  Runtime runtime(parse_config(config_text("{world: room}"), kConfigs + "/virtual_robot_test.yaml"), log);
  runtime.run();
  std::vector<std::string> types;
  for (const auto& e : log.events()) {
    if (e.type == "guard_started" || e.type == "movement_finished" || e.type == "guard_rejected" ||
        e.type == "component_failed") {
      types.push_back(e.type + (e.payload.contains("from") ? ":" + e.payload["from"].get<std::string>() : ""));
    }
  }
  EXPECT_THAT(types, ::testing::ElementsAre("guard_started:joint_state", "movement_finished"));
}
