// BVH parsing: skeletons of different exporters (rotation orders, channel counts, end
// sites, several roots), forward kinematics of a frame, round trip through to_text(),
// and every malformed input named by its line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "selfsim/mocap/bvh.hpp"

using ::testing::HasSubstr;
using namespace selfsim::mocap;

namespace {

// A two-joint arm in centimetres, channels in the common Zrotation Xrotation Yrotation order.
const char* kArm = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0.0 0.0 0.0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Shoulder
  {
    OFFSET 10.0 0.0 0.0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 20.0 0.0 0.0
    }
  }
}
MOTION
Frames: 3
Frame Time: 0.0333333
0 90 0 0 0 0 0 0 0
5 90 -2 0 0 0 90 0 0
10 91 4 0 0 0 0 0 -90
)";

// Another exporter: XYZ order on every joint, positions only on the root, braces on the
// same line as the names, tabs, CRLF line ends, and two roots.
const char* kTwoRoots =
    "HIERARCHY\r\nROOT body{\r\n\tOFFSET 0 0 0\r\n\tCHANNELS 3 Xposition Yposition Zposition\r\n"
    "\tJOINT head{\r\n\t\tOFFSET 0 1.5 0\r\n\t\tCHANNELS 3 Xrotation Yrotation Zrotation\r\n"
    "\t\tEnd Site{\r\n\t\t\tOFFSET 0 0.2 0\r\n\t\t}\r\n\t}\r\n}\r\n"
    "ROOT prop{\r\n\tOFFSET 1 0 0\r\n\tCHANNELS 1 Yrotation\r\n}\r\n"
    "MOTION\r\nFrames: 2\r\nFrame Time: 0.01\r\n0 0 0 0 0 0 0\r\n1 2 3 10 20 30 45\r\n";

std::string error_of(const std::string& text) {
  try {
    (void)BvhClip::parse(text, "take.bvh");
  } catch (const BvhError& e) {
    return e.what();
  }
  ADD_FAILURE() << "parsed without error";
  return "";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST(Bvh, ReadsHierarchyChannelsAndMotion) {
  BvhClip clip = BvhClip::parse(kArm, "arm.bvh");
  ASSERT_EQ(clip.joints().size(), 2u);
  EXPECT_EQ(clip.joints()[0].name, "Hips");
  EXPECT_FALSE(clip.joints()[0].parent.has_value());
  EXPECT_EQ(clip.joints()[1].parent, 0u);
  EXPECT_EQ(clip.joints()[1].offset, Eigen::Vector3d(10, 0, 0));
  EXPECT_EQ(clip.joints()[1].first_channel, 6u);
  EXPECT_EQ(clip.joints()[1].rotation_order(), "ZXY");
  ASSERT_TRUE(clip.joints()[1].end_site.has_value());
  EXPECT_EQ(*clip.joints()[1].end_site, Eigen::Vector3d(20, 0, 0));
  EXPECT_EQ(clip.channel_count(), 9u);
  EXPECT_EQ(clip.frame_count(), 3u);
  EXPECT_NEAR(clip.frame_rate(), 30.0, 1e-3);
  EXPECT_NEAR(clip.duration(), 0.1, 1e-6);
  EXPECT_DOUBLE_EQ(clip.frame(2)[8], -90.0);
}

TEST(Bvh, FrameTransformsApplyChannelsInTheirListedOrder) {
  BvhClip clip = BvhClip::parse(kArm, "arm.bvh");
  // Frame 1: hips at (5, 90, -2); shoulder yawed +90 degrees about Z.
  auto poses = clip.global_transforms(1);
  EXPECT_TRUE(poses[0].translation().isApprox(Eigen::Vector3d(5, 90, -2)));
  EXPECT_TRUE(poses[1].translation().isApprox(Eigen::Vector3d(15, 90, -2)));
  const Eigen::Vector3d tip = poses[1] * Eigen::Vector3d(20, 0, 0);
  EXPECT_TRUE(tip.isApprox(Eigen::Vector3d(15, 110, -2), 1e-9)) << tip.transpose();
  // Frame 2: -90 degrees about Y swings the forearm's +X to +Z.
  poses = clip.global_transforms(2);
  const Eigen::Vector3d tip2 = poses[1] * Eigen::Vector3d(20, 0, 0);
  EXPECT_TRUE(tip2.isApprox(Eigen::Vector3d(20, 91, 24), 1e-9)) << tip2.transpose();
}

TEST(Bvh, RotationOrderMatters) {
  // The same angles in ZXY and XYZ give different orientations.
  BvhClip zxy;
  zxy.add_joint("j", std::nullopt, Eigen::Vector3d::Zero(),
                {BvhChannel::Zrotation, BvhChannel::Xrotation, BvhChannel::Yrotation});
  zxy.set_frame_time(0.01);
  std::vector<double> angles = {30, 40, 50};
  zxy.add_frame(angles);
  const Eigen::Matrix3d r = zxy.local_transform(0, 0).linear();
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(30 * M_PI / 180, Eigen::Vector3d::UnitZ()) *
                                    Eigen::AngleAxisd(40 * M_PI / 180, Eigen::Vector3d::UnitX()) *
                                    Eigen::AngleAxisd(50 * M_PI / 180, Eigen::Vector3d::UnitY()))
                                       .toRotationMatrix();
  EXPECT_TRUE(r.isApprox(expected, 1e-12));
  BvhClip xyz;
  xyz.add_joint("j", std::nullopt, Eigen::Vector3d::Zero(),
                {BvhChannel::Xrotation, BvhChannel::Yrotation, BvhChannel::Zrotation});
  xyz.add_frame(angles);
  EXPECT_FALSE(xyz.local_transform(0, 0).linear().isApprox(r, 1e-3));
}

TEST(Bvh, ReadsOtherExportersConventions) {
  BvhClip clip = BvhClip::parse(kTwoRoots, "two_roots.bvh");
  ASSERT_EQ(clip.joints().size(), 3u);
  EXPECT_EQ(clip.joints()[1].rotation_order(), "XYZ");
  EXPECT_FALSE(clip.joints()[2].parent.has_value());  // a second root
  EXPECT_EQ(clip.joints()[2].first_channel, 6u);
  EXPECT_EQ(clip.channel_count(), 7u);
  EXPECT_EQ(clip.frame_count(), 2u);
  auto [lo, hi] = clip.root_path_bounds();
  EXPECT_EQ(lo, Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(hi, Eigen::Vector3d(1, 2, 3));
}

TEST(Bvh, RoundTripsThroughText) {
  BvhClip clip = BvhClip::parse(kArm, "arm.bvh");
  BvhClip again = BvhClip::parse(clip.to_text(), "again.bvh");
  ASSERT_EQ(again.frame_count(), clip.frame_count());
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    for (std::size_t k = 0; k < clip.channel_count(); ++k) EXPECT_EQ(again.frame(f)[k], clip.frame(f)[k]);
  }
  EXPECT_EQ(again.frame_time(), clip.frame_time());
  EXPECT_EQ(again.joints()[1].end_site, clip.joints()[1].end_site);
}

TEST(Bvh, HeaderThenStreamedFrames) {
  std::string text = kArm;
  BvhClip clip = BvhClip::parse_header(text.substr(0, text.find("0 90 0")), "stream");
  EXPECT_EQ(clip.frame_count(), 0u);
  clip.add_frame(clip.parse_frame("1 2 3 4 5 6 7 8 9", {"stream", 20, 1}));
  EXPECT_EQ(clip.frame_count(), 1u);
  EXPECT_THAT(
      [&] {
        (void)clip.parse_frame("1 2 3", {"stream", 21, 1});
      },
      ::testing::ThrowsMessage<BvhError>(HasSubstr("stream:21:1: a frame has 3 values, but the hierarchy declares 9")));
  EXPECT_THAT(
      [&] {
        (void)clip.parse_frame("1 2 3 4 nan 6 7 8 9", {"stream", 22, 1});
      },
      ::testing::ThrowsMessage<BvhError>(HasSubstr("frame value 'nan' is not a finite number")));
}

TEST(BvhErrors, WrongChannelCountNamesTheLine) {
  EXPECT_THAT(
      error_of(replace(kArm, "CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 4 Zrotation Xrotation Yrotation")),
      HasSubstr("take.bvh:10:5: joint 'Shoulder' declares 4 channels, but 'End' is not a channel name "
                "(the channel list is shorter than its count)"));
  EXPECT_THAT(error_of(replace(kArm, "CHANNELS 3 Zrotation", "CHANNELS 2 Zrotation")),
              HasSubstr("take.bvh:9:36: joint 'Shoulder' declares 2 channels but lists more"));
}

TEST(BvhErrors, UnknownChannelNameSuggestsTheNearest) {
  EXPECT_THAT(error_of(replace(kArm, "Xrotation Yrotation\n    End", "Xrotaton Yrotation\n    End")),
              HasSubstr("take.bvh:9:26: joint 'Shoulder' declares 3 channels, but 'Xrotaton' is not a channel name "
                        "(did you mean 'Xrotation'?)"));
}

TEST(BvhErrors, TruncatedFrameNamesTheLine) {
  EXPECT_THAT(error_of(replace(kArm, "10 91 4 0 0 0 0 0 -90", "10 91 4 0 0")),
              HasSubstr("take.bvh:21:1: frame 3 has 5 values, but the hierarchy declares 9 channels"));
  EXPECT_THAT(error_of(replace(kArm, "10 91 4 0 0 0 0 0 -90\n", "")),
              HasSubstr("take.bvh:20: the file declares 3 frames but has only 2 (truncated?)"));
}

TEST(BvhErrors, NonNumericValueNamesTheLineAndColumn) {
  EXPECT_THAT(error_of(replace(kArm, "5 90 -2 0 0 0 90", "5 90 -2 0 abc 0 90")),
              HasSubstr("take.bvh:20:11: frame 2 has 'abc', which is not a finite number"));
  EXPECT_THAT(error_of(replace(kArm, "OFFSET 10.0", "OFFSET ten")),
              HasSubstr("take.bvh:8:12: an OFFSET value must be a number, not 'ten'"));
}

TEST(BvhErrors, MissingMotionSection) {
  std::string text = kArm;
  EXPECT_THAT(error_of(text.substr(0, text.find("MOTION"))), HasSubstr("take.bvh:15: the file has no MOTION section"));
}

TEST(BvhErrors, OtherStructuralProblems) {
  EXPECT_THAT(error_of("ROOT x"), HasSubstr("take.bvh:1:1: a BVH file starts with HIERARCHY, not 'ROOT'"));
  EXPECT_THAT(error_of(replace(kArm, "Frame Time: 0.0333333", "Frame Time: 0")),
              HasSubstr("take.bvh:18:13: the frame time must be a positive number of seconds"));
  EXPECT_THAT(error_of(replace(kArm, "Frames: 3", "Frames: 2")),
              HasSubstr("take.bvh:21:1: the file declares 2 frames but has more"));
  EXPECT_THAT([] { (void)BvhClip::load("/nonexistent/take.bvh"); },
              ::testing::ThrowsMessage<BvhError>(HasSubstr("/nonexistent/take.bvh: cannot open the BVH file")));
}

TEST(Bvh, UnitsToMetres) {
  EXPECT_DOUBLE_EQ(units_to_metres("cm"), 0.01);
  EXPECT_DOUBLE_EQ(units_to_metres("inch"), 0.0254);
  EXPECT_THROW((void)units_to_metres("furlong"), selfsim::Error);
}

TEST(BvhCli, InfoPrintsJointsFramesAndRate) {
  auto dir = std::filesystem::temp_directory_path() / "selfsim_bvh_cli";
  std::filesystem::create_directories(dir);
  const auto file = dir / "arm.bvh";
  std::ofstream(file) << kArm;
  const std::string command = std::string(SELFSIM_CLI) + " bvh info " + file.string() + " --json";
  FILE* pipe = ::popen(command.c_str(), "r");
  std::string out;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  EXPECT_EQ(::pclose(pipe), 0);
  auto json = nlohmann::json::parse(out);
  EXPECT_EQ(json["frames"], 3);
  EXPECT_EQ(json["channels"], 9);
  EXPECT_EQ(json["joints"][1]["rotation_order"], "ZXY");
  EXPECT_EQ(json["root_path_max"], nlohmann::json::array({10.0, 91.0, 4.0}));
}
