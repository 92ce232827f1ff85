// Mapping files: a trained zone map saved and loaded maps every reading as before, and a
// file that is wrong, or meant for another robot, zone or suit, is refused with every
// mistake at its file:line:column.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mapping_test_util.hpp"
#include "selfsim/mapping/mapping_file.hpp"
#include "selfsim/util/error.hpp"

using namespace selfsim::mapping;
using mapping_test::error_of;
using mapping_test::SuitOptions;
using mapping_test::SyntheticSuit;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

// A head zone written by hand: two centres of a 20-degree Gaussian.
const std::string kHead = R"(selfsim_mapping: 1
robot: leo
zone: head
mapper: rbf_residual
channels: [neck.Xrotation, neck.Yrotation]
joints: [neck_tilt, neck_pan]
defaults:
  - {joint: neck_tilt, channel: neck.Xrotation, gain: 0.0174532925199, offset: 0}
  - {joint: neck_pan, channel: neck.Yrotation, gain: -0.0174532925199, offset: 2.5}
kernel: {type: gaussian, width: 20, regularisation: 0.001}
samples: 2
model:
  centres:
    - [10, -5]
    - [-12, 8]
  weights:
    - [0.01, -0.02]
    - [0.03, 0.0]
  affine:
    - [0.001, 0, 0.01]
    - [0, 0, 0]
)";

std::string edited(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string head_error(const std::string& text, const MappingExpectation& expect = {}) {
  return error_of([&] { (void)parse_mapping(text, "head.yaml", expect); });
}

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("selfsim_mapping_test_" + name + ".yaml");
}

}  // namespace

TEST(MappingFile, EveryKindMapsExactlyAsBeforeAfterASaveAndALoad) {
  const SyntheticSuit suit(6, SuitOptions{});
  std::mt19937_64 babbling(17);
  const auto samples = suit.babble(15, babbling);
  for (const auto& kind : mapper_kinds()) {
    SCOPED_TRACE(kind);
    auto fitted = make_mapper(kind);
    fitted->fit(suit.layout(), samples, Kernel{.type = KernelType::multiquadric});
    const auto file = temp_file(kind);
    save_mapping(*fitted, file);
    EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));
    const auto loaded = load_mapping(file, {.robot = "leo", .zone = "right_arm", .channels = suit.layout().channels});
    std::filesystem::remove(file);
    EXPECT_EQ(loaded->kind(), kind);
    EXPECT_EQ(loaded->samples(), 15u);
    EXPECT_EQ(loaded->kernel().type, KernelType::multiquadric);
    EXPECT_EQ(loaded->kernel().width, fitted->kernel().width);
    EXPECT_EQ(loaded->layout().defaults[2].gain, fitted->layout().defaults[2].gain);
    std::mt19937_64 poses(18);
    Eigen::VectorXd before(6), after(6);
    for (int i = 0; i < 50; ++i) {
      const Eigen::VectorXd reading = suit.read(suit.random_pose(poses), poses);
      fitted->map(reading, before);
      loaded->map(reading, after);
      ASSERT_EQ(before, after);  // bit for bit
    }
  }
}

TEST(MappingFile, AHandWrittenFileMeansWhatTheReadmeSays) {
  const auto mapper = parse_mapping(kHead, "head.yaml");
  ASSERT_EQ(mapper->kind(), "rbf_residual");
  const Eigen::Vector2d x(4.0, 1.0);
  Eigen::VectorXd joints(2);
  mapper->map(x, joints);
  const double phi1 = std::exp(-(36.0 + 36.0) / 400.0), phi2 = std::exp(-(256.0 + 49.0) / 400.0);
  EXPECT_NEAR(joints[0], 0.0174532925199 * 4.0 + 0.001 * 4.0 + 0.01 + 0.01 * phi1 + 0.03 * phi2, 1e-15);
  EXPECT_NEAR(joints[1], -0.0174532925199 * (1.0 - 2.5) - 0.02 * phi1, 1e-15);
}

TEST(MappingFile, AMappingForAnotherRobotZoneOrSuitIsRefused) {
  EXPECT_EQ(head_error(kHead, {.robot = "kuka"}),
            "head.yaml:2:8: this mapping was trained for robot 'leo', not 'kuka'");
  EXPECT_EQ(head_error(kHead, {.zone = "right_arm"}),
            "head.yaml:3:7: this mapping was trained for zone 'head', not 'right_arm'");
  EXPECT_EQ(head_error(kHead, {.channels = {"neck.Zrotation", "neck.Xrotation", "jaw.Xrotation"}}),
            "head.yaml:5:11: this mapping's channels differ from the suit's: missing neck.Zrotation, jaw.Xrotation; "
            "extra neck.Yrotation");
  EXPECT_EQ(head_error(kHead, {.robot = "leo", .zone = "head", .channels = {"neck.Yrotation", "neck.Xrotation"}}), "");
}

TEST(MappingFile, EveryMistakeIsReportedAtItsLineAndColumn) {
  const std::string text =
      edited(edited(kHead, "gain: -0.0174532925199", "gain: steep"), "- [-12, 8]", "- [-12, .nan]");
  EXPECT_EQ(head_error(text),
            "head.yaml:9:54: 'gain' of the default of joint 'neck_pan' must be a number, not 'steep'\n"
            "head.yaml:15:13: number 2 of row 2 of 'model.centres' must be a finite number, not .nan");
}

TEST(MappingFile, UnknownKeysAreNamedWithTheNearestKnownOne) {
  EXPECT_EQ(head_error(edited(kHead, "kernel:", "kernal:")),
            "head.yaml:10:1: unknown key 'kernal' in the mapping file (did you mean 'kernel'?)\n"
            "head.yaml:1:1: the mapping file has no 'kernel'");
  EXPECT_THAT(
      head_error(edited(kHead, "  weights:", "  weight:")),
      HasSubstr("head.yaml:16:3: unknown key 'weight' in the model of mapper.rbf_residual (did you mean 'weights'?)"));
  EXPECT_THAT(head_error(edited(kHead, "mapper: rbf_residual", "mapper: rbf_residul")),
              HasSubstr("head.yaml:4:9: 'mapper' must be one of linear, rbf, rbf_residual, not 'rbf_residul' (did you "
                        "mean 'rbf_residual'?)"));
  EXPECT_THAT(head_error(edited(kHead, "type: gaussian", "type: gauss")), HasSubstr("unknown kernel 'gauss'"));
}

TEST(MappingFile, MatricesMustFitTheChannelsAndJoints) {
  EXPECT_EQ(head_error(edited(kHead, "- [-12, 8]", "- [-12, 8, 3]")),
            "head.yaml:15:7: row 2 of 'model.centres' must be 2 numbers, one per channel, not a list of 3");
  EXPECT_EQ(head_error(edited(kHead, "    - [0.03, 0.0]\n", "")),
            "head.yaml:17:5: 'model.weights' must be a list of 2 rows, one per centre, not a list of 1");
  EXPECT_EQ(head_error(edited(kHead, "samples: 2", "samples: 3")),
            "head.yaml:11:10: 'samples' is 3 but the model has 2 centres, one per babbled pose");
  EXPECT_EQ(head_error(edited(kHead, "joint: neck_pan,", "joint: neck_tilt,")),
            "head.yaml:9:13: joint 'neck_tilt' has a second default");
  EXPECT_EQ(head_error(edited(
                kHead, "  - {joint: neck_pan, channel: neck.Yrotation, gain: -0.0174532925199, offset: 2.5}\n", "")),
            "head.yaml:8:3: 'defaults' gives joint 'neck_pan' no default channel");
  EXPECT_EQ(head_error(edited(kHead, "width: 20", "width: 0")),
            "head.yaml:10:33: 'width' of the kernel must be positive, not 0");
  EXPECT_EQ(head_error(edited(kHead, "selfsim_mapping: 1", "selfsim_mapping: 2")),
            "head.yaml:1:18: this mapping file is of format version 2; this selfsim reads version 1");
}

TEST(MappingFile, FilesThatCannotBeReadOrWrittenAreNamed) {
  const auto missing = temp_file("does_not_exist");
  EXPECT_EQ(error_of([&] { (void)load_mapping(missing); }), missing.string() + ": cannot read the mapping file");
  EXPECT_THAT(head_error("selfsim_mapping: [1\n"), HasSubstr("head.yaml:2:1: "));
  EXPECT_EQ(head_error("- 1\n"),
            "head.yaml:1:1: a mapping file is a mapping of keys (selfsim_mapping: 1, robot, zone, mapper...)");

  const auto mapper = parse_mapping(kHead, "head.yaml");
  const auto nowhere = std::filesystem::temp_directory_path() / "selfsim_mapping_test_no_such_dir" / "head.yaml";
  EXPECT_THAT(error_of([&] { save_mapping(*mapper, nowhere); }),
              HasSubstr("cannot write the mapping file " + nowhere.string()));
  EXPECT_THAT(error_of([&] { save_mapping(*make_mapper("rbf"), temp_file("untrained")); }),
              AllOf(HasSubstr("cannot save mapper.rbf"), HasSubstr("it is not trained")));
  EXPECT_FALSE(std::filesystem::exists(temp_file("untrained")));
  EXPECT_THAT(mapping_to_yaml(*mapper), Not(HasSubstr("e+")));  // the hand-written numbers stay as written
}
