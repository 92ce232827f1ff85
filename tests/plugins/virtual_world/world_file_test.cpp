// world.virtual's world files: objects that overlap, buttons that do not stand on the
// table, and a robot that starts inside something are refused naming both objects and
// where they are written; structural errors (unknown keys, wrong types, missing fields,
// non-positive sizes, unknown names) are refused with file:line:column.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <optional>
#include <tuple>

#include "harness.hpp"
#include "selfsim/segmentable_actions/world_view.hpp"

namespace selfsim::world_test {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

const std::string kTable = "table: {position: [0.50, 0.0, -0.02], size: [0.80, 1.20, 0.04]}\n";

// The error making a world from `text` gives ("" if none); the file is NAME.yaml.
std::string refusal(const std::string& name, const std::string& text, bool with_robot = false) {
  const fs::path file = write(name + ".yaml", text);
  try {
    WorldHarness h(file, with_robot ? pointer_urdf() : fs::path{});
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

std::string at(const std::string& name, int line, int column) {
  return (temp_dir() / (name + ".yaml")).string() + ":" + std::to_string(line) + ":" + std::to_string(column);
}

TEST(WorldFile, TheShippedButtonWorldLoads) {
  WorldHarness h(fs::path(SELFSIM_SOURCE_DIR) / "configs/worlds/buttons.yaml", {}, {{"world_view", true}});
  ASSERT_EQ(h.world->state().buttons.size(), 3u);
  // Which button locks which is the plugin's: its world view says it.
  auto view = h.services.find<segmentable_actions::WorldView>();
  ASSERT_NE(view, nullptr);
  EXPECT_EQ(view->find("blue")->relation("lock_of"), std::optional<ObjectRef>(ObjectRef{"red"}));
  EXPECT_EQ(view->find("red")->object_class, "lock");
  EXPECT_EQ(view->find("green")->object_class, "button");
  EXPECT_FALSE(view->find("green")->relation("lock_of").has_value());
  EXPECT_EQ(h.button("blue").color, "blue");
  EXPECT_TRUE(h.button("red").on);  // the task starts with blue locked
  EXPECT_TRUE(h.button("blue").locked);
  EXPECT_FALSE(h.button("green").on);
  EXPECT_DOUBLE_EQ(h.button("green").radius, 0.025);
  EXPECT_EQ(h.button("green").top, Eigen::Vector3d(0.36, -0.30, 0.03));
  EXPECT_EQ(h.world->state().human.size(), 3u);
}

TEST(WorldFile, TouchingObjectsAreFine) {
  // Buttons standing on the table and side by side, a hand lying on the table beside them.
  EXPECT_EQ(refusal("touching", kTable + R"(buttons:
  - {id: a, color: red, position: [0.30, 0.0, 0.0]}
  - {id: b, color: red, position: [0.35, 0.0, 0.0]}
human:
  - {name: hand, shape: box, size: [0.18, 0.09, 0.03], position: [0.60, 0.0, 0.015]}
)"),
            "");
}

TEST(WorldFile, ButtonsIntoButtonsAreRefusedNamingBoth) {
  const std::string message = refusal("overlap", kTable + R"(buttons:
  - {id: a, color: red, position: [0.30, 0.0, 0.0]}
  - {id: b, color: red, position: [0.32, 0.0, 0.0]}
)");
  EXPECT_THAT(message,
              HasSubstr(at("overlap", 3, 5) + ": button 'a' and button 'b' (" + at("overlap", 4, 5) + ") overlap by"));
}

TEST(WorldFile, AButtonSunkIntoTheTableIsRefused) {
  const std::string message = refusal("sunk", kTable + R"(buttons:
  - {id: a, color: red, position: [0.30, 0.0, -0.005]}
)");
  EXPECT_THAT(message,
              HasSubstr(at("sunk", 3, 5) + ": button 'a' sinks 5.0 mm into the table (" + at("sunk", 1, 8) + ")"));
}

TEST(WorldFile, AButtonOffTheTableIsRefused) {
  EXPECT_THAT(refusal("edge", kTable + R"(buttons:
  - {id: a, color: red, position: [0.89, 0.0, 0.0]}
)"),
              HasSubstr(at("edge", 3, 5) + ": button 'a' is off the table (" + at("edge", 1, 8) +
                        "): it reaches 15.0 mm past the table's edge"));
  EXPECT_THAT(refusal("floating", kTable + R"(buttons:
  - {id: a, color: red, position: [0.30, 0.0, 0.01]}
)"),
              HasSubstr(at("floating", 3, 5) + ": button 'a' floats 10.0 mm above the table"));
}

TEST(WorldFile, HumanPartsIntoTheTableOrAButtonAreRefused) {
  EXPECT_THAT(refusal("hand_in_table", kTable + R"(human:
  - {name: hand, shape: box, size: [0.18, 0.09, 0.03], position: [0.60, 0.0, 0.0]}
)"),
              HasSubstr(at("hand_in_table", 3, 5) + ": human part 'hand' reaches 15.0 mm into the table (" +
                        at("hand_in_table", 1, 8) + ")"));
  EXPECT_THAT(refusal("hand_in_button", kTable + R"(buttons:
  - {id: green, color: green, position: [0.36, -0.30, 0.0]}
human:
  - {name: hand, shape: box, size: [0.18, 0.09, 0.03], position: [0.36, -0.30, 0.035]}
)"),
              HasSubstr(at("hand_in_button", 5, 5) + ": human part 'hand' reaches 10.0 mm into button 'green' (" +
                        at("hand_in_button", 3, 5) + ")"));
}

TEST(WorldFile, ARobotStartingInsideAButtonIsRefused) {
  const std::string message = refusal("robot_inside", buttons_world(R"(robot:
  initial: {x: 0.36, y: -0.30, z: 0.02}
)"),
                                      true);
  EXPECT_THAT(message, HasSubstr(at("robot_inside", 12, 3) +
                                 ": at the robot's initial pose, link 'right_fingertip' of the robot reaches 10.0 mm "
                                 "into button 'green'"));
}

TEST(WorldFile, TheRobotsInitialJointsAreChecked) {
  EXPECT_THAT(refusal("joint_name", buttons_world("robot: {initial: {zz: 0.1}}\n"), true),
              HasSubstr(at("joint_name", 11, 19) + ": robot 'pointer' has no joint 'zz' (did you mean 'z'?)"));
  EXPECT_THAT(
      refusal("joint_limit", buttons_world("robot: {initial: {x: 3.0}}\n"), true),
      HasSubstr(at("joint_limit", 11, 19) + ": the initial position 3.000000 of joint 'x' is outside its limits"));
  // A robot that starts above the table, over the far half: fine.
  WorldHarness h(write("joints_ok.yaml", buttons_world("robot: {initial: {x: 0.6, z: 0.2}}\n")), pointer_urdf());
  EXPECT_EQ(h.world->state().robot_joints, Eigen::Vector3d(0.6, 0.0, 0.2));
}

TEST(WorldFile, UnknownKeysNameTheNearestKnownOne) {
  EXPECT_THAT(refusal("key", kTable + R"(buttons:
  - {id: a, color: red, position: [0.30, 0.0, 0.0], raduis: 0.02}
)"),
              HasSubstr(at("key", 3, 53) + ": unknown key 'raduis' in button 'a' (did you mean 'radius'?)"));
  EXPECT_THAT(refusal("top_key", kTable + "buttns: []\n"),
              HasSubstr(at("top_key", 2, 1) + ": unknown key 'buttns' in the world file (did you mean 'buttons'?)"));
}

TEST(WorldFile, WrongTypesMissingFieldsAndNonPositiveSizesAreRefused) {
  EXPECT_THAT(refusal("type", kTable + R"(buttons:
  - {id: a, color: red, position: [0.30, 0.0, 0.0], radius: big}
)"),
              HasSubstr(at("type", 3, 61) + ": 'radius' of button 'a' must be a number, not 'big'"));
  EXPECT_THAT(
      refusal("vector", kTable + R"(buttons:
  - {id: a, color: red, position: [0.30, 0.0]}
)"),
      HasSubstr(at("vector", 3, 35) + ": 'position' of button 'a' must be three numbers [x, y, z], not a list of 2"));
  EXPECT_THAT(refusal("missing", kTable + R"(buttons:
  - {id: a, color: red}
)"),
              HasSubstr(at("missing", 3, 5) + ": button 'a' has no 'position'"));
  EXPECT_THAT(refusal("radius", kTable + R"(buttons:
  - {id: a, color: red, position: [0.30, 0.0, 0.0], radius: 0}
)"),
              HasSubstr(at("radius", 3, 61) + ": 'radius' of button 'a' must be positive, not 0"));
  EXPECT_THAT(refusal("table_size", "table: {position: [0.5, 0, -0.02], size: [0.8, -1.2, 0.04]}\n"),
              HasSubstr(at("table_size", 1, 42) + ": 'size' of the table must be positive"));
  EXPECT_THAT(refusal("no_table", "buttons: []\n"), HasSubstr(": the world file has no 'table'"));
  EXPECT_THAT(refusal("depths", kTable + R"(buttons:
  - {id: a, color: red, position: [0.30, 0.0, 0.0], press_depth: 0.012}
)"),
              HasSubstr(at("depths", 3, 5) + ": button 'a': 'press_depth' (0.012) exceeds 'travel' (0.01)"));
  EXPECT_THAT(refusal("part", kTable + R"(human:
  - {name: hand, shape: cube, size: [0.1, 0.1, 0.1], position: [0.6, 0, 0.2]}
)"),
              HasSubstr(at("part", 3, 25) + ": unknown shape 'cube' of human part 'hand'"));
  EXPECT_THAT(refusal("part_key", kTable + R"(human:
  - {name: arm, shape: cylinder, radius: 0.03, length: 0.2, size: [1, 1, 1], position: [0.6, 0, 0.2]}
)"),
              HasSubstr(at("part_key", 3, 67) + ": 'size' does not apply to human part 'arm', a cylinder"));
}

TEST(WorldFile, LocksMustNameButtonsOfTheWorld) {
  EXPECT_THAT(refusal("lock", kTable + R"(buttons:
  - {id: blue, color: blue, position: [0.30, 0.0, 0.0], locked_by: rd}
  - {id: red, color: red, position: [0.30, 0.2, 0.0]}
)"),
              HasSubstr(at("lock", 3, 5) +
                        ": button 'blue' has locked_by 'rd', which is no button of this world (did you mean 'red'?)"));
  EXPECT_THAT(refusal("self_lock", kTable + R"(buttons:
  - {id: red, color: red, position: [0.30, 0.2, 0.0], locks: red}
)"),
              HasSubstr("button 'red' cannot lock itself"));
  EXPECT_THAT(refusal("duplicate", kTable + R"(buttons:
  - {id: red, color: red, position: [0.30, 0.2, 0.0]}
  - {id: red, color: red, position: [0.30, -0.2, 0.0]}
)"),
              HasSubstr(at("duplicate", 4, 5) + ": button id 'red' is also used at " + at("duplicate", 3, 5)));
}

TEST(WorldFile, ALockWrittenOnEitherSideLocksTheSameWay) {
  for (const auto& [name, blue, red] :
       {std::tuple{"lock_by", ", locked_by: red", ""}, std::tuple{"lock_locks", "", ", locks: blue"}}) {
    SCOPED_TRACE(name);
    const std::string text = kTable + "buttons:\n" + "  - {id: blue, color: blue, position: [0.30, 0.0, 0.0]" + blue +
                             "}\n" + "  - {id: red, color: red, position: [0.30, 0.2, 0.0], on: true" + red + "}\n";
    WorldHarness h(write(std::string(name) + ".yaml", text), {}, {{"world_view", true}});
    EXPECT_TRUE(h.button("blue").locked);  // red starts on
    auto view = h.services.find<segmentable_actions::WorldView>();
    ASSERT_NE(view, nullptr);
    EXPECT_EQ(view->find("red")->object_class, "lock");
    EXPECT_EQ(view->find("blue")->relation("lock_of"), std::optional<ObjectRef>(ObjectRef{"red"}));
    h.step();
    const auto ready = h.events.of("world_ready");
    ASSERT_EQ(ready.size(), 1u);
    EXPECT_EQ(ready[0].payload["buttons"][0]["locked_by"], "red");  // blue
    EXPECT_EQ(ready[0].payload["buttons"][1]["locks"], "blue");     // red
  }
}

TEST(WorldFile, NotYamlOrNoFileIsRefusedNamingTheFile) {
  EXPECT_THAT(refusal("syntax", "table: {position: [0.5, 0, -0.02]\n"),
              AllOf(HasSubstr((temp_dir() / "syntax.yaml").string() + ":"), HasSubstr("not valid YAML")));
  try {
    WorldHarness h(temp_dir() / "no_such_world.yaml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot open the world file " + (temp_dir() / "no_such_world.yaml").string()));
  }
}

TEST(WorldFile, AWorldWithoutHumanOrRobotHasNoParts) {
  WorldHarness h(write("bare.yaml", kTable));
  EXPECT_THAT(h.world->human_parts(), IsEmpty());
  EXPECT_THROW(h.world->set_robot_joints(Eigen::VectorXd::Zero(3)), world::WorldError);
  try {
    h.world->set_human_part("hand", Eigen::Isometry3d::Identity());
    FAIL() << "no error";
  } catch (const world::WorldError& e) {
    EXPECT_THAT(e.what(), HasSubstr("has no human"));
  }
  h.step(2);
  EXPECT_EQ(h.world->state().steps, 2u);
  EXPECT_EQ(h.world->obstacles().size(), 1u);
}

}  // namespace
}  // namespace selfsim::world_test
