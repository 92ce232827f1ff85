// The virtual human's scenario reader: a good scenario keeps every motion, option and
// where it was written; every mistake a person makes in a scenario file is refused with
// its file:line:column and a sentence saying what to write instead; check_names refuses
// objects the world does not have and expressions the face does not know at their step;
// and every scenario shipped in configs/scenarios/ reads.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "face_model.hpp"
#include "scenario.hpp"
#include "selfsim/util/error.hpp"

using namespace selfsim;
using namespace selfsim::virtual_human;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

const std::filesystem::path kFolder = std::filesystem::path(SELFSIM_SOURCE_DIR) / "configs" / "scenarios";

Scenario parse(const std::string& text) { return Scenario::parse(text, "test.yaml", kFolder); }

// The sentence a bad scenario is refused with ("" and a test failure when it reads).
std::string refusal(const std::string& text) {
  try {
    (void)parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "the scenario was read, though it is wrong:\n" << text;
  return "";
}

std::string names_refusal(const Scenario& scenario, const std::vector<std::string>& objects,
                          const std::vector<std::string>& expressions) {
  try {
    scenario.check_names(objects, expressions);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "check_names accepted the scenario";
  return "";
}

const std::vector<std::string> kButtons = {"blue", "green", "red"};

TEST(Scenario, ReadsEveryMotionAndOption) {
  const Scenario s = parse(R"(description: every motion
world: ../worlds/buttons.yaml
repeat: 2
steps:
  - press: red
    slip: 0.05
    hold: 0.5
  - press_air: [0.55, 0.05, 0.10]
    hold: 0.3
  - wave: 4
  - point: blue
    hold: 1.2
  - pause: 1.5
  - face: smile
    seconds: 2.0
    intensity: 0.6
  - imitate: 40
    delay: 0.3
    distraction_rate: 0.1
  - press: green
)");
  EXPECT_EQ(s.file, "test.yaml");
  EXPECT_EQ(s.description, "every motion");
  EXPECT_EQ(s.world, (kFolder / "../worlds/buttons.yaml").lexically_normal());
  EXPECT_EQ(s.repeat, 2);
  ASSERT_EQ(s.steps.size(), 8u);
  EXPECT_TRUE(s.needs_robot());

  const ScenarioStep& press = s.steps[0];
  EXPECT_EQ(press.kind, StepKind::Press);
  EXPECT_EQ(press.object, "red");
  EXPECT_DOUBLE_EQ(press.slip, 0.05);
  EXPECT_DOUBLE_EQ(press.hold, 0.5);

  const ScenarioStep& air = s.steps[1];
  EXPECT_EQ(air.kind, StepKind::PressAir);
  EXPECT_TRUE(air.point.isApprox(Eigen::Vector3d(0.55, 0.05, 0.10)));
  EXPECT_DOUBLE_EQ(air.hold, 0.3);

  EXPECT_EQ(s.steps[2].kind, StepKind::Wave);
  EXPECT_EQ(s.steps[2].cycles, 4);

  EXPECT_EQ(s.steps[3].kind, StepKind::Point);
  EXPECT_EQ(s.steps[3].object, "blue");
  EXPECT_DOUBLE_EQ(s.steps[3].hold, 1.2);

  EXPECT_EQ(s.steps[4].kind, StepKind::Pause);
  EXPECT_DOUBLE_EQ(s.steps[4].seconds, 1.5);

  const ScenarioStep& face = s.steps[5];
  EXPECT_EQ(face.kind, StepKind::Face);
  EXPECT_EQ(face.expression, "smile");
  EXPECT_DOUBLE_EQ(face.seconds, 2.0);
  EXPECT_DOUBLE_EQ(face.intensity, 0.6);

  const ScenarioStep& imitate = s.steps[6];
  EXPECT_EQ(imitate.kind, StepKind::Imitate);
  EXPECT_DOUBLE_EQ(imitate.seconds, 40.0);
  EXPECT_DOUBLE_EQ(imitate.delay, 0.3);
  EXPECT_DOUBLE_EQ(imitate.distraction_rate, 0.1);

  // Options left out keep their documented defaults.
  const ScenarioStep& plain = s.steps[7];
  EXPECT_EQ(plain.object, "green");
  EXPECT_DOUBLE_EQ(plain.slip, 0.0);
  EXPECT_DOUBLE_EQ(plain.hold, 0.0);

  // Each step remembers its line (1-based) and column, for errors found later.
  const std::vector<int> lines = {5, 8, 10, 11, 13, 14, 17, 20};
  for (std::size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(s.steps[i].where.file, "test.yaml");
    EXPECT_EQ(s.steps[i].where.line, lines[i]) << "step " << i + 1;
    EXPECT_EQ(s.steps[i].where.column, 5) << "step " << i + 1;
  }
}

TEST(Scenario, DefaultsWithoutWorldOrRepeat) {
  const Scenario s = parse("steps:\n  - wave: 2\n  - face: smile\n");
  EXPECT_EQ(s.repeat, 1);
  EXPECT_TRUE(s.world.empty());
  EXPECT_FALSE(s.needs_robot());
  ASSERT_EQ(s.steps.size(), 2u);
  EXPECT_DOUBLE_EQ(s.steps[1].seconds, 1.0);
  EXPECT_DOUBLE_EQ(s.steps[1].intensity, 1.0);
  // Flow style works as the error messages suggest it.
  EXPECT_EQ(parse("steps: [{press: blue, slip: 0.02}]").steps[0].object, "blue");
}

TEST(Scenario, UnknownMotionSuggestsTheNearest) {
  const std::string e = refusal("steps:\n  - press: red\n  - prss: blue\n");
  EXPECT_THAT(e, HasSubstr("test.yaml:3:5: step 2 names no motion"));
  EXPECT_THAT(e, HasSubstr("did you mean 'press'?"));
  EXPECT_THAT(e, HasSubstr("the motions are press, press_air, slide, wave, point, pause, face, imitate"));
}

TEST(Scenario, UnknownMotionFarFromAnyIsListed) {
  const std::string e = refusal("steps:\n  - jump: 3\n");
  EXPECT_THAT(e, HasSubstr("test.yaml:2:5: step 1 names no motion"));
  EXPECT_THAT(e, Not(HasSubstr("did you mean")));
  EXPECT_THAT(e, HasSubstr("the motions are press, press_air"));
}

TEST(Scenario, TwoMotionsInOneStep) {
  const std::string e = refusal("steps:\n  - press: red\n    wave: 3\n");
  EXPECT_THAT(e, HasSubstr("test.yaml:3:5: step 1 has two motions, 'press' and 'wave': one per step"));
}

TEST(Scenario, UnknownOptionSuggestsTheNearest) {
  const std::string e = refusal("steps:\n  - press: red\n    slipp: 0.05\n");
  EXPECT_THAT(e, HasSubstr("test.yaml:3:5: unknown key 'slipp' in step 1 (press)"));
  EXPECT_THAT(e, HasSubstr("did you mean 'slip'?"));
}

TEST(Scenario, OptionOfAnotherMotionListsTheKnownOnes) {
  // 'seconds' belongs to face; a press takes slip and hold.
  const std::string e = refusal("steps:\n  - press: red\n    seconds: 2\n");
  EXPECT_THAT(e, HasSubstr("test.yaml:3:5: unknown key 'seconds' in step 1 (press)"));
  EXPECT_THAT(e, HasSubstr("slip, hold"));
}

TEST(Scenario, WaveCyclesMustBeAWholeNumber) {
  const std::string e = refusal("steps:\n  - wave: 2.5\n");
  EXPECT_THAT(e, HasSubstr("test.yaml:2:11: 'wave' of step 1 is the number of cycles, a whole number from 1 to 50, "
                           "not 2.5"));
  EXPECT_THAT(refusal("steps:\n  - wave: 0\n"), HasSubstr("a whole number from 1 to 50, not 0"));
  EXPECT_THAT(refusal("steps:\n  - wave: many\n"), HasSubstr("test.yaml:2:11: 'wave' of step 1 must be a number"));
}

TEST(Scenario, NegativeDurationsAreRefused) {
  EXPECT_THAT(refusal("steps:\n  - pause: -1\n"),
              HasSubstr("test.yaml:2:12: 'pause' of step 1 is a duration in seconds and must be positive"));
  EXPECT_THAT(refusal("steps:\n  - imitate: 0\n"), HasSubstr("'imitate' of step 1 is a duration in seconds"));
  EXPECT_THAT(refusal("steps:\n  - press: red\n    hold: -0.5\n"),
              HasSubstr("test.yaml:3:11: 'hold' of step 1 must be at least 0, not -0.5"));
  EXPECT_THAT(refusal("steps:\n  - face: smile\n    seconds: 0\n"),
              HasSubstr("test.yaml:3:14: 'seconds' of step 1 must be positive, not 0"));
  EXPECT_THAT(refusal("steps:\n  - imitate: 10\n    delay: -0.1\n"),
              HasSubstr("'delay' of step 1 must be at least 0, not -0.1"));
}

TEST(Scenario, StepsMissingOrEmpty) {
  EXPECT_THAT(refusal("description: nothing to do\n"), HasSubstr("test.yaml:1:1: the scenario has no 'steps'"));
  EXPECT_THAT(refusal("description: nothing\nsteps: []\n"),
              HasSubstr("test.yaml:2:8: 'steps' must be a list of motions such as - {press: blue}"));
  EXPECT_THAT(refusal("steps: {press: red}\n"), HasSubstr("test.yaml:1:8: 'steps' must be a list of motions"));
}

TEST(Scenario, MalformedYamlNamesLineAndColumn) {
  const std::string e = refusal("steps:\n  - press: [red\n  - wave: 3\n");
  EXPECT_THAT(e, HasSubstr("malformed YAML"));
  EXPECT_THAT(e, ::testing::StartsWith("test.yaml:3:"));
}

TEST(Scenario, IntensityAboveOne) {
  const std::string e = refusal("steps:\n  - face: smile\n    intensity: 1.5\n");
  EXPECT_THAT(e, HasSubstr("test.yaml:3:16: 'intensity' of step 1 must be in [0, 1]"));
}

TEST(Scenario, EveryProblemIsReportedAtOnce) {
  const std::string e = refusal("repeat: 1.5\nsteps:\n  - wave: 2.5\n  - pause: -1\n  - prss: red\n");
  EXPECT_THAT(e, HasSubstr("the scenario has 4 problems"));
  EXPECT_THAT(e, HasSubstr("test.yaml:1:9: 'repeat' must be a whole number of at least 1"));
  EXPECT_THAT(e, HasSubstr("test.yaml:3:11:"));
  EXPECT_THAT(e, HasSubstr("test.yaml:4:12:"));
  EXPECT_THAT(e, HasSubstr("test.yaml:5:5:"));
}

TEST(Scenario, UnknownTopLevelKey) {
  const std::string e = refusal("descripton: typo\nsteps:\n  - wave: 2\n");
  EXPECT_THAT(e, HasSubstr("test.yaml:1:1: unknown key 'descripton' in the scenario (did you mean 'description'?)"));
}

TEST(Scenario, AStepMustBeAMapping) {
  EXPECT_THAT(refusal("steps:\n  - press\n"),
              HasSubstr("test.yaml:2:5: step 1 must be a mapping such as {press: blue}"));
}

TEST(Scenario, ObjectNamesAreIdentifiers) {
  EXPECT_THAT(refusal("steps:\n  - press: red button\n"),
              HasSubstr("test.yaml:2:12: 'press' of step 1 must be a name of letters, digits and underscores"));
  EXPECT_THAT(refusal("steps:\n  - press_air: [0.5, 0.1]\n"),
              HasSubstr("test.yaml:2:16: 'press_air' of step 1 must be three numbers [x, y, z]"));
}

TEST(Scenario, CheckNamesRefusesAnUnknownObjectAtItsStep) {
  const Scenario s = parse("steps:\n  - press: red\n  - point: bleu\n");
  const std::string e = names_refusal(s, kButtons, FaceModel::expressions());
  EXPECT_THAT(e, HasSubstr("test.yaml:3:5: point names the object 'bleu', which the world does not have"));
  EXPECT_THAT(e, HasSubstr("(did you mean 'blue'?)"));
  EXPECT_THAT(e, HasSubstr("the known ones are blue, green, red"));
  EXPECT_THAT(e, Not(HasSubstr("'red'")));
}

TEST(Scenario, CheckNamesRefusesAnUnknownExpressionAtItsStep) {
  const Scenario s = parse("steps:\n  - wave: 2\n  - face: smiel\n    seconds: 2\n");
  const std::string e = names_refusal(s, kButtons, FaceModel::expressions());
  EXPECT_THAT(e, HasSubstr("test.yaml:3:5: face names the expression 'smiel', which the face does not know"));
  EXPECT_THAT(e, HasSubstr("(did you mean 'smile'?)"));
  EXPECT_THAT(e, HasSubstr("the known ones are "));
  for (const auto& known : FaceModel::expressions()) EXPECT_THAT(e, HasSubstr(known));
}

TEST(Scenario, CheckNamesReportsEveryUnknownName) {
  const Scenario s = parse("steps:\n  - press: yellow\n  - face: grin\n");
  const std::string e = names_refusal(s, kButtons, FaceModel::expressions());
  EXPECT_THAT(e, HasSubstr("test.yaml:2:5: press names the object 'yellow'"));
  EXPECT_THAT(e, HasSubstr("test.yaml:3:5: face names the expression 'grin'"));
  // With no world at all, every object is unknown and the sentence says so plainly.
  const std::string none = names_refusal(parse("steps:\n  - press: red\n"), {}, FaceModel::expressions());
  EXPECT_THAT(none, HasSubstr("press names the object 'red', which the world does not have"));
}

TEST(Scenario, CheckNamesAcceptsKnownNames) {
  const Scenario s = parse("steps:\n  - press: red\n  - point: green\n  - face: smile\n");
  EXPECT_NO_THROW(s.check_names(kButtons, FaceModel::expressions()));
}

TEST(Scenario, LoadRefusesAMissingFileByName) {
  try {
    (void)Scenario::load(kFolder / "no_such_scenario.yaml");
    FAIL() << "a missing file was read";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no_such_scenario.yaml: cannot open the scenario file"));
  }
}

TEST(Scenario, EveryShippedScenarioReads) {
  int read = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kFolder)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().filename().string());
    Scenario s;
    ASSERT_NO_THROW(s = Scenario::load(entry.path()));
    EXPECT_FALSE(s.steps.empty());
    EXPECT_FALSE(s.description.empty());
    if (!s.world.empty()) {
      EXPECT_TRUE(std::filesystem::exists(s.world)) << s.world;
    }
    // The shipped scenarios are written for the buttons world and the face's expressions.
    EXPECT_NO_THROW(s.check_names(kButtons, FaceModel::expressions()));
    ++read;
  }
  EXPECT_GE(read, 2);
}

}  // namespace
