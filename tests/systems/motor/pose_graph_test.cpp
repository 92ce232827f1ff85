// PoseGraph: reading small YAML graphs against a small test arm and Leo's repertoire;
// every kind of bad input is an InputError naming the thing at fault and its
// file:line:column; the semantics of rest, base, blended poses and the two views.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "../../support/small_arm.hpp"
#include "selfsim/motor_system/error.hpp"
#include "selfsim/motor_system/pose_graph.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::motor_system {
namespace {

using test_support::arm_q;
using test_support::small_arm;
using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

const robot::RobotModel& leo() {
  static const robot::RobotModel model =
      robot::RobotModel::load(std::filesystem::path(SELFSIM_SOURCE_DIR) / "configs/robots/leo/leo.urdf");
  return model;
}

// A graph that uses every feature: rest, base, a null pose, a blended pose, babbling, and
// four movements.
const char* const kGraph = R"(rest: home
poses:
  home: {elbow: 0.5}
  up: {shoulder: 1.0}
  up_open: {base: up, joints: {finger_l: 0.03}}
  forward: {shoulder: -0.5, elbow: 1.0}
  relaxed:
blended:
  aim:
    parameters: {a: [0, 1]}
    base: up
    examples:
      - {at: [0], joints: {elbow: 0.2}}
      - {at: [1], joints: {elbow: 1.2}}
babbling:
  arm: [up, forward]
held_out:
  arm: [up_open]
movements:
  lift:
    zone: arm
    doc: Lift the arm and open the gripper.
    contacts: [left_jaw]
    path: [up, {pose: up_open, duration: 0.5, hold: 1.0, interpolation: linear}, home]
  aim_at: {path: [{pose: aim, duration: 0.5}, home]}
  poke: {path: [forward, {pose: home, interpolation: smooth}]}
  raise: {path: [home, up]}
)";

PoseGraph graph(const std::string& yaml = kGraph) { return PoseGraph::parse(yaml, "test.yaml", *small_arm()); }

// The error a graph gives (fails the test if it gives none).
InputError error_of(const std::string& yaml, const robot::RobotModel& model = *small_arm()) {
  try {
    (void)PoseGraph::parse(yaml, "test.yaml", model);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << yaml;
  return InputError(SourceLocation{}, "none");
}

// The 1-based line and column of the first occurrence of `needle` in `text`.
SourceLocation location_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  SourceLocation where{"test.yaml", 1, 1};
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++where.line;
      where.column = 1;
    } else {
      ++where.column;
    }
  }
  return where;
}

// `yaml` gives an error at the first occurrence of `at` whose message contains every
// fragment.
void expect_error(const std::string& yaml, const std::string& at, const std::vector<std::string>& fragments,
                  const robot::RobotModel& model = *small_arm()) {
  const InputError e = error_of(yaml, model);
  const SourceLocation expected = location_of(yaml, at);
  EXPECT_EQ(e.where().file, "test.yaml");
  EXPECT_EQ(e.where().line, expected.line) << e.what();
  EXPECT_EQ(e.where().column, expected.column) << e.what();
  EXPECT_THAT(e.what(),
              HasSubstr("test.yaml:" + std::to_string(expected.line) + ":" + std::to_string(expected.column)));
  for (const auto& f : fragments) EXPECT_THAT(e.message(), HasSubstr(f));
}

Eigen::VectorXd config(const PoseGraph& g, const std::string& pose, const PoseParameters& p = {}) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(g.dof()));
  const std::string problem = g.configuration(*g.find_pose(pose), p, q);
  EXPECT_EQ(problem, "") << pose;
  return q;
}

std::size_t pose(const PoseGraph& g, const std::string& name) { return g.find_pose(name).value(); }
std::size_t movement(const PoseGraph& g, const std::string& name) { return g.find_movement(name).value(); }

// --- Reading -----------------------------------------------------------------------------

TEST(PoseGraph, ReadsPosesMovementsAndBabbling) {
  const PoseGraph g = graph();
  EXPECT_EQ(g.dof(), 4u);
  EXPECT_THAT(g.pose_names(), ElementsAre("home", "up", "up_open", "forward", "relaxed", "aim"));
  EXPECT_THAT(g.movement_names(), ElementsAre("lift", "aim_at", "poke", "raise"));
  EXPECT_EQ(g.rest(), pose(g, "home"));
  EXPECT_FALSE(g.find_pose("nowhere").has_value());
  EXPECT_FALSE(g.find_movement("home").has_value());

  const Movement& lift = g.movements()[movement(g, "lift")];
  EXPECT_EQ(lift.zone, "arm");
  EXPECT_EQ(lift.doc, "Lift the arm and open the gripper.");
  EXPECT_THAT(lift.contacts, ElementsAre("left_jaw"));
  EXPECT_THAT(lift.parameters, IsEmpty());
  ASSERT_EQ(lift.steps.size(), 3u);
  EXPECT_EQ(lift.steps[0].pose, pose(g, "up"));
  EXPECT_EQ(lift.steps[0].duration, 1.0);  // defaults
  EXPECT_EQ(lift.steps[0].hold, 0.0);
  EXPECT_EQ(lift.steps[0].interpolation, Interpolation::MinimumJerk);
  EXPECT_EQ(lift.steps[1].pose, pose(g, "up_open"));
  EXPECT_EQ(lift.steps[1].duration, 0.5);
  EXPECT_EQ(lift.steps[1].hold, 1.0);
  EXPECT_EQ(lift.steps[1].interpolation, Interpolation::Linear);
  EXPECT_EQ(g.movements()[movement(g, "poke")].steps[1].interpolation, Interpolation::Smooth);
  EXPECT_THAT(g.movements()[movement(g, "aim_at")].parameters, ElementsAre("a"));

  ASSERT_EQ(g.babbling().size(), 1u);
  EXPECT_THAT(g.babbling().at("arm"), ElementsAre(pose(g, "up"), pose(g, "forward")));
  EXPECT_EQ(g.poses()[pose(g, "up")].zone, "arm");
  ASSERT_EQ(g.held_out().size(), 1u);
  EXPECT_THAT(g.held_out().at("arm"), ElementsAre(pose(g, "up_open")));
  EXPECT_EQ(g.poses()[pose(g, "home")].zone, "");
  EXPECT_TRUE(g.poses()[pose(g, "aim")].blended());
  EXPECT_FALSE(g.poses()[pose(g, "up")].blended());
}

TEST(PoseGraph, JointsNotNamedKeepTheRestPosesValues) {
  const PoseGraph g = graph();
  EXPECT_EQ(config(g, "home"), arm_q(0.0, 0.5, 0.0, 0.0));  // the rest pose: neutral plus its own
  EXPECT_EQ(config(g, "up"), arm_q(1.0, 0.5, 0.0, 0.0));    // elbow from rest
  EXPECT_EQ(config(g, "forward"), arm_q(-0.5, 1.0, 0.0, 0.0));
  EXPECT_EQ(config(g, "relaxed"), config(g, "home"));  // an empty pose is the rest pose
}

TEST(PoseGraph, BaseStartsFromAnotherPose) {
  const PoseGraph g = graph();
  EXPECT_EQ(config(g, "up_open"), arm_q(1.0, 0.5, 0.0, 0.03));
  // A base may be declared after the pose that uses it, and bases chain.
  const PoseGraph chained = graph(R"(poses:
  rest: {elbow: 0.4}
  c: {base: b, joints: {wrist: 3.0}}
  b: {base: a, joints: {elbow: 2.0}}
  a: {shoulder: -1.0}
movements:
  m: {path: [c]}
)");
  EXPECT_EQ(config(chained, "c"), arm_q(-1.0, 2.0, 3.0, 0.0));  // the wrist spins: no position limits
  EXPECT_EQ(config(chained, "b"), arm_q(-1.0, 2.0, 0.0, 0.0));
  EXPECT_EQ(config(chained, "a"), arm_q(-1.0, 0.4, 0.0, 0.0));
  EXPECT_EQ(chained.rest(), pose(chained, "rest"));  // 'rest' is the default rest pose
}

TEST(PoseGraph, BlendedPoseTakesItsParameters) {
  const PoseGraph g = graph();
  EXPECT_TRUE(config(g, "aim", {{"a", 0.5}}).isApprox(arm_q(1.0, 0.7, 0.0, 0.0), 1e-12));  // shoulder from its base
  EXPECT_TRUE(config(g, "aim", {{"a", 0.0}}).isApprox(arm_q(1.0, 0.2, 0.0, 0.0), 1e-12));
  EXPECT_TRUE(config(g, "aim", {{"a", 1.0}, {"unused", 5.0}}).isApprox(arm_q(1.0, 1.2, 0.0, 0.0), 1e-12));
  // A fixed pose ignores parameters.
  EXPECT_EQ(config(g, "up", {{"a", 7.0}}), arm_q(1.0, 0.5, 0.0, 0.0));
}

TEST(PoseGraph, BlendedConfigurationWithMissingOrOutOfRangeParametersIsASentence) {
  const PoseGraph g = graph();
  Eigen::VectorXd q = Eigen::VectorXd::Constant(4, 9.0);
  EXPECT_EQ(g.configuration(pose(g, "aim"), {}, q), "blended pose 'aim' needs parameter 'a'");
  EXPECT_EQ(g.configuration(pose(g, "aim"), {{"b", 0.5}}, q), "blended pose 'aim' needs parameter 'a'");
  EXPECT_EQ(g.configuration(pose(g, "aim"), {{"a", 1.5}}, q), "aim: parameter a = 1.5 is outside [0, 1]");
  EXPECT_THAT(g.configuration(pose(g, "aim"), {{"a", std::nan("")}}, q),
              HasSubstr("parameter a = nan is outside [0, 1]"));
  EXPECT_EQ(q, Eigen::VectorXd::Constant(4, 9.0));  // untouched
}

// --- The two views -----------------------------------------------------------------------

TEST(PoseGraph, PoseViewJoinsConsecutivePosesAndTransitions) {
  const PoseGraph g = graph();
  const std::size_t home = pose(g, "home"), up = pose(g, "up"), up_open = pose(g, "up_open"),
                    forward = pose(g, "forward"), relaxed = pose(g, "relaxed"), aim = pose(g, "aim");
  // home: rest and the last pose of lift, aim_at and poke, so it leads into every
  // movement's first pose (up, aim, forward; home itself is raise's first).
  EXPECT_THAT(g.pose_successors(home), ElementsAre(up, forward, aim));
  // up: next in lift, and the last pose of raise.
  EXPECT_THAT(g.pose_successors(up), ElementsAre(home, up_open, forward, aim));
  EXPECT_THAT(g.pose_successors(up_open), ElementsAre(home));
  EXPECT_THAT(g.pose_successors(forward), ElementsAre(home));
  EXPECT_THAT(g.pose_successors(aim), ElementsAre(home));
  EXPECT_THAT(g.pose_successors(relaxed), IsEmpty());
  EXPECT_THROW((void)g.pose_successors(99), std::out_of_range);
}

TEST(PoseGraph, MovementViewAndMovementsThroughAPose) {
  const PoseGraph g = graph();
  const std::size_t lift = movement(g, "lift"), aim_at = movement(g, "aim_at"), poke = movement(g, "poke"),
                    raise = movement(g, "raise");
  // Every movement ends where a transition leads into every movement's start.
  for (std::size_t m = 0; m < g.movements().size(); ++m) {
    EXPECT_THAT(g.movement_successors(m), ElementsAre(lift, aim_at, poke, raise)) << g.movements()[m].name;
  }
  EXPECT_THAT(g.movements_through(pose(g, "home")), ElementsAre(lift, aim_at, poke, raise));
  EXPECT_THAT(g.movements_through(pose(g, "up")), ElementsAre(lift, raise));
  EXPECT_THAT(g.movements_through(pose(g, "up_open")), ElementsAre(lift));
  EXPECT_THAT(g.movements_through(pose(g, "forward")), ElementsAre(poke));
  EXPECT_THAT(g.movements_through(pose(g, "aim")), ElementsAre(aim_at));
  EXPECT_THAT(g.movements_through(pose(g, "relaxed")), IsEmpty());
}

TEST(PoseGraph, LoadsFromAFileAndSaysWhenItCannot) {
  const auto file = std::filesystem::temp_directory_path() / "selfsim_pose_graph_test.yaml";
  {
    std::ofstream out(file);
    out << kGraph;
  }
  const PoseGraph g = PoseGraph::load(file, *small_arm());
  EXPECT_EQ(g.poses().size(), 6u);
  std::filesystem::remove(file);
  try {
    (void)PoseGraph::load(file, *small_arm());
    FAIL() << "no error for a missing file";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("cannot read the pose graph file"), HasSubstr(file.string())));
  }
}

TEST(PoseGraph, ReadsLeosRepertoire) {
  const PoseGraph g =
      PoseGraph::load(std::filesystem::path(SELFSIM_SOURCE_DIR) / "configs/robots/leo/posegraph.yaml", leo());
  EXPECT_EQ(g.dof(), leo().dof());
  EXPECT_EQ(g.poses()[g.rest()].name, "rest");
  ASSERT_TRUE(g.find_pose("push_press").has_value());
  const Pose& press = g.poses()[pose(g, "push_press")];
  ASSERT_TRUE(press.blended());
  EXPECT_EQ(press.blend->examples().size(), 25u);
  EXPECT_THAT(g.movements()[movement(g, "push")].parameters, ElementsAre("x", "y"));
  EXPECT_THAT(g.movements()[movement(g, "push")].contacts,
              ElementsAre("right_index_finger_distal", "right_index_finger"));
  // Every pose is within the joint limits (the reader checks; a blend at an example too).
  for (const Pose& p : g.poses()) {
    if (p.blended()) continue;
    EXPECT_TRUE(leo().within_position_limits(p.configuration)) << p.name;
  }
}

// --- Bad input ---------------------------------------------------------------------------

TEST(PoseGraphErrors, UnknownJointSuggestsTheNearest) {
  const std::string yaml = "poses:\n  rest: {elbow: 0.5}\n  up: {sholder: 1.0}\nmovements:\n  m: {path: [up]}\n";
  expect_error(yaml, "sholder", {"pose 'up'", "unknown joint 'sholder'", "robot arm", "did you mean 'shoulder'?"});
  // A name far from every joint gets no suggestion.
  const std::string far = "poses:\n  rest: {teleport: 0.5}\nmovements:\n  m: {path: [rest]}\n";
  const InputError e = error_of(far);
  EXPECT_THAT(e.message(), HasSubstr("unknown joint 'teleport'"));
  EXPECT_THAT(e.message(), ::testing::Not(HasSubstr("did you mean")));
  // On Leo.
  expect_error("poses:\n  rest: {right_elbo: 0.5}\nmovements:\n  m: {path: [rest]}\n", "right_elbo",
               {"unknown joint 'right_elbo'", "robot leo", "did you mean 'right_elbow'?"}, leo());
}

TEST(PoseGraphErrors, MimicOrFixedJointDoesNotMoveOnItsOwn) {
  // finger_r follows finger_l: it is a joint of the robot, not an unknown one.
  expect_error("poses:\n  rest: {}\n  open: {finger_r: 0.02}\nmovements:\n  m: {path: [open]}\n", "finger_r",
               {"pose 'open'", "joint 'finger_r' does not move on its own (fixed or mimic)"});
  expect_error("poses:\n  rest: {tool_frame: 0.1}\nmovements:\n  m: {path: [rest]}\n", "tool_frame",
               {"pose 'rest'", "joint 'tool_frame' does not move on its own"});
  expect_error("poses:\n  rest: {right_index_distal: 0.3}\nmovements:\n  m: {path: [rest]}\n", "right_index_distal",
               {"joint 'right_index_distal' does not move on its own"}, leo());
  expect_error("poses:\n  rest: {right_fingertip_joint: 0.3}\nmovements:\n  m: {path: [rest]}\n",
               "right_fingertip_joint", {"joint 'right_fingertip_joint' does not move on its own"}, leo());
}

TEST(PoseGraphErrors, UnknownPoseInAPathSuggestsTheNearest) {
  const std::string yaml = std::string(kGraph) + "  broken: {path: [up, {pose: up_opn}]}\n";
  expect_error(yaml, "up_opn", {"unknown pose 'up_opn'", "did you mean 'up_open'?"});
  const std::string scalar = std::string(kGraph) + "  broken: {path: [home, forwrd]}\n";
  expect_error(scalar, "forwrd", {"unknown pose 'forwrd'", "did you mean 'forward'?"});
  expect_error("poses:\n  rest: {}\nmovements:\n  m: {path: [rest, {duration: 1}]}\n", "{duration",
               {"movement 'm', step 2 needs a 'pose'"});
}

TEST(PoseGraphErrors, UnknownBaseOrRestPose) {
  expect_error("poses:\n  rest: {}\n  a: {base: uup, joints: {elbow: 1}}\nmovements:\n  m: {path: [a]}\n", "uup",
               {"unknown pose 'uup'"});
  expect_error("rest: hme\nposes:\n  home: {}\nmovements:\n  m: {path: [home]}\n", "hme",
               {"unknown pose 'hme'", "did you mean 'home'?"});
  // No rest key and no pose called rest.
  const InputError e = error_of("poses:\n  home: {}\nmovements:\n  m: {path: [home]}\n");
  EXPECT_THAT(e.message(), HasSubstr("unknown pose 'rest'"));
}

TEST(PoseGraphErrors, BaseCycle) {
  expect_error(
      "poses:\n  rest: {}\n  a: {base: b, joints: {elbow: 1}}\n  b: {base: a, joints: {elbow: 2}}\n"
      "movements:\n  m: {path: [a]}\n",
      "a: {base", {"pose 'a' is its own base (a cycle of 'base')"});
  expect_error("poses:\n  rest: {}\n  self: {base: self, joints: {elbow: 1}}\nmovements:\n  m: {path: [self]}\n",
               "self:", {"pose 'self' is its own base"});
}

TEST(PoseGraphErrors, RestPoseWithABase) {
  // The other poses start from the rest pose, so it cannot start from one of them.
  expect_error(
      "poses:\n  rest: {base: ready, joints: {elbow: 1}}\n  ready: {shoulder: 0.5}\nmovements:\n"
      "  m: {path: [ready]}\n",
      "ready,", {"rest pose 'rest'", "base"});
}

TEST(PoseGraphErrors, MovementWithNoPathOrAnEmptyOne) {
  expect_error("poses:\n  rest: {}\nmovements:\n  m: {zone: arm}\n", "{zone", {"movement 'm' has no path"});
  expect_error("poses:\n  rest: {}\nmovements:\n  m: {path: []}\n", "[]", {"movement 'm' has no path"});
  expect_error("poses:\n  rest: {}\nmovements:\n  m: {path: rest}\n", "rest}", {"movement 'm' has no path"});
  expect_error("poses:\n  rest: {}\nmovements:\n  m:\n", "m:", {"movement 'm' must be a mapping with a 'path'"});
  expect_error("poses:\n  rest: {}\nmovements: {}\n", "poses", {"needs a 'movements' mapping"});
  expect_error("poses:\n  rest: {}\n", "poses", {"needs a 'movements' mapping"});
  expect_error("movements:\n  m: {path: [rest]}\n", "movements", {"needs a 'poses' mapping"});
}

TEST(PoseGraphErrors, ValueOutsideTheJointsLimits) {
  expect_error("poses:\n  rest: {}\n  bent: {elbow: 2.6}\nmovements:\n  m: {path: [bent]}\n", "2.6",
               {"pose 'bent'", "elbow = 2.6 is outside its limits [0, 2.5]"});
  expect_error("poses:\n  rest: {}\n  bent: {elbow: -0.01}\nmovements:\n  m: {path: [bent]}\n", "-0.01",
               {"elbow = -0.01 is outside its limits [0, 2.5]"});
  expect_error("poses:\n  rest: {}\n  bent: {elbow: .nan}\nmovements:\n  m: {path: [bent]}\n", ".nan",
               {"pose 'bent': elbow must be a finite number"});
  expect_error("poses:\n  rest: {}\n  bent: {elbow: lots}\nmovements:\n  m: {path: [bent]}\n", "lots",
               {"elbow must be a finite number"});
  // In a blend example too.
  expect_error(
      "poses:\n  rest: {}\nblended:\n  b:\n    parameters: {a: [0, 1]}\n    examples:\n"
      "      - {at: [0], joints: {elbow: 0.1}}\n      - {at: [1], joints: {elbow: 3.0}}\n"
      "movements:\n  m: {path: [b]}\n",
      "3.0", {"blended pose 'b', example 2", "elbow = 3 is outside its limits [0, 2.5]"});
}

TEST(PoseGraphErrors, BlendExampleOutsideItsRange) {
  const std::string yaml =
      "poses:\n  rest: {}\nblended:\n  b:\n    parameters: {a: [0, 1]}\n    examples:\n"
      "      - {at: [0], joints: {elbow: 0.1}}\n      - {at: [1.5], joints: {elbow: 1.0}}\n"
      "movements:\n  m: {path: [b]}\n";
  expect_error(yaml, "1.5", {"blended pose 'b', example 2: a is outside its range"});
}

TEST(PoseGraphErrors, BlendThatCannotBlend) {
  const std::string head = "poses:\n  rest: {}\nblended:\n  b:\n";
  const std::string tail = "movements:\n  m: {path: [b]}\n";
  expect_error(head + "    parameters: {a: [1, 0]}\n    examples: [{at: [0.5], joints: {}}]\n" + tail, "[1, 0]",
               {"blended pose 'b': the range of 'a' is empty"});
  expect_error(head + "    parameters: {a: [0, 1]}\n    examples: [{at: [0.5], joints: {elbow: 1}}]\n" + tail,
               "parameters", {"blended pose 'b' has 1 examples; 1 parameters need at least 2"});
  expect_error(
      head + "    parameters: {a: [0, 1]}\n    examples: [{at: [0.5], joints: {}}, {at: [0.5], joints: {}}]\n" + tail,
      "parameters", {"examples 1 and 2 are at the same parameters"});
  expect_error(head +
                   "    parameters: {a: [0, 1], c: [0, 1]}\n    examples: [{at: [0, 0], joints: {}}, "
                   "{at: [0.5, 0.5], joints: {}}, {at: [1, 1], joints: {}}]\n" +
                   tail,
               "parameters", {"lie on a line"});
  expect_error(head + "    parameters: {a: [0, 1]}\n    examples: [{at: [0, 1], joints: {}}]\n" + tail, "{at",
               {"blended pose 'b', example 1: 'at' must list 1 parameter values"});
  expect_error(head + "    parameters: {a: [0, 1]}\n" + tail, "parameters",
               {"blended pose 'b' needs a list of 'examples'"});
  expect_error(head + "    examples: [{at: [0], joints: {}}]\n" + tail, "examples",
               {"blended pose 'b' needs 'parameters'"});
  expect_error(head + "    parameters: {a: [0, 1]}\n    examples: [{at: [0]}]\n" + tail, "{at",
               {"blended pose 'b', example 1 needs 'joints'"});
  expect_error(head + "    parameters: {a: 1}\n    examples: [{at: [0], joints: {}}]\n" + tail, "1}",
               {"the range of 'a' must be [lower, upper]"});
}

TEST(PoseGraphErrors, MalformedYaml) {
  const std::string yaml = "poses:\n  rest: {elbow: 0.5\nmovements:\n  m: {path: [rest]}\n";
  const InputError e = error_of(yaml);
  EXPECT_EQ(e.where().file, "test.yaml");
  EXPECT_GT(e.where().line, 0);
  EXPECT_GT(e.where().column, 0);
  EXPECT_THAT(e.message(), HasSubstr("malformed YAML"));
  EXPECT_THAT(e.what(), HasSubstr("test.yaml:" + std::to_string(e.where().line) + ":"));
  expect_error("- just\n- a list\n", "- just", {"must be a mapping with poses and movements"});
  expect_error("poses: [rest]\nmovements:\n  m: {path: [rest]}\n", "poses", {"needs a 'poses' mapping"});
}

TEST(PoseGraphErrors, UnknownKeysSuggestTheNearest) {
  expect_error("poses:\n  rest: {}\nmovement:\n  m: {path: [rest]}\n",
               "movement:", {"unknown key 'movement' in the pose graph", "did you mean 'movements'?"});
  expect_error("poses:\n  rest: {}\nmovements:\n  m: {path: [rest], contact: [hand]}\n",
               "contact:", {"unknown key 'contact' in movement 'm'", "did you mean 'contacts'?"});
  expect_error("poses:\n  rest: {}\nmovements:\n  m: {path: [{pose: rest, hld: 1}]}\n", "hld",
               {"unknown key 'hld' in movement 'm', step 1", "did you mean 'hold'?"});
  expect_error("poses:\n  rest: {}\n  a: {base: rest, joint: {elbow: 1}}\nmovements:\n  m: {path: [a]}\n",
               "joint:", {"unknown key 'joint' in pose 'a'", "did you mean 'joints'?"});
  expect_error("poses:\n  rest: {}\nblended:\n  b:\n    parameter: {a: [0, 1]}\nmovements:\n  m: {path: [rest]}\n",
               "parameter:", {"unknown key 'parameter' in blended pose 'b'", "did you mean 'parameters'?"});
  expect_error("poses:\n  rest: {}\nmovements:\n  m: {path: [rest], contacts: [hnd]}\n", "hnd",
               {"movement 'm': unknown link 'hnd' in contacts", "did you mean 'hand'?"});
}

TEST(PoseGraphErrors, EveryMistakeOfTheFileIsReportedAtOnce) {
  // Two independent mistakes (a pose's joint, a movement's step): one error holds both,
  // each on its own line with its file:line:column; where() is the first.
  const std::string yaml = "poses:\n  rest: {}\n  up: {sholder: 1.0}\nmovements:\n  m: {path: [{pose: up, hld: 1}]}\n";
  const InputError e = error_of(yaml);
  const SourceLocation joint = location_of(yaml, "sholder");
  const SourceLocation key = location_of(yaml, "hld");
  EXPECT_EQ(e.where().line, joint.line);
  EXPECT_EQ(e.where().column, joint.column);
  EXPECT_EQ(std::string(e.what()),
            joint.str() + ": pose 'up': unknown joint 'sholder' (robot arm) (did you mean 'shoulder'?)\n" + key.str() +
                ": unknown key 'hld' in movement 'm', step 1 (did you mean 'hold'?)");
}

TEST(PoseGraphErrors, DurationMustBePositive) {
  expect_error("poses:\n  rest: {}\nmovements:\n  m: {path: [{pose: rest, duration: 0}]}\n", "0}",
               {"movement 'm', step 1: duration must be positive"});
  expect_error("poses:\n  rest: {}\nmovements:\n  m: {path: [rest, {pose: rest, duration: -0.5}]}\n", "-0.5",
               {"movement 'm', step 2: duration must be positive"});
  expect_error("poses:\n  rest: {}\nmovements:\n  m: {path: [{pose: rest, hold: -1}]}\n", "-1",
               {"movement 'm', step 1: hold must not be negative"});
  expect_error("poses:\n  rest: {}\nmovements:\n  m: {path: [{pose: rest, duration: .inf}]}\n", ".inf",
               {"duration must be a finite number"});
}

TEST(PoseGraphErrors, UnknownInterpolation) {
  expect_error("poses:\n  rest: {}\nmovements:\n  m: {path: [{pose: rest, interpolation: cubic}]}\n", "cubic",
               {"movement 'm', step 1: unknown interpolation 'cubic' (minimum_jerk, smooth or linear)"});
}

TEST(PoseGraphErrors, DefinedTwice) {
  expect_error(
      "poses:\n  rest: {}\n  a: {elbow: 1}\nblended:\n  a:\n    parameters: {p: [0, 1]}\n"
      "    examples: [{at: [0], joints: {}}, {at: [1], joints: {}}]\nmovements:\n  m: {path: [a]}\n",
      "a:\n    parameters", {"pose 'a' is defined twice"});
}

TEST(PoseGraphErrors, BabblingPosesMustBeKnownAndFixed) {
  const std::string head =
      "poses:\n  rest: {}\nblended:\n  b:\n    parameters: {p: [0, 1]}\n"
      "    examples: [{at: [0], joints: {}}, {at: [1], joints: {}}]\n";
  const std::string tail = "movements:\n  m: {path: [rest]}\n";
  expect_error(head + "babbling:\n  arm: [rest, rst2]\n" + tail, "rst2", {"unknown pose 'rst2'"});
  expect_error(head + "babbling:\n  arm: [b]\n" + tail, "b]", {"babbling pose 'b' must be a fixed pose"});
  expect_error(head + "babbling:\n  arm: []\n" + tail, "[]", {"babbling zone 'arm' needs a list of poses"});
  expect_error(head + "babbling:\n  arm: [rest]\nheld_out:\n  arm: [b]\n" + tail, "b]",
               {"held-out pose 'b' must be a fixed pose"});
  expect_error(head + "babbling:\n  arm: [rest]\nheld_out:\n  arm: [rest]\n" + tail, "rest]\n" + tail,
               {"held-out pose 'rest' is in zone 'arm''s babbling basis set: a map cannot be checked on a pose it "
                "was fitted to"});
}

}  // namespace
}  // namespace selfsim::motor_system
