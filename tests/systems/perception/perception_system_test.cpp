// The Perception System: each percept kind alone, the tree (pass thresholds, one
// collection per datum), tree YAML errors with file:line:column, bad-input checks and
// sensor staleness.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "selfsim/perception_system/datum_check.hpp"
#include "selfsim/perception_system/percept_tree.hpp"
#include "selfsim/perception_system/percepts.hpp"
#include "selfsim/perception_system/sensor_watch.hpp"

using namespace selfsim;
using namespace selfsim::perception_system;
using ::testing::AllOf;
using ::testing::HasSubstr;

namespace {

PerceptDatum red_button() {
  PerceptDatum d;
  d.modality = Modality::Visual;
  d.sensor = "camera";
  d.t = 1.0;
  d.position = Eigen::Vector3d(0.3, 0.1, 0.0);
  d.colour = Hsv{5.0, 0.9, 0.8};
  d.lit = true;
  d.object_class = "button";
  d.id_hint = "b1";
  d.confidence = 0.9;
  return d;
}

const char* kTree = R"(percepts:
  - kind: visual
    children:
      - {kind: position}
      - {kind: object_class, name: button}
      - {kind: colour, name: red, h: [340, 20], s: [0.4, 1], v: [0.3, 1]}
      - {kind: colour, name: blue, h: [200, 260]}
      - {kind: lit, name: lit}
  - kind: auditory
    children: [{kind: object_class, name: speech}]
)";

}  // namespace

TEST(Percepts, ModalityGateMatchesOnlyItsModality) {
  PerceptCollection out;
  ModalityPercept visual("visual", Modality::Visual);
  PerceptDatum d = red_button();
  EXPECT_EQ(visual.evaluate(d, out), 1.0);
  d.modality = Modality::Auditory;
  EXPECT_EQ(visual.evaluate(d, out), 0.0);
}

TEST(Percepts, ObjectClassGivesTheConfidenceAndExtractsTheClass) {
  PerceptCollection out;
  ObjectClassPercept button("button", "button");
  EXPECT_DOUBLE_EQ(button.evaluate(red_button(), out), 0.9);
  EXPECT_EQ(out.object_class, "button");
  PerceptCollection other;
  ObjectClassPercept lock("lock", "lock");
  EXPECT_EQ(lock.evaluate(red_button(), other), 0.0);
  EXPECT_TRUE(other.object_class.empty());
}

TEST(Percepts, ColourRangeWrapsThroughZeroAndFallsOffSoftly) {
  ColourPercept red("red", HsvRange{{340, 20}, {0.4, 1}, {0.3, 1}, 10.0});
  EXPECT_EQ(red.match({350, 0.9, 0.8}), 1.0);
  EXPECT_EQ(red.match({5, 0.9, 0.8}), 1.0);
  EXPECT_NEAR(red.match({25, 0.9, 0.8}), 0.5, 1e-12);  // 5 degrees out of 10
  EXPECT_EQ(red.match({120, 0.9, 0.8}), 0.0);
  EXPECT_EQ(red.match({0, 0.1, 0.8}), 0.0);  // too pale
  PerceptCollection out;
  EXPECT_EQ(red.evaluate(red_button(), out), 1.0);
  EXPECT_EQ(out.colour_name, "red");
  ASSERT_TRUE(out.colour);
  EXPECT_EQ(out.colour->h, 5.0);
}

TEST(Percepts, LitExtractsTheStateAndMatchesItsOwn) {
  PerceptCollection out;
  EXPECT_EQ(LitPercept("lit", true).evaluate(red_button(), out), 1.0);
  EXPECT_EQ(out.lit, std::optional<bool>(true));
  EXPECT_EQ(LitPercept("unlit", false).evaluate(red_button(), out), 0.0);
  PerceptDatum d = red_button();
  d.lit.reset();
  EXPECT_EQ(LitPercept("lit", true).evaluate(d, out), 0.0);
}

TEST(Percepts, PositionExtractsAndHonoursItsRegion) {
  PerceptCollection out;
  EXPECT_EQ(PositionPercept("p", std::nullopt).evaluate(red_button(), out), 1.0);
  EXPECT_TRUE(out.position);
  PositionPercept far("far", Eigen::AlignedBox3d(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(2, 2, 2)));
  PerceptCollection out2;
  EXPECT_EQ(far.evaluate(red_button(), out2), 0.0);
  EXPECT_FALSE(out2.position);
}

TEST(Percepts, HandExtractsAgentAndPosition) {
  PerceptDatum d = red_button();
  d.object_class = "hand";
  d.modality = Modality::Mocap;
  PerceptCollection out;
  EXPECT_DOUBLE_EQ(HandPercept("hand", "human").evaluate(d, out), 0.9);
  EXPECT_EQ(out.agent, "human");
  EXPECT_EQ(out.object_class, "hand");
  EXPECT_TRUE(out.position);
}

TEST(PerceptTree, PushesADatumFromTheRootAndGatesBranches) {
  const PerceptTree tree = parse_percept_tree(kTree, "tree.yaml", PerceptFactory::with_standard_kinds());
  EXPECT_EQ(tree.size(), 8u);
  const PerceptCollection c = tree.evaluate(red_button());
  // The visual branch is seen; the auditory gate withholds the datum from its child.
  EXPECT_EQ(c.match("visual"), 1.0);
  EXPECT_EQ(c.match("auditory"), 0.0);
  EXPECT_EQ(c.match("red"), 1.0);
  EXPECT_EQ(c.match("blue"), 0.0);
  std::vector<std::string> seen;
  for (const auto& e : c.evaluations) seen.push_back(e.percept);
  EXPECT_THAT(seen, ::testing::ElementsAre("visual", "position", "button", "red", "blue", "lit", "auditory"));
  EXPECT_EQ(c.object_class, "button");
  EXPECT_EQ(c.colour_name, "red");
  EXPECT_EQ(c.lit, std::optional<bool>(true));
  EXPECT_EQ(c.id_hint, "b1");
  EXPECT_EQ(c.sensor, "camera");
  EXPECT_EQ(c.t, 1.0);
}

TEST(PerceptTree, APassThresholdKeepsADatumFromTheChildren) {
  PerceptTree tree;
  const int gate = tree.add(std::make_unique<ObjectClassPercept>("button", "button"), PerceptTree::kRoot, 0.95);
  tree.add(std::make_unique<LitPercept>("lit", true), gate);
  PerceptCollection c = tree.evaluate(red_button());  // confidence 0.9 < 0.95
  EXPECT_EQ(c.evaluations.size(), 1u);
  PerceptDatum sure = red_button();
  sure.confidence = 1.0;
  c = tree.evaluate(sure);
  EXPECT_EQ(c.evaluations.size(), 2u);
}

TEST(PerceptTree, RefusesDuplicateNamesAndBadThresholds) {
  PerceptTree tree;
  tree.add(std::make_unique<LitPercept>("lit", true));
  EXPECT_THROW(tree.add(std::make_unique<LitPercept>("lit", false)), Error);
  EXPECT_THROW(tree.add(std::make_unique<LitPercept>("x", false), PerceptTree::kRoot, 1.5), Error);
  EXPECT_THROW(tree.add(std::make_unique<LitPercept>("y", false), 7), Error);
}

TEST(PerceptTree, EvaluatingReusesTheCollection) {
  const PerceptTree tree = parse_percept_tree(kTree, "tree.yaml", PerceptFactory::with_standard_kinds());
  PerceptCollection c;
  tree.evaluate(red_button(), c);
  PerceptDatum sound;
  sound.modality = Modality::Auditory;
  sound.object_class = "speech";
  tree.evaluate(sound, c);
  EXPECT_FALSE(c.position);
  EXPECT_TRUE(c.colour_name.empty());
  EXPECT_EQ(c.object_class, "speech");
  EXPECT_EQ(c.match("visual"), 0.0);
}

namespace {
std::string tree_error(const std::string& text) {
  try {
    (void)parse_percept_tree(text, "tree.yaml", PerceptFactory::with_standard_kinds());
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(PerceptTreeYaml, ErrorsNameFileLineAndColumn) {
  EXPECT_THAT(tree_error("percepts:\n  - kind: visual\n    children:\n      - {kind: colur}\n"),
              HasSubstr("tree.yaml:4:9"));
  EXPECT_THAT(tree_error("percepts:\n  - kind: visual\n    children:\n      - {kind: colur}\n"),
              HasSubstr("did you mean 'colour'?"));
  EXPECT_THAT(tree_error("percepts:\n  - {kind: colour, hue: [1, 2]}\n"), HasSubstr("tree.yaml:2:20"));
  EXPECT_THAT(tree_error("percepts:\n  - {kind: colour, hue: [1, 2]}\n"), HasSubstr("unknown parameter 'hue'"));
  EXPECT_THAT(tree_error("percepts:\n  - {kind: colour, s: [0.5, 2]}\n"), HasSubstr("tree.yaml:2:20"));
  EXPECT_THAT(tree_error("percepts:\n  - {kind: lit}\n  - {kind: lit}\n"), HasSubstr("tree.yaml:3:5"));
  EXPECT_THAT(tree_error("percepts:\n  - {kind: lit}\n  - {kind: lit}\n"),
              HasSubstr("already has a percept named 'lit'"));
  EXPECT_THAT(tree_error("percepts:\n  - {name: x}\n"), HasSubstr("needs a 'kind'"));
  EXPECT_THAT(tree_error("percepts:\n  - {kind: lit, pass: 2}\n"), HasSubstr("tree.yaml:2:17"));
  EXPECT_THAT(tree_error("percepts: [\n"), HasSubstr("tree.yaml:"));
  EXPECT_THAT(tree_error("perceptz: []\n"), HasSubstr("'percepts'"));
  EXPECT_THAT(tree_error("percepts:\n  - {kind: lit, state: glowing}\n"), HasSubstr("lit or unlit"));
}

TEST(PerceptTreeYaml, EveryMistakeOfTheFileIsReportedAtOnce) {
  // A kind's parameter error (reported at the parameter) and a node's own error, in two
  // nodes: both in one error, each on its own line with its file:line:column.
  try {
    (void)parse_percept_tree("percepts:\n  - {kind: colour, hue: [1, 2]}\n  - {kind: lit, pass: 2}\n", "tree.yaml",
                             PerceptFactory::with_standard_kinds());
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("tree.yaml:2:20: unknown parameter 'hue'", 0), 0u) << what;
    EXPECT_THAT(what, HasSubstr("\ntree.yaml:3:17: 'pass' must be a number in [0, 1]")) << what;
    EXPECT_EQ(e.where().line, 2);
  }
  // A node that cannot be built still has its children read.
  EXPECT_THAT(tree_error("percepts:\n  - kind: colur\n    children:\n      - {kind: lit, stat: on}\n"),
              AllOf(HasSubstr("tree.yaml:2:5: unknown percept kind 'colur'"),
                    HasSubstr("\ntree.yaml:4:21: unknown parameter 'stat'")));
}

TEST(PerceptTreeYaml, AMissingFileIsNamed) {
  EXPECT_THROW((void)load_percept_tree("/nonexistent/tree.yaml", PerceptFactory::with_standard_kinds()), InputError);
}

TEST(PerceptTreeJson, BuildsTheSameTreeAndNamesTheNodePath) {
  const auto tree = nlohmann::json::parse(R"({"percepts": [{"kind": "visual", "children": [{"kind": "lit"}]}]})");
  const PerceptTree t = build_percept_tree(tree, SourceLocation{"inline", 0, 0}, PerceptFactory::with_standard_kinds());
  EXPECT_EQ(t.outline(), "visual\n  lit\n");
  const auto bad = nlohmann::json::parse(R"([{"kind": "visual", "children": [{"kind": "lot"}]}])");
  try {
    (void)build_percept_tree(bad, SourceLocation{"inline", 0, 0}, PerceptFactory::with_standard_kinds());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("percepts[0].children[0]"));
    EXPECT_THAT(e.what(), HasSubstr("'lot'"));
  }
}

TEST(PerceptFactory, DocumentsItsKindsAndRefusesDuplicates) {
  PerceptFactory f = PerceptFactory::with_standard_kinds();
  EXPECT_THAT(f.kinds(), ::testing::IsSupersetOf({"visual", "mocap", "face", "auditory", "modality", "object_class",
                                                  "colour", "lit", "position", "hand"}));
  EXPECT_THAT(f.describe(), HasSubstr("colour: HSV ranges"));
  EXPECT_THROW(f.add("lit", "again", [](const std::string&, const PerceptParams&) { return nullptr; }), Error);
}

TEST(DatumCheck, RefusesNonFiniteAndOutOfRangeReadings) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(check_datum(red_button()));
  auto with = [](auto change) {
    PerceptDatum d = red_button();
    change(d);
    return check_datum(d).value_or("ok");
  };
  EXPECT_EQ(with([&](PerceptDatum& d) { d.position->x() = nan; }), "position not finite");
  EXPECT_EQ(with([&](PerceptDatum& d) { d.position->z() = inf; }), "position not finite");
  EXPECT_EQ(with([&](PerceptDatum& d) { d.position->y() = 101; }), "position out of range");
  EXPECT_EQ(with([&](PerceptDatum& d) { d.colour->s = nan; }), "colour not finite");
  EXPECT_EQ(with([&](PerceptDatum& d) { d.colour->h = 400; }), "colour out of range");
  EXPECT_EQ(with([&](PerceptDatum& d) { d.confidence = 1.5; }), "confidence out of range");
  EXPECT_EQ(with([&](PerceptDatum& d) { d.confidence = nan; }), "confidence not finite");
  EXPECT_EQ(with([&](PerceptDatum& d) { d.t = inf; }), "time not finite");
  EXPECT_EQ(with([&](PerceptDatum& d) { d.values["range"] = nan; }), "value not finite");
  DatumLimits tight;
  tight.max_abs_position = 0.2;
  EXPECT_EQ(check_datum(red_button(), tight).value_or("ok"), "position out of range");
}

TEST(SensorWatch, ReportsStaleOnceAndRecovery) {
  SensorWatch watch(0.5, {"mocap"});
  watch.note("camera", 0.0);
  EXPECT_TRUE(watch.check(0.4).empty());
  watch.note("camera", 0.4);
  auto changes = watch.check(0.6);  // mocap never delivered: stale after 0.5 s from the start
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].sensor, "mocap");
  EXPECT_TRUE(changes[0].stale);
  changes = watch.check(1.0);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].sensor, "camera");
  EXPECT_DOUBLE_EQ(changes[0].last_seen, 0.4);
  EXPECT_TRUE(watch.check(2.0).empty());  // once
  EXPECT_EQ(watch.stale_sensors(), (std::vector<std::string>{"camera", "mocap"}));
  watch.note("camera", 2.1);
  changes = watch.check(2.1);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_FALSE(changes[0].stale);
  EXPECT_FALSE(watch.is_stale("camera"));
  EXPECT_THROW(SensorWatch(0.0), Error);
}
