// actions.door: the Door Open hierarchy alone and as a whole chain, the remapping from
// the door to its key, a chain nobody can finish, and the library hot-added into a
// running system joining the motion registry.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../harness.hpp"
#include "selfsim/runtime/runtime.hpp"

namespace selfsim::actions_test {
namespace {

using ::testing::ElementsAre;

struct Door : ::testing::Test {
  Door() {
    h.add("actions_door", "actions.door");
    h.world->add_door("door_1", "key_1", {1.0, 0, 0}, true);
    h.world->add_key("key_1", {0.4, 0.2, 0});
  }
  LibraryHarness h;
};

TEST_F(Door, DoorOpenRunsTheWholeChain) {
  const auto& report = h.run("door_open", {{"target", ref("door_1")}});
  ASSERT_EQ(report.state, sa::ActivationState::Succeeded) << report.message;
  EXPECT_THAT(h.world->motion_log(), ElementsAre("pick_up key_1", "unlock door_1", "open door_1"));
  EXPECT_EQ(std::get<ObjectRef>(h.world->requests()[1].parameters.at("key")), ref("key_1"));
  EXPECT_TRUE(h.world->object("door_1").flag("open"));
}

TEST_F(Door, EachPartAlone) {
  EXPECT_EQ(h.run("holding_key", {{"target", ref("key_1")}}).state, sa::ActivationState::Succeeded);
  EXPECT_THAT(h.world->motion_log(), ElementsAre("pick_up key_1"));
  EXPECT_EQ(h.run("door_unlocked", {{"target", ref("door_1")}}).state, sa::ActivationState::Succeeded);
  EXPECT_THAT(h.world->motion_log(), ElementsAre("pick_up key_1", "unlock door_1"));  // the key was held already
  EXPECT_EQ(h.run("door_open", {{"target", ref("door_1")}}).state, sa::ActivationState::Succeeded);
  EXPECT_EQ(h.world->motion_log().size(), 3u);
}

TEST_F(Door, ADoorWithoutAKeyInTheWorldFailsNamingTheChain) {
  h.world->remove("key_1");
  const auto& report = h.run("door_open", {{"target", ref("door_1")}});
  EXPECT_EQ(report.message,
            "activation of door_open(door_1) failed: open_door: precondition door_unlocked(door_1) could not be met: "
            "unlock_door: precondition holding_key(key_1) could not be met: pick_up_key: cannot finish: key_1 is not "
            "in the world");
  EXPECT_TRUE(h.world->requests().empty());
}

TEST_F(Door, AWrongKeyIsAMotionFailure) {
  h.world->add_key("key_2", {0.4, 0.3, 0});
  h.world->object("door_1").properties["key_of"] = Value{ref("key_2")};
  h.world->object("key_2").properties["held"] = Value{true};
  h.world->object("door_1").properties["key_of"] = Value{ref("key_2")};
  h.world->reject("unlock", "door_1", "guard rejected: the key would hit the frame");
  const auto& report = h.run("door_open", {{"target", ref("door_1")}});
  EXPECT_EQ(report.message,
            "activation of door_open(door_1) failed: open_door: precondition door_unlocked(door_1) could not be met: "
            "unlock_door: motion unlock on door_1 failed: guard rejected: the key would hit the frame");
}

TEST(DoorHotAdd, AHotAddedLibrarysSegmentsJoinTheMotionRegistry) {
  EventLog log;
  Runtime runtime(parse_config(R"(plugins: {load: [actions_buttons]}
scheduler: {rate_hz: 100, clock: sim, duration_s: 0.1}
components:
  - {name: buttons, type: actions.buttons}
  - {name: door, type: actions.door, await_plugin: true}
  - {name: world, type: world.action_test_world}
)",
                               "hot.yaml"),
                  log);
  register_test_world(runtime.registry(), std::make_shared<TestWorld>());
  runtime.prepare();
  auto system = runtime.services().find<sa::ActionSystemService>();
  ASSERT_NE(system, nullptr);
  EXPECT_THAT(system->repertoire().motions(), ElementsAre("push"));
  EXPECT_TRUE(system->repertoire().segments_performing("open").empty());
  runtime.hot_load("actions_door");
  EXPECT_THAT(system->repertoire().motions(), ElementsAre("open", "pick_up", "push", "unlock"));
  ASSERT_EQ(system->repertoire().segments_performing("open").size(), 1u);
  EXPECT_EQ(system->repertoire().segments_performing("open")[0]->name(), "open_door");
  EXPECT_THAT(system->repertoire().library_names(), ElementsAre("buttons", "door"));
  runtime.run();  // and the system still runs
}

}  // namespace
}  // namespace selfsim::actions_test
