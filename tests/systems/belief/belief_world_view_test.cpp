// BeliefWorldView over time and with task knowledge: the world at a past time from its
// history; classes and relations (lock_of, locks) from the task knowledge between belief
// ids, and a button's locked flag from its lock's lit; task knowledge files read, and
// their mistakes reported at file:line:column.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "selfsim/belief_system/belief_world_view.hpp"
#include "selfsim/belief_system/task_knowledge.hpp"

using namespace selfsim;
using namespace selfsim::belief_system;
using ::testing::HasSubstr;
namespace sa = selfsim::segmentable_actions;

namespace {

BeliefState belief(const std::string& id, const std::string& cls, const std::string& colour, std::optional<bool> lit,
                   Eigen::Vector3d p, double updated = 0.0) {
  BeliefState b;
  b.id = id;
  b.object_class = cls;
  b.colour_name = colour;
  b.lit = lit;
  b.position = p;
  b.updated_t = updated;
  return b;
}

BeliefSnapshot snapshot(double t, std::vector<BeliefState> beliefs) {
  BeliefSnapshot s;
  s.t = t;
  std::sort(beliefs.begin(), beliefs.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  s.beliefs = std::move(beliefs);
  return s;
}

const char* kButtons = R"(objects:
  red: {class: lock, locks: blue}
  blue: {class: button}
  green: {class: button}
)";

std::string ref(const sa::WorldObject& o, const char* name) {
  auto r = o.relation(name);
  return r ? r->id : "";
}

}  // namespace

TEST(BeliefWorldView, AnswersTheWorldAsItWasAtAPastTime) {
  BeliefWorldViewOptions o;
  o.history_s = 3.0;
  BeliefWorldView world(o);
  EXPECT_TRUE(world.keeps_history());
  // Before any update: a copy of now (empty).
  ASSERT_NE(world.at(0.0), nullptr);
  for (int k = 0; k <= 5; ++k) {
    const double t = k;
    BeliefState hand = belief("hand_1", "hand", "", std::nullopt, {0.8 - 0.1 * k, 0.1, 0.1});
    hand.agent = "human";
    world.update(snapshot(t, {belief("button_1", "button", "blue", k >= 3, {0.3, 0.1 * k, 0}), hand}));
  }
  ASSERT_TRUE(world.find("button_1")->flag("lit"));
  auto past = world.at(3.5);  // the update at 3
  ASSERT_NE(past, nullptr);
  ASSERT_NE(past->find("button_1"), nullptr);
  EXPECT_TRUE(past->find("button_1")->flag("lit"));
  EXPECT_DOUBLE_EQ(past->find("button_1")->position.y(), 0.3);
  ASSERT_TRUE(past->agent(sa::Agent::Human));
  EXPECT_NEAR(past->agent(sa::Agent::Human)->hand.x(), 0.5, 1e-12);
  auto before = world.at(2.99);  // the update at 2: not yet lit
  EXPECT_FALSE(before->find("button_1")->flag("lit"));
  EXPECT_DOUBLE_EQ(before->find("button_1")->position.y(), 0.2);
  // Older than the 3 s it keeps: the oldest kept, the update at 2.
  EXPECT_DOUBLE_EQ(world.at(0.0)->find("button_1")->position.y(), 0.2);
  EXPECT_EQ(world.history().size(), 4u);
  // A past view outlives the next updates.
  world.update(snapshot(6.0, {}));
  EXPECT_EQ(world.find("button_1"), nullptr);
  EXPECT_TRUE(past->find("button_1")->flag("lit"));
}

TEST(BeliefWorldView, GivesClassesNamesAndLocksFromTheTaskKnowledge) {
  BeliefWorldViewOptions o;
  o.task = std::make_shared<TaskKnowledge>(parse_task_knowledge(kButtons, "buttons.yaml"));
  BeliefWorldView world(o);
  // Vision calls every button "button" and the beliefs have ids of their own; the robot
  // was told which colour is which object, and calls them by the task's names.
  world.update(snapshot(0.0, {belief("button_1", "button", "red", true, {0.27, -0.06, 0}),
                              belief("button_2", "button", "blue", false, {0.34, -0.17, 0}),
                              belief("button_3", "button", "green", false, {0.36, -0.30, 0}),
                              belief("cup_1", "cup", "", std::nullopt, {0.5, 0, 0})}));
  const sa::WorldObject* red = world.find("red");
  const sa::WorldObject* blue = world.find("blue");
  const sa::WorldObject* green = world.find("green");
  ASSERT_TRUE(red && blue && green);
  EXPECT_EQ(world.find("button_1"), nullptr);
  EXPECT_EQ(std::get<std::string>(*red->property("belief")), "button_1");
  EXPECT_EQ(red->object_class, "lock");
  EXPECT_EQ(blue->object_class, "button");
  EXPECT_EQ(ref(*red, "locks"), "blue");
  EXPECT_EQ(ref(*blue, "lock_of"), "red");
  EXPECT_TRUE(blue->flag("locked"));  // its lock is lit
  EXPECT_FALSE(red->flag("locked"));
  ASSERT_NE(red->property("locked"), nullptr);
  EXPECT_FALSE(green->flag("locked"));
  ASSERT_NE(green->property("locked"), nullptr);
  EXPECT_FALSE(green->relation("lock_of"));
  EXPECT_EQ(std::get<std::string>(*blue->property("color")), "blue");
  EXPECT_EQ(world.find("cup_1")->object_class, "cup");  // not in the knowledge: as perceived
  EXPECT_EQ(world.find("cup_1")->property("locked"), nullptr);

  // The lock goes dark: the button is unlocked. A second blue belief, fresher, takes the
  // name; the older keeps its belief id.
  world.update(snapshot(1.0, {belief("button_1", "button", "red", false, {0.27, -0.06, 0}, 1.0),
                              belief("button_2", "button", "blue", false, {0.34, -0.17, 0}, 0.5),
                              belief("button_4", "button", "blue", false, {0.34, -0.16, 0}, 1.0)}));
  EXPECT_FALSE(world.find("blue")->flag("locked"));
  EXPECT_EQ(std::get<std::string>(*world.find("blue")->property("belief")), "button_4");
  EXPECT_EQ(ref(*world.find("red"), "locks"), "blue");
  EXPECT_EQ(ref(*world.find("button_2"), "lock_of"), "red");

  // No lock believed: the button has no lock_of and is not locked.
  world.update(snapshot(2.0, {belief("button_2", "button", "blue", false, {0.34, -0.17, 0})}));
  EXPECT_FALSE(world.find("blue")->relation("lock_of"));
  EXPECT_FALSE(world.find("blue")->flag("locked"));
}

TEST(BeliefWorldView, TheHumanGivenByOtherMeansReplacesTheHandBelief) {
  sa::AgentState human;
  human.base = Eigen::Vector3d(1.2, 0, 0);
  BeliefWorldView world(human);
  BeliefState hand = belief("hand_1", "hand", "", std::nullopt, {0.8, 0.1, 0.1});
  hand.agent = "human";
  sa::AgentState mapped = human;
  mapped.hand = Eigen::Vector3d(0.7, 0.2, 0.1);
  world.update(snapshot(0.0, {hand}), mapped);
  EXPECT_EQ(world.agent(sa::Agent::Human)->hand, Eigen::Vector3d(0.7, 0.2, 0.1));
  world.update(snapshot(0.1, {hand}));
  EXPECT_EQ(world.agent(sa::Agent::Human)->hand, Eigen::Vector3d(0.8, 0.1, 0.1));
  EXPECT_EQ(world.agent(sa::Agent::Human)->base, Eigen::Vector3d(1.2, 0, 0));
}

TEST(TaskKnowledge, ReadsClassesAndLocksOnBothEnds) {
  const TaskKnowledge k = parse_task_knowledge(R"(description: buttons
objects:
  red: {class: lock}
  blue: {class: button, locked_by: red}
  green: {class: button}
)",
                                               "k.yaml");
  ASSERT_EQ(k.objects.size(), 3u);
  EXPECT_EQ(k.objects[0].colour, "blue");  // ascending colour
  EXPECT_EQ(k.description, "buttons");
  ASSERT_NE(k.find("red"), nullptr);
  EXPECT_EQ(k.find("red")->object_class, "lock");
  EXPECT_EQ(k.find("red")->locks, "blue");
  EXPECT_EQ(k.find("blue")->locked_by, "red");
  EXPECT_EQ(k.find("green")->locks, "");
  EXPECT_EQ(k.find("yellow"), nullptr);
}

TEST(TaskKnowledge, TheButtonTaskFileReads) {
  const TaskKnowledge k = load_task_knowledge(std::string(SELFSIM_SOURCE_DIR) + "/configs/task/buttons.yaml");
  ASSERT_NE(k.find("blue"), nullptr);
  EXPECT_EQ(k.find("blue")->locked_by, "red");
  EXPECT_EQ(k.find("red")->object_class, "lock");
  EXPECT_EQ(k.find("green")->object_class, "button");
}

TEST(TaskKnowledge, SaysWhatIsWrongAtFileLineColumn) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("selfsim_task_knowledge_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << R"(objects:
  red: {class: lock, locks: blu}
  blue: {clas: button}
  green: {class: button, locked_by: green}
)";
  try {
    (void)load_task_knowledge(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.where().file, file.string());
    EXPECT_EQ(e.where().line, 3);
    EXPECT_EQ(e.where().column, 10);
    EXPECT_THAT(what, HasSubstr(file.string() + ":3:10: unknown key 'clas' in colour 'blue' (did you mean 'class'?)"));
    EXPECT_THAT(what, HasSubstr(file.string() + ":3:9: colour 'blue' has no 'class'"));
    EXPECT_THAT(
        what, HasSubstr(file.string() + ":2:29: 'locks' of colour 'red' names colour 'blu', which is not in 'objects' "
                                        "(did you mean 'blue'?)"));
    EXPECT_THAT(what, HasSubstr(file.string() + ":4:37: colour 'green' is locked by itself"));
  }
  std::filesystem::remove(file);

  // Not YAML, and a lock of two objects.
  try {
    (void)parse_task_knowledge("objects: {red: [1, 2", "bad.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bad.yaml:1:"));
  }
  try {
    (void)parse_task_knowledge(R"(objects:
  red: {class: lock, locks: blue}
  blue: {class: button}
  green: {class: button, locked_by: red}
)",
                               "two.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("two.yaml:4:37: colour 'red' would lock both 'blue' and 'green' (a lock locks one object)"));
  }
  EXPECT_THROW((void)load_task_knowledge("no_such_task.yaml"), InputError);
}

TEST(BeliefWorldView, ASlidingDoorIsCalledByItsToldNameAndIsOpenOnceItHasSlidFarEnough) {
  BeliefWorldViewOptions o;
  o.task = std::make_shared<TaskKnowledge>(parse_task_knowledge(R"(objects:
  yellow: {class: door, name: door, slides: {closed_at: [0.25, -0.26, 0.08], toward: [0, 2, 0], open_after: 0.06}}
)",
                                                                "door.yaml"));
  BeliefWorldView world(o);
  world.update(snapshot(0.0, {belief("door_1", "door", "yellow", std::nullopt, {0.25, -0.255, 0.08})}));
  const sa::WorldObject* door = world.find("door");
  ASSERT_NE(door, nullptr);
  EXPECT_EQ(world.find("yellow"), nullptr);
  EXPECT_EQ(door->object_class, "door");
  ASSERT_NE(door->property("open"), nullptr);
  EXPECT_FALSE(door->flag("open"));  // 5 mm from closed
  EXPECT_FALSE(door->flag("locked"));
  world.update(snapshot(1.0, {belief("door_1", "door", "yellow", std::nullopt, {0.25, -0.19, 0.08}, 1.0)}));
  EXPECT_TRUE(world.find("door")->flag("open"));  // 7 cm along +y
}

TEST(TaskKnowledge, ASlidingDoorsMistakesAreNamed) {
  try {
    (void)parse_task_knowledge(R"(objects:
  yellow: {class: door, name: red, slides: {closed_at: [0.25, -0.26], toward: [0, 0, 1]}}
  red: {class: lock}
)",
                               "door.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_THAT(what, HasSubstr("door.yaml:2:56: 'closed_at'"));
    EXPECT_THAT(what, HasSubstr("'toward' of 'slides' of colour 'yellow' must be a horizontal direction"));
    EXPECT_THAT(what, HasSubstr("'slides' of colour 'yellow' has no 'open_after'"));
    EXPECT_THAT(what, HasSubstr("colours 'yellow' and 'red' are both named 'red'"));
  }
}
