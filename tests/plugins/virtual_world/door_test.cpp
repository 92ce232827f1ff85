// world.virtual's sliding doors: the door of the door trial beside the button task's
// buttons loads (with Leo, from the shipped world file's own text); the human's hand
// pushing into the panel's back slides it open by how far it reaches in, from its front
// back toward closed, clamped to [0, travel]; door_opened and door_closed come once each;
// the robot's fingertip pushes it alike, at any step size; pushed from both sides it
// stays; the state, world_ready, the obstacles and the world view follow it; and the
// world file's door errors are refused with file:line:column.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "harness.hpp"
#include "selfsim/segmentable_actions/world_view.hpp"

namespace selfsim::world_test {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// The door of the door trial: closed, its panel spans x [0.225, 0.275], y [-0.28, -0.24],
// z [0, 0.04]; it slides open along +y.
const std::string kDoor =
    "doors:\n"
    "  - {id: door, color: yellow, position: [0.25, -0.26, 0.0], size: [0.05, 0.04, 0.04], direction: [0, 1, 0],\n"
    "     travel: 0.12, open_at: 0.06}\n";
constexpr double kBack = -0.28;   // the closed panel's back face (y)
constexpr double kFront = -0.24;  // its front face (y)
// The human's hand (0.18 x 0.09 x 0.03) over the door, its underside 2 mm above the buttons'
// caps (so it never presses one) and 8 mm below the panel's top.
constexpr double kHandZ = 0.047;
constexpr double kHandHalfY = 0.045;

// Buttons, table and human of buttons_world() with the door, and `door_extra` added to the
// door's entry (", offset: 0.1").
std::string door_world(const std::string& door_extra = "", const std::string& extra = "") {
  std::string door = kDoor;
  if (!door_extra.empty()) door.insert(door.rfind('}'), door_extra);
  return buttons_world(door + extra);
}

Eigen::Isometry3d hand_at(double y) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.25, y, kHandZ);
  return pose;
}

struct Door : ::testing::Test {
  explicit Door(const std::string& door_extra = "")
      : h(write("door.yaml", door_world(door_extra)), {}, {{"world_view", true}}) {
    rest = h.world->state().human[0].pose;
  }

  const world::DoorState& door() const { return *h.world->state().door("door"); }
  // The hand's front face (toward +y) at `y`, from behind the door; applied at the next step.
  void hand_front_at(double y) {
    h.world->set_human_part("hand", hand_at(y - kHandHalfY));
    h.step();
  }
  // The hand's back face (toward -y) at `y`, in front of the door.
  void hand_back_at(double y) {
    h.world->set_human_part("hand", hand_at(y + kHandHalfY));
    h.step();
  }
  void hand_away() {
    h.world->set_human_part("hand", rest);
    h.step();
  }

  WorldHarness h;
  Eigen::Isometry3d rest;
};

struct OpenDoor : Door {
  OpenDoor() : Door(", offset: 0.1") {}
};

TEST_F(Door, AHandReachingIntoItsBackSlidesItOpenByAsMuch) {
  h.step();
  EXPECT_EQ(door().offset, 0.0);
  EXPECT_FALSE(door().open);
  EXPECT_EQ(door().position, Eigen::Vector3d(0.25, -0.26, 0.0));

  hand_front_at(kBack + 0.02);  // 2 cm into the panel, from behind
  EXPECT_NEAR(door().offset, 0.02, 1e-6);
  EXPECT_TRUE(door().position.isApprox(Eigen::Vector3d(0.25, -0.24, 0.0), 1e-5));
  EXPECT_FALSE(door().open);
  hand_front_at(kBack + 0.02);  // held there: touching the panel, it stays
  EXPECT_NEAR(door().offset, 0.02, 1e-6);

  hand_front_at(kBack + 0.05);
  EXPECT_NEAR(door().offset, 0.05, 1e-6);
  EXPECT_TRUE(h.events.of("door_opened").empty());
  hand_front_at(kBack + 0.07);
  EXPECT_NEAR(door().offset, 0.07, 1e-6);
  EXPECT_TRUE(door().open);
  hand_front_at(kBack + 0.09);
  hand_away();
  EXPECT_NEAR(door().offset, 0.09, 1e-6);  // left where it was pushed
  EXPECT_TRUE(door().open);

  const auto opened = h.events.of("door_opened");
  ASSERT_EQ(opened.size(), 1u);
  EXPECT_EQ(opened[0].payload["door"], "door");
  EXPECT_EQ(opened[0].payload["by"], "hand");
  EXPECT_EQ(opened[0].payload["agent"], "human");
  EXPECT_EQ(opened[0].source, "world");
  EXPECT_TRUE(h.events.of("door_closed").empty());
  EXPECT_TRUE(h.events.of("button_toggled").empty());  // the hand passed over the buttons' caps
}

TEST_F(Door, ItStopsAtItsTravel) {
  // Up to 6 cm past where the stopped panel's back face is (past 6.5 cm, the hand, 9 cm
  // long, would be nearer the panel's front than its back and push it from there).
  for (int cm = 1; cm <= 18; ++cm) hand_front_at(kBack + cm / 100.0);
  EXPECT_EQ(door().offset, 0.12);
  EXPECT_TRUE(door().position.isApprox(Eigen::Vector3d(0.25, -0.14, 0.0)));
  EXPECT_EQ(h.events.of("door_opened").size(), 1u);
}

TEST_F(OpenDoor, AHandReachingIntoItsFrontPushesItBackAndItStopsClosed) {
  h.step();
  EXPECT_DOUBLE_EQ(door().offset, 0.1);
  EXPECT_TRUE(door().open);  // as loaded: no event
  const double front = kFront + 0.1;

  hand_back_at(front - 0.03);
  EXPECT_NEAR(door().offset, 0.07, 1e-6);
  EXPECT_TRUE(door().open);
  hand_back_at(front - 0.05);
  EXPECT_NEAR(door().offset, 0.05, 1e-6);
  EXPECT_FALSE(door().open);
  hand_back_at(front - 0.08);
  hand_back_at(front - 0.11);  // past closed: it stops there
  EXPECT_EQ(door().offset, 0.0);
  EXPECT_EQ(door().position, door().closed_position);
  hand_away();
  EXPECT_EQ(door().offset, 0.0);

  EXPECT_TRUE(h.events.of("door_opened").empty());
  const auto closed = h.events.of("door_closed");
  ASSERT_EQ(closed.size(), 1u);
  EXPECT_EQ(closed[0].payload["door"], "door");
  EXPECT_EQ(closed[0].payload["by"], "hand");
  EXPECT_EQ(closed[0].payload["agent"], "human");
}

TEST_F(Door, OpeningAndClosingAreEachReportedOnce) {
  for (double reach : {0.03, 0.065, 0.08, 0.1}) hand_front_at(kBack + reach);  // opens at 0.065
  ASSERT_NEAR(door().offset, 0.1, 1e-6);
  hand_away();
  const double front = kFront + door().offset;
  for (double reach : {0.02, 0.05, 0.07}) hand_back_at(front - reach);  // closes at 0.05 (offset 0.05)
  hand_away();
  for (double reach : {0.01, 0.03}) hand_front_at(kBack + door().offset + reach);  // opens again
  std::vector<std::string> kinds;
  for (const auto& e : h.events.events) {
    if (e.type.rfind("door_", 0) == 0) kinds.push_back(e.type);
  }
  EXPECT_THAT(kinds, ElementsAre("door_opened", "door_closed", "door_opened"));
  EXPECT_NEAR(door().offset, 0.07, 1e-6);
}

TEST_F(Door, TheStateWorldReadyAndTheObstaclesFollowIt) {
  const auto before = h.world->obstacles();
  std::vector<std::string> names;
  for (const auto& o : before) names.push_back(o.name);
  EXPECT_THAT(names,
              ElementsAre("table", "blue", "green", "red", "door", "human_hand", "human_forearm", "human_upper_arm"));
  EXPECT_EQ(std::get<robot::Box>(before[4].shape).size, Eigen::Vector3d(0.05, 0.04, 0.04));
  EXPECT_TRUE(before[4].pose.translation().isApprox(Eigen::Vector3d(0.25, -0.26, 0.02)));
  EXPECT_DOUBLE_EQ(before[4].margin, 0.01);

  h.step();
  const auto ready = h.events.of("world_ready");
  ASSERT_EQ(ready.size(), 1u);
  const auto& d = ready[0].payload["doors"];
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0]["id"], "door");
  EXPECT_EQ(d[0]["color"], "yellow");
  EXPECT_EQ(d[0]["position"], nlohmann::json({0.25, -0.26, 0.0}));
  EXPECT_EQ(d[0]["size"], nlohmann::json({0.05, 0.04, 0.04}));
  EXPECT_EQ(d[0]["direction"], nlohmann::json({0.0, 1.0, 0.0}));
  EXPECT_EQ(d[0]["offset"], 0.0);
  EXPECT_EQ(d[0]["travel"], 0.12);
  EXPECT_EQ(d[0]["open_at"], 0.06);
  EXPECT_EQ(d[0]["open"], false);
  EXPECT_EQ(ready[0].payload["objects"][4]["name"], "door");

  hand_front_at(kBack + 0.03);
  const auto after = h.world->obstacles();
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < after.size(); ++i) EXPECT_EQ(after[i].name, before[i].name);
  EXPECT_TRUE(after[4].pose.translation().isApprox(Eigen::Vector3d(0.25, -0.23, 0.02), 1e-5));

  ASSERT_TRUE(h.state.has_value());
  const world::WorldState& s = *h.state.latest();
  ASSERT_EQ(s.doors.size(), 1u);
  EXPECT_EQ(s.doors[0].id, "door");
  EXPECT_EQ(s.doors[0].color, "yellow");
  EXPECT_NEAR(s.doors[0].offset, 0.03, 1e-6);
  EXPECT_EQ(s.doors[0].closed_position, Eigen::Vector3d(0.25, -0.26, 0.0));
  EXPECT_EQ(s.doors[0].direction, Eigen::Vector3d::UnitY());
  EXPECT_DOUBLE_EQ(s.doors[0].travel, 0.12);
  EXPECT_DOUBLE_EQ(s.doors[0].open_at, 0.06);
  EXPECT_TRUE(s.doors[0].top().isApprox(Eigen::Vector3d(0.25, -0.23, 0.04), 1e-5));
}

TEST_F(Door, TheWorldViewShowsItAsADoorWithItsOpenFlag) {
  namespace sa = segmentable_actions;
  auto view = h.services.find<sa::WorldView>();
  ASSERT_NE(view, nullptr);
  std::vector<std::string> ids;
  view->visit([&](const sa::WorldObject& o) { ids.push_back(o.id + ":" + o.object_class); });
  EXPECT_THAT(ids, ElementsAre("blue:button", "door:door", "green:button", "red:lock"));
  const sa::WorldObject* d = view->find("door");
  ASSERT_NE(d, nullptr);
  EXPECT_TRUE(d->position.isApprox(Eigen::Vector3d(0.25, -0.26, 0.04)));  // the panel's top face
  EXPECT_FALSE(d->flag("open"));
  EXPECT_FALSE(d->flag("locked"));
  EXPECT_EQ(std::get<std::string>(d->properties.at("color")), "yellow");
  EXPECT_EQ(view->find("blue")->relation("lock_of"), std::optional<ObjectRef>(ObjectRef{"red"}));

  hand_front_at(kBack + 0.04);
  hand_front_at(kBack + 0.08);
  EXPECT_TRUE(view->find("door")->flag("open"));
  EXPECT_TRUE(view->find("door")->position.isApprox(Eigen::Vector3d(0.25, -0.18, 0.04), 1e-5));
  EXPECT_FALSE(view->at(0.0)->find("door")->flag("open"));  // the history keeps it too
}

// The pointer robot (harness.hpp) beside the door: its fingertip, a 5 mm sphere whose lowest
// point is at the joints' (x, y, z), 1.5 cm above the table.
struct RobotDoor : ::testing::Test {
  RobotDoor() : h(write("robot_door.yaml", door_world()), pointer_urdf()) {}
  // The fingertip's front (toward +y) at y.
  void finger_front_at(double y) { h.finger_step(0.25, y - kFingerRadius, 0.015); }
  WorldHarness h;
};

TEST_F(RobotDoor, TheFingertipPushesItOpenAtAnyStepSize) {
  // From 2 cm behind the panel to 9 cm into where it was, in steps of 18 mm down to 1 mm.
  for (int steps : {6, 20, 110}) {
    SCOPED_TRACE(steps);
    WorldHarness w(write("robot_door.yaml", door_world()), pointer_urdf());
    for (int i = 0; i <= steps; ++i) {
      const double y = kBack - 0.02 + 0.11 * i / steps;
      w.finger_step(0.25, y - kFingerRadius, 0.015);
    }
    const world::DoorState& d = *w.world->state().door("door");
    EXPECT_NEAR(d.offset, 0.09, 1e-6);
    EXPECT_TRUE(d.open);
    const auto opened = w.events.of("door_opened");
    ASSERT_EQ(opened.size(), 1u);
    EXPECT_EQ(opened[0].payload["by"], "right_fingertip");
    EXPECT_EQ(opened[0].payload["agent"], "robot");
  }
}

TEST_F(RobotDoor, PushedFromBothSidesAtOnceItStays) {
  finger_front_at(kBack - 0.01);
  // The fingertip reaches 5 mm into the front, the hand 1 cm into the back, in one step.
  h.finger(0.25, kFront - 0.005 + kFingerRadius, 0.015);
  h.world->set_human_part("hand", hand_at(kBack + 0.01 - kHandHalfY));
  h.step();
  EXPECT_EQ(h.world->state().door("door")->offset, 0.0);
  h.step();
  EXPECT_EQ(h.world->state().door("door")->offset, 0.0);
  // The fingertip goes: the hand pushes it open by the centimetre it reaches in.
  h.finger_step(0.6, 0.0, 0.2);
  EXPECT_NEAR(h.world->state().door("door")->offset, 0.01, 1e-6);
}

TEST(DoorWorld, TheShippedDoorWorldLoadsWithLeo) {
  // configs/worlds/buttons_and_door.yaml: the table, the buttons, the human, Leo's initial
  // pose and the door beside the buttons.
  WorldHarness h(fs::path(SELFSIM_SOURCE_DIR) / "configs/worlds/buttons_and_door.yaml",
                 fs::path(SELFSIM_SOURCE_DIR) / "configs/robots/leo/leo.urdf", {{"world_view", true}});
  h.step(3);
  const world::DoorState* d = h.world->state().door("door");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->offset, 0.0);
  EXPECT_FALSE(d->open);
  EXPECT_EQ(d->top(), Eigen::Vector3d(0.25, -0.26, 0.05));
  EXPECT_TRUE(h.button("red").on);
  EXPECT_TRUE(h.events.of("door_opened").empty());
  EXPECT_TRUE(h.events.of("button_toggled").empty());
}

// The error making a world from `text` gives ("" if none); the file is NAME.yaml.
std::string refusal(const std::string& name, const std::string& text) {
  const fs::path file = write(name + ".yaml", text);
  try {
    WorldHarness h(file);
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

std::string at(const std::string& name, int line, int column) {
  return (temp_dir() / (name + ".yaml")).string() + ":" + std::to_string(line) + ":" + std::to_string(column);
}

const std::string kTable = "table: {position: [0.50, 0.0, -0.02], size: [0.80, 1.20, 0.04]}\n";

// A world of the table and one door `id` with its base at (x, y, z) and `fields` appended
// to its entry (line 3, column 5).
std::string one_door(double x, double y, const std::string& fields = "", double z = 0.0, const std::string& id = "d") {
  std::ostringstream s;
  s << kTable << "doors:\n  - {id: " << id << ", color: yellow, position: [" << x << ", " << y << ", " << z
    << "], size: [0.05, 0.04, 0.04]" << fields << "}\n";
  return s.str();
}

TEST(DoorFile, KeysTypesAndMissingFieldsAreRefusedWhereTheyAreWritten) {
  EXPECT_THAT(refusal("door_key", one_door(0.3, 0.0, ", diretion: [1, 0, 0]")),
              HasSubstr(at("door_key", 3, 77) + ": unknown key 'diretion' in door 'd' (did you mean 'direction'?)"));
  EXPECT_THAT(refusal("door_type", one_door(0.3, 0.0, ", travel: far")),
              HasSubstr(at("door_type", 3, 85) + ": 'travel' of door 'd' must be a number, not 'far'"));
  EXPECT_THAT(refusal("door_size", kTable + "doors:\n  - {id: d, color: yellow, position: [0.3, 0, 0]}\n"),
              HasSubstr(at("door_size", 3, 5) + ": door 'd' has no 'size'"));
  EXPECT_THAT(refusal("door_list", kTable + "doors: {id: d}\n"),
              HasSubstr(at("door_list", 2, 8) + ": 'doors' must be a list of doors"));
  EXPECT_THAT(refusal("door_zero", one_door(0.3, 0.0, ", travel: 0")),
              HasSubstr("'travel' of door 'd' must be positive, not 0"));
}

TEST(DoorFile, TheDirectionMustBeAHorizontalAxisAndTheSlideWithinTheTravel) {
  EXPECT_THAT(refusal("door_diagonal", one_door(0.3, 0.0, ", direction: [1, 1, 0]")),
              HasSubstr(at("door_diagonal", 3, 88) +
                        ": 'direction' of door 'd' must be along x or y ([1, 0, 0], [-1, 0, 0], [0, 1, 0] or "
                        "[0, -1, 0]), not [1, 1, 0]: for now a door's panel is a box along the world's axes"));
  EXPECT_THAT(refusal("door_up", one_door(0.3, 0.0, ", direction: [0, 0, 1]")),
              HasSubstr("'direction' of door 'd' must be horizontal and not zero ([dx, dy, 0]), not [0, 0, 1]"));
  EXPECT_THAT(refusal("door_open_at", one_door(0.3, 0.0, ", travel: 0.05, open_at: 0.06")),
              HasSubstr(at("door_open_at", 3, 5) + ": door 'd': 'open_at' (0.06) exceeds 'travel' (0.05)"));
  EXPECT_THAT(refusal("door_offset", one_door(0.3, 0.0, ", offset: 0.2")),
              HasSubstr(at("door_offset", 3, 5) + ": door 'd': 'offset' (0.2) exceeds 'travel' (0.12)"));
  // A direction of any length is made a unit vector.
  WorldHarness h(write("door_scaled.yaml", one_door(0.3, 0.0, ", direction: [-3, 0, 0]")));
  EXPECT_EQ(h.world->state().door("d")->direction, Eigen::Vector3d(-1, 0, 0));
}

TEST(DoorFile, OverItsWholeTravelItMustStayOnTheTableAndOutOfEverything) {
  // Near the table's edge (y = 0.6): closed it stands on it, but it slides 12 cm past y = 0.58.
  EXPECT_THAT(refusal("door_edge", one_door(0.3, 0.55)),
              HasSubstr(at("door_edge", 3, 5) + ": door 'd' over its travel is off the table (" +
                        at("door_edge", 1, 8) + "): it reaches 90.0 mm past the table's edge"));
  EXPECT_THAT(refusal("door_float", one_door(0.3, 0.0, "", 0.01)),
              HasSubstr(at("door_float", 3, 5) + ": door 'd' over its travel floats 10.0 mm above the table"));
  // Sliding toward +y from y = -0.40, it would run into the green button at y = -0.30.
  EXPECT_THAT(refusal("door_button", buttons_world("doors:\n  - {id: d, color: yellow, position: [0.36, -0.40, 0.0], "
                                                   "size: [0.05, 0.04, 0.04]}\n")),
              HasSubstr(at("door_button", 12, 5) + ": door 'd' over its travel reaches 30.0 mm into button 'green' (" +
                        at("door_button", 4, 5) + ")"));
  EXPECT_THAT(refusal("door_door", kTable + "doors:\n"
                                            "  - {id: a, color: yellow, position: [0.3, 0.0, 0.0], size: [0.05, 0.04, "
                                            "0.04]}\n"
                                            "  - {id: b, color: yellow, position: [0.3, 0.15, 0.0], size: [0.05, 0.04, "
                                            "0.04], direction: [0, -1, 0]}\n"),
              HasSubstr(at("door_door", 3, 5) + ": door 'a' over its travel and door 'b' over its travel (" +
                        at("door_door", 4, 5) + ") overlap by"));
  EXPECT_THAT(
      refusal("door_hand", one_door(0.3, 0.0) + "human:\n  - {name: hand, shape: sphere, radius: 0.02, position: "
                                                "[0.3, 0.1, 0.03]}\n"),
      HasSubstr(at("door_hand", 5, 5) + ": human part 'hand' reaches 30.0 mm into door 'd' over its travel (" +
                at("door_hand", 3, 5) + ")"));
  EXPECT_THAT(refusal("door_id", buttons_world("doors:\n  - {id: green, color: yellow, position: [0.6, 0.3, 0.0], "
                                               "size: [0.05, 0.04, 0.04]}\n")),
              HasSubstr(at("door_id", 12, 5) + ": door id 'green' is also used at " + at("door_id", 4, 5)));
  EXPECT_THAT(refusal("door_table", one_door(0.3, 0.0, "", 0.0, "table")), HasSubstr("door id 'table' is reserved"));
}

TEST(DoorFile, ARobotStartingInsideTheDoorIsRefused) {
  const std::string text = door_world("", "robot: {initial: {x: 0.25, y: -0.26, z: 0.02}}\n");
  const fs::path file = write("robot_in_door.yaml", text);
  try {
    WorldHarness h(file, pointer_urdf());
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(),
                HasSubstr(at("robot_in_door", 14, 8) +
                          ": at the robot's initial pose, link 'right_fingertip' of the robot reaches 20.0 mm into "
                          "door 'door' (" +
                          at("robot_in_door", 12, 5) + ")"));
  }
}

}  // namespace
}  // namespace selfsim::world_test
