// BVH files as other software writes them. Four files in tests/systems/mocap/data/ follow the
// conventions of the CMU conversions, Mixamo through MotionBuilder, Axis Neuron and Blender.
// BvhClip and `selfsim bvh info --json` must both read them: skeletons with namespaced or dotted
// names, each exporter's rotation order and channel layout, frame rates, units, and the forward
// kinematics of the rest frame. A few more spellings (names with spaces, odd number forms, a root
// with no channels) are tested inline.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "selfsim/mocap/bvh.hpp"

using ::testing::ElementsAre;
using ::testing::ElementsAreArray;
using ::testing::HasSubstr;
using namespace selfsim::mocap;

namespace {

std::string data_file(const std::string& name) {
  return std::string(SELFSIM_SOURCE_DIR) + "/tests/systems/mocap/data/" + name;
}

std::vector<std::string> joint_names(const BvhClip& clip) {
  std::vector<std::string> names;
  for (const auto& j : clip.joints()) names.push_back(j.name);
  return names;
}

std::vector<BvhChannel> channels_of(std::initializer_list<const char*> names) {
  std::vector<BvhChannel> out;
  for (const char* n : names) out.push_back(*channel_from_string(n));
  return out;
}

std::vector<BvhChannel> positions_then(const std::vector<BvhChannel>& rotations) {
  std::vector<BvhChannel> out = channels_of({"Xposition", "Yposition", "Zposition"});
  out.insert(out.end(), rotations.begin(), rotations.end());
  return out;
}

std::size_t joint(const BvhClip& clip, const std::string& name) {
  const auto index = clip.find_joint(name);
  EXPECT_TRUE(index.has_value()) << "no joint '" << name << "'";
  return index.value_or(0);
}

std::string parent_name(const BvhClip& clip, const std::string& name) {
  const auto& j = clip.joints()[joint(clip, name)];
  return j.parent ? clip.joints()[*j.parent].name : std::string("(none)");
}

Eigen::Vector3d first_three(std::span<const double> values, std::size_t at = 0) {
  return {values[at], values[at + 1], values[at + 2]};
}

// The joint's rotation channels composed in the order the file lists them, written out
// independently of the parser: "Zrotation Xrotation Yrotation" is Rz * Rx * Ry.
Eigen::Matrix3d listed_rotation(const BvhJoint& j, std::span<const double> frame) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (std::size_t k = 0; k < j.channels.size(); ++k) {
    const double radians = frame[j.first_channel + k] * M_PI / 180.0;
    switch (j.channels[k]) {
      case BvhChannel::Xrotation:
        r = r * Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitX()).toRotationMatrix();
        break;
      case BvhChannel::Yrotation:
        r = r * Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitY()).toRotationMatrix();
        break;
      case BvhChannel::Zrotation:
        r = r * Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        break;
      default:
        break;
    }
  }
  return r;
}

// The twin of a left-side joint's name in each exporter's spelling, or "" for other joints.
std::string right_twin(const std::string& name) {
  if (auto at = name.find("Left"); at != std::string::npos) return std::string(name).replace(at, 4, "Right");
  if (auto at = name.find("LHip"); at != std::string::npos) return std::string(name).replace(at, 4, "RHip");
  if (name.size() > 2 && name.ends_with(".L")) return name.substr(0, name.size() - 2) + ".R";
  return "";
}

std::size_t common_ancestor(const BvhClip& clip, std::size_t a, std::size_t b) {
  std::vector<std::size_t> chain;
  for (std::optional<std::size_t> p = a; p; p = clip.joints()[*p].parent) chain.push_back(*p);
  for (std::optional<std::size_t> p = b; p; p = clip.joints()[*p].parent) {
    if (std::find(chain.begin(), chain.end(), *p) != chain.end()) return *p;
  }
  ADD_FAILURE() << "joints " << a << " and " << b << " have no common ancestor";
  return 0;
}

// In a T-pose with every rotation zero, each left joint (and its end site) is its right twin
// mirrored (x -> -x) about the joint where the two limbs branch. Returns how many pairs it checked.
std::size_t expect_mirrored_limbs(const BvhClip& clip, std::size_t frame) {
  const auto global = clip.global_transforms(frame);
  const Eigen::DiagonalMatrix<double, 3> mirror(-1.0, 1.0, 1.0);
  std::size_t pairs = 0;
  for (std::size_t l = 0; l < clip.joints().size(); ++l) {
    const std::string twin = right_twin(clip.joints()[l].name);
    if (twin.empty()) continue;
    const std::size_t r = joint(clip, twin);
    const Eigen::Vector3d branch = global[common_ancestor(clip, l, r)].translation();
    const Eigen::Vector3d left = global[l].translation() - branch;
    const Eigen::Vector3d right = global[r].translation() - branch;
    EXPECT_TRUE(left.isApprox(mirror * right, 1e-9))
        << clip.joints()[l].name << " at " << left.transpose() << ", " << twin << " at " << right.transpose();
    EXPECT_GE(left.x(), 0.0) << clip.joints()[l].name << " should be on the +x side";
    EXPECT_EQ(clip.joints()[l].end_site.has_value(), clip.joints()[r].end_site.has_value()) << twin;
    if (clip.joints()[l].end_site && clip.joints()[r].end_site) {
      const Eigen::Vector3d left_tip = global[l] * *clip.joints()[l].end_site - branch;
      const Eigen::Vector3d right_tip = global[r] * *clip.joints()[r].end_site - branch;
      EXPECT_TRUE(left_tip.isApprox(mirror * right_tip, 1e-9)) << clip.joints()[l].name << "'s end site";
    }
    ++pairs;
  }
  return pairs;
}

// With no position channels below the root, each joint of a frame sits at its parent's
// transform applied to its OFFSET.
void expect_children_at_parent_times_offset(const BvhClip& clip, std::size_t frame) {
  const auto global = clip.global_transforms(frame);
  for (std::size_t j = 0; j < clip.joints().size(); ++j) {
    const BvhJoint& joint = clip.joints()[j];
    if (!joint.parent || joint.channels.size() != 3) continue;
    const Eigen::Vector3d expected = global[*joint.parent] * joint.offset;
    EXPECT_TRUE(global[j].translation().isApprox(expected, 1e-9))
        << joint.name << " at " << global[j].translation().transpose() << ", expected " << expected.transpose();
  }
}

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double tolerance,
                 const std::string& what) {
  EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), tolerance)
      << what << ": " << actual.transpose() << ", expected " << expected.transpose();
}

struct CommandResult {
  int status = -1;
  std::string out;
};

CommandResult run(const std::string& command) {
  CommandResult result;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) {
    ADD_FAILURE() << "cannot run " << command;
    return result;
  }
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.out.append(buffer, n);
  const int status = ::pclose(pipe);
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

const std::vector<std::string> kCmuJoints = {
    "Hips",          "LHipJoint", "LeftUpLeg",    "LeftLeg",      "LeftFoot",  "LeftToeBase", "RHipJoint",
    "RightUpLeg",    "RightLeg",  "RightFoot",    "RightToeBase", "LowerBack", "Spine",       "Spine1",
    "Neck",          "Neck1",     "Head",         "LeftShoulder", "LeftArm",   "LeftForeArm", "LeftHand",
    "RightShoulder", "RightArm",  "RightForeArm", "RightHand"};

const std::vector<std::string> kMixamoJoints = {
    "mixamorig:Hips",     "mixamorig:Spine",        "mixamorig:Spine1",       "mixamorig:Spine2",
    "mixamorig:Neck",     "mixamorig:Head",         "mixamorig:HeadTop_End",  "mixamorig:LeftShoulder",
    "mixamorig:LeftArm",  "mixamorig:LeftForeArm",  "mixamorig:LeftHand",     "mixamorig:RightShoulder",
    "mixamorig:RightArm", "mixamorig:RightForeArm", "mixamorig:RightHand",    "mixamorig:RightUpLeg",
    "mixamorig:RightLeg", "mixamorig:RightFoot",    "mixamorig:RightToeBase", "mixamorig:LeftUpLeg",
    "mixamorig:LeftLeg",  "mixamorig:LeftFoot",     "mixamorig:LeftToeBase"};

const std::vector<std::string> kAxisNeuronJoints = {
    "Hips",     "RightUpLeg",   "RightLeg",  "RightFoot",    "LeftUpLeg", "LeftLeg",     "LeftFoot",
    "Spine",    "Spine1",       "Spine2",    "Spine3",       "Neck",      "Head",        "RightShoulder",
    "RightArm", "RightForeArm", "RightHand", "LeftShoulder", "LeftArm",   "LeftForeArm", "LeftHand"};

const std::vector<std::string> kBlenderJoints = {"spine",      "spine.001",   "spine.002",   "spine.003", "spine.004",
                                                 "spine.005",  "shoulder.L",  "upper_arm.L", "forearm.L", "hand.L",
                                                 "shoulder.R", "upper_arm.R", "forearm.R",   "hand.R",    "thigh.L",
                                                 "shin.L",     "foot.L",      "thigh.R",     "shin.R",    "foot.R"};

}  // namespace

// ---------------------------------------------------------------------------------------------
// CMU conversions: Hips/LHipJoint/LowerBack, ZYX everywhere, 120 Hz, roughly inches.

TEST(BvhCmuStyle, ReadsTheSkeletonChannelsAndFrames) {
  const BvhClip clip = BvhClip::load(data_file("cmu_style.bvh"));
  EXPECT_THAT(joint_names(clip), ElementsAreArray(kCmuJoints));
  const auto zyx = channels_of({"Zrotation", "Yrotation", "Xrotation"});
  EXPECT_EQ(clip.joints()[0].channels, positions_then(zyx));
  for (const auto& j : clip.joints()) {
    EXPECT_EQ(j.rotation_order(), "ZYX") << j.name;
    if (j.parent) {
      EXPECT_EQ(j.channels, zyx) << j.name;
    }
  }
  EXPECT_EQ(parent_name(clip, "LeftShoulder"), "Spine1");
  EXPECT_EQ(parent_name(clip, "Neck"), "Spine1");
  EXPECT_EQ(parent_name(clip, "LeftUpLeg"), "LHipJoint");
  EXPECT_EQ(clip.joints()[joint(clip, "LHipJoint")].offset, Eigen::Vector3d::Zero());  // written "0 0 0"
  EXPECT_EQ(clip.joints()[joint(clip, "LeftLeg")].offset, Eigen::Vector3d(2.59720, -7.13576, 0.0));
  EXPECT_EQ(clip.joints()[joint(clip, "LeftToeBase")].end_site, Eigen::Vector3d(0.0, 0.0, 1.11249));
  EXPECT_FALSE(clip.joints()[joint(clip, "LeftFoot")].end_site.has_value());
  EXPECT_EQ(clip.channel_count(), 6u + 24u * 3u);
  EXPECT_EQ(clip.frame_count(), 12u);  // the blank line at the end is not a frame
  EXPECT_DOUBLE_EQ(clip.frame_time(), 0.0083333);
  EXPECT_NEAR(clip.frame_rate(), 120.0, 0.01);
  EXPECT_EQ(first_three(clip.frame(0)), Eigen::Vector3d(7.4882, 16.9814, -35.4705));
}

TEST(BvhCmuStyle, RestFrameIsAMirroredTPose) {
  const BvhClip clip = BvhClip::load(data_file("cmu_style.bvh"));
  EXPECT_EQ(expect_mirrored_limbs(clip, 0), 9u);
  expect_children_at_parent_times_offset(clip, 0);
  const auto global = clip.global_transforms(0);
  // Arms straight out: the hand is the shoulder plus the arm's three offsets.
  const Eigen::Vector3d shoulder = global[joint(clip, "LeftShoulder")].translation();
  expect_near(global[joint(clip, "LeftHand")].translation() - shoulder,
              Eigen::Vector3d(3.36241 + 4.98300 + 3.48356, 1.20089, -0.31121), 1e-9, "left hand from the shoulder");
}

TEST(BvhCmuStyle, WalkingFrameAppliesZyxToEachJoint) {
  const BvhClip clip = BvhClip::load(data_file("cmu_style.bvh"));
  const std::size_t f = 7;
  for (const char* name : {"Hips", "LeftUpLeg", "LeftForeArm", "RightHand"}) {
    const std::size_t j = joint(clip, name);
    EXPECT_TRUE(clip.local_transform(f, j).linear().isApprox(listed_rotation(clip.joints()[j], clip.frame(f)), 1e-12))
        << name;
  }
  expect_children_at_parent_times_offset(clip, f);
}

TEST(BvhCmuStyle, RootPathInMetresFromInches) {
  const BvhClip clip = BvhClip::load(data_file("cmu_style.bvh"));
  const double scale = units_to_metres("inch");
  const auto [lo, hi] = clip.root_path_bounds();
  expect_near(lo * scale, Eigen::Vector3d(7.3976, 16.8136, -35.4705) * 0.0254, 1e-12, "lowest root position");
  expect_near(hi * scale, Eigen::Vector3d(7.5788, 17.0252, -33.1198) * 0.0254, 1e-12, "highest root position");
}

// ---------------------------------------------------------------------------------------------
// Mixamo through MotionBuilder: namespaced names, ZXY, centimetres, 30 Hz, %g values.

TEST(BvhMixamoStyle, ReadsNamespacedJointsAndTheirChannels) {
  const BvhClip clip = BvhClip::load(data_file("mixamo_style.bvh"));
  EXPECT_THAT(joint_names(clip), ElementsAreArray(kMixamoJoints));
  EXPECT_EQ(clip.find_joint("mixamorig:LeftArm"), 8u);
  EXPECT_FALSE(clip.find_joint("LeftArm").has_value());  // the namespace is part of the name
  EXPECT_EQ(parent_name(clip, "mixamorig:LeftShoulder"), "mixamorig:Spine2");
  EXPECT_EQ(parent_name(clip, "mixamorig:LeftUpLeg"), "mixamorig:Hips");
  const auto zxy = channels_of({"Zrotation", "Xrotation", "Yrotation"});
  EXPECT_EQ(clip.joints()[0].channels, positions_then(zxy));
  for (const auto& j : clip.joints()) {
    EXPECT_EQ(j.rotation_order(), "ZXY") << j.name;
    if (j.parent) {
      EXPECT_EQ(j.channels, zxy) << j.name;
    }
  }
  EXPECT_EQ(clip.joints()[0].offset, Eigen::Vector3d::Zero());                // written "0.00 0.00 0.00"
  EXPECT_EQ(clip.joints()[1].offset, Eigen::Vector3d(0.0, 9.9566, -0.7912));  // tab-separated
  EXPECT_EQ(clip.joints()[joint(clip, "mixamorig:HeadTop_End")].end_site, Eigen::Vector3d::Zero());
  EXPECT_EQ(clip.channel_count(), 6u + 22u * 3u);
  EXPECT_EQ(clip.frame_count(), 10u);
  EXPECT_NEAR(clip.frame_rate(), 30.0, 1e-3);
  EXPECT_EQ(first_three(clip.frame(0)), Eigen::Vector3d(-0.2399, 100.419, 0.5224));
}

TEST(BvhMixamoStyle, ReadsExponentValuesExactly) {
  const BvhClip clip = BvhClip::load(data_file("mixamo_style.bvh"));
  const std::size_t at = clip.joints()[joint(clip, "mixamorig:HeadTop_End")].first_channel;
  EXPECT_EQ(first_three(clip.frame(1), at), Eigen::Vector3d(-8.53774e-07, 2.5e-05, 1.19209e-07));
  EXPECT_EQ(first_three(clip.frame(3), at), Eigen::Vector3d(1.2e-05, -3.41509e-06, 0.0));
}

TEST(BvhMixamoStyle, RestFrameIsAMirroredTPoseAndFramesApplyZxy) {
  const BvhClip clip = BvhClip::load(data_file("mixamo_style.bvh"));
  EXPECT_EQ(expect_mirrored_limbs(clip, 0), 8u);
  expect_children_at_parent_times_offset(clip, 0);
  const std::size_t f = 4;
  for (const char* name : {"mixamorig:Hips", "mixamorig:LeftArm", "mixamorig:RightForeArm", "mixamorig:LeftFoot"}) {
    const std::size_t j = joint(clip, name);
    EXPECT_TRUE(clip.local_transform(f, j).linear().isApprox(listed_rotation(clip.joints()[j], clip.frame(f)), 1e-12))
        << name;
  }
  expect_children_at_parent_times_offset(clip, f);
}

TEST(BvhMixamoStyle, RootPathInMetresFromCentimetres) {
  const BvhClip clip = BvhClip::load(data_file("mixamo_style.bvh"));
  const double scale = units_to_metres("cm");
  const auto [lo, hi] = clip.root_path_bounds();
  expect_near(lo * scale, Eigen::Vector3d(-0.0164281, 0.978551, 0.005224), 1e-12, "lowest root position");
  expect_near(hi * scale, Eigen::Vector3d(0.0116301, 1.00419, 0.393907), 1e-12, "highest root position");
}

// ---------------------------------------------------------------------------------------------
// Axis Neuron: six channels on every joint, YXZ, centimetres, 60 Hz, CRLF.

TEST(BvhAxisNeuronStyle, ReadsSixChannelsOnEveryJoint) {
  const BvhClip clip = BvhClip::load(data_file("axis_neuron_style.bvh"));
  EXPECT_THAT(joint_names(clip), ElementsAreArray(kAxisNeuronJoints));
  const auto six = positions_then(channels_of({"Yrotation", "Xrotation", "Zrotation"}));
  for (std::size_t j = 0; j < clip.joints().size(); ++j) {
    EXPECT_EQ(clip.joints()[j].channels, six) << clip.joints()[j].name;
    EXPECT_EQ(clip.joints()[j].rotation_order(), "YXZ") << clip.joints()[j].name;
    EXPECT_EQ(clip.joints()[j].first_channel, 6 * j) << clip.joints()[j].name;
  }
  EXPECT_EQ(parent_name(clip, "RightShoulder"), "Spine3");
  EXPECT_EQ(clip.joints()[0].offset, Eigen::Vector3d(0.0, 96.412, 0.0));
  EXPECT_EQ(clip.joints()[joint(clip, "RightFoot")].end_site, Eigen::Vector3d(0.0, -7.9, 17.3));
  EXPECT_EQ(clip.channel_count(), 21u * 6u);
  EXPECT_EQ(clip.frame_count(), 8u);
  EXPECT_NEAR(clip.frame_rate(), 60.0, 0.01);
  EXPECT_EQ(first_three(clip.frame(0)), Eigen::Vector3d(0.0, 96.412, 0.0));
}

TEST(BvhAxisNeuronStyle, ChildPositionChannelsRepeatTheirOffsets) {
  // How Axis Neuron writes "with displacement": a child's position channels are its
  // translation from the parent, which for a rigid skeleton is its OFFSET in every frame.
  const BvhClip clip = BvhClip::load(data_file("axis_neuron_style.bvh"));
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    for (const auto& j : clip.joints()) {
      if (j.parent) {
        EXPECT_EQ(first_three(clip.frame(f), j.first_channel), j.offset) << j.name << " in frame " << f;
      }
    }
  }
}

TEST(BvhAxisNeuronStyle, RestFrameIsMirroredAndFramesApplyYxz) {
  const BvhClip clip = BvhClip::load(data_file("axis_neuron_style.bvh"));
  EXPECT_EQ(expect_mirrored_limbs(clip, 0), 7u);
  const std::size_t f = 5;
  for (const char* name : {"Hips", "RightForeArm", "LeftUpLeg", "Head"}) {
    const std::size_t j = joint(clip, name);
    EXPECT_TRUE(clip.local_transform(f, j).linear().isApprox(listed_rotation(clip.joints()[j], clip.frame(f)), 1e-12))
        << name;
  }
}

// Axis Neuron's position channels repeat each joint's OFFSET: a position channel replaces
// its coordinate of the offset (bvh.hpp), so each joint sits at parent + offset, not twice.
TEST(BvhAxisNeuronStyle, RestFramePlacesEachJointAtParentPlusOffset) {
  const BvhClip clip = BvhClip::load(data_file("axis_neuron_style.bvh"));
  const auto global = clip.global_transforms(0);
  expect_near(global[0].translation(), Eigen::Vector3d(0.0, 96.412, 0.0), 1e-9, "hips");
  for (std::size_t j = 1; j < clip.joints().size(); ++j) {
    const BvhJoint& joint = clip.joints()[j];
    expect_near(global[j].translation(), global[*joint.parent].translation() + joint.offset, 1e-9, joint.name);
  }
  const std::size_t foot = joint(clip, "LeftFoot");
  EXPECT_NEAR((global[foot] * *clip.joints()[foot].end_site).y(), 0.98, 1e-9);  // toes just above the floor
  const double scale = units_to_metres("cm");
  const auto [lo, hi] = clip.root_path_bounds();
  expect_near(lo * scale, Eigen::Vector3d(-0.01377, 0.9452, 0.0), 1e-12, "lowest root position");
  expect_near(hi * scale, Eigen::Vector3d(0.02201, 0.96412, 0.15729), 1e-12, "highest root position");
}

// ---------------------------------------------------------------------------------------------
// Blender: dotted names, 6 channels on unconnected bones, XYZ and YZX, metres, 24 fps.

TEST(BvhBlenderStyle, ReadsConnectedAndUnconnectedBones) {
  const BvhClip clip = BvhClip::load(data_file("blender_style.bvh"));
  EXPECT_THAT(joint_names(clip), ElementsAreArray(kBlenderJoints));
  const std::vector<std::size_t> counts = {6, 3, 3, 3, 3, 3, 6, 6, 3, 3, 6, 6, 3, 3, 6, 3, 3, 6, 3, 3};
  const auto xyz = channels_of({"Xrotation", "Yrotation", "Zrotation"});
  const auto yzx = channels_of({"Yrotation", "Zrotation", "Xrotation"});
  std::size_t first = 0;
  for (std::size_t j = 0; j < clip.joints().size(); ++j) {
    const BvhJoint& joint = clip.joints()[j];
    const bool forearm = joint.name.starts_with("forearm.");
    EXPECT_EQ(joint.rotation_order(), forearm ? "YZX" : "XYZ") << joint.name;
    const auto& rotations = forearm ? yzx : xyz;
    EXPECT_EQ(joint.channels, counts[j] == 6 ? positions_then(rotations) : rotations) << joint.name;
    EXPECT_EQ(joint.first_channel, first) << joint.name;
    first += counts[j];
  }
  EXPECT_EQ(parent_name(clip, "thigh.L"), "spine");
  EXPECT_EQ(parent_name(clip, "shoulder.R"), "spine.003");
  EXPECT_EQ(clip.joints()[0].offset, Eigen::Vector3d(0.0, 0.02481, 0.98214));  // the root's rest head
  expect_near(*clip.joints()[joint(clip, "hand.L")].end_site, Eigen::Vector3d(0.08913, -0.00132, 0.0), 1e-12,
              "hand.L's end site");
  EXPECT_EQ(clip.channel_count(), 81u);
  EXPECT_EQ(clip.frame_count(), 20u);  // the last frame has no newline after it
  EXPECT_NEAR(clip.frame_rate(), 24.0, 0.01);
  EXPECT_EQ(first_three(clip.frame(0)), Eigen::Vector3d(0.0, 0.02481, 0.98214));
  EXPECT_EQ(clip.frame(0)[3], 0.0);  // written "-0.000000"
  const auto last = clip.frame(19);
  EXPECT_DOUBLE_EQ(last[last.size() - 1], -1.351367);
}

TEST(BvhBlenderStyle, RestFrameIsMirroredAndFramesApplyEachBonesOrder) {
  const BvhClip clip = BvhClip::load(data_file("blender_style.bvh"));
  EXPECT_EQ(expect_mirrored_limbs(clip, 0), 7u);
  const std::size_t f = 9;
  for (const char* name : {"spine", "forearm.L", "forearm.R", "thigh.R", "hand.L"}) {
    const std::size_t j = joint(clip, name);
    EXPECT_TRUE(clip.local_transform(f, j).linear().isApprox(listed_rotation(clip.joints()[j], clip.frame(f)), 1e-12))
        << name;
  }
  expect_children_at_parent_times_offset(clip, f);  // the connected bones
}

// Blender writes absolute positions (the root's rest head is both its OFFSET and its
// channels); read as a replacement, every bone starts at its rest head.
TEST(BvhBlenderStyle, RestFramePlacesEveryBoneAtItsRestHead) {
  const BvhClip clip = BvhClip::load(data_file("blender_style.bvh"));
  const auto global = clip.global_transforms(0);
  const std::vector<std::pair<std::string, Eigen::Vector3d>> heads = {
      {"spine", {0.0, 0.02481, 0.98214}},           {"spine.005", {0.0, -0.00723, 1.60029}},
      {"upper_arm.L", {0.18124, 0.02102, 1.43421}}, {"hand.L", {0.72418, 0.01493, 1.43421}},
      {"thigh.R", {-0.09824, 0.02309, 0.94213}},    {"foot.R", {-0.09824, 0.03152, 0.08417}}};
  for (const auto& [name, head] : heads) expect_near(global[joint(clip, name)].translation(), head, 1e-5, name);
  const double scale = units_to_metres("m");
  const auto [lo, hi] = clip.root_path_bounds();
  expect_near(lo * scale, Eigen::Vector3d(-0.018728, -0.92747, 0.960733), 1e-12, "lowest root position");
  expect_near(hi * scale, Eigen::Vector3d(0.018728, 0.02481, 0.98214), 1e-12, "highest root position");
}

// ---------------------------------------------------------------------------------------------
// `selfsim bvh info` reads every file the same way BvhClip does.

struct ExporterFile {
  const char* file;
  std::size_t joints;
  std::size_t channels;
  std::size_t frames;
  double rate_hz;
};

void PrintTo(const ExporterFile& file, std::ostream* out) { *out << file.file; }

class BvhInfoOnExporterFiles : public ::testing::TestWithParam<ExporterFile> {};

TEST_P(BvhInfoOnExporterFiles, JsonMatchesTheParsedClip) {
  const ExporterFile& expected = GetParam();
  const std::string file = data_file(expected.file);
  const BvhClip clip = BvhClip::load(file);
  const CommandResult info = run(std::string(SELFSIM_CLI) + " bvh info '" + file + "' --json");
  ASSERT_EQ(info.status, 0) << info.out;
  const auto json = nlohmann::json::parse(info.out);
  EXPECT_EQ(json["frames"], expected.frames);
  EXPECT_EQ(json["channels"], expected.channels);
  EXPECT_NEAR(json["frame_rate_hz"].get<double>(), expected.rate_hz, 0.01);
  EXPECT_EQ(json["frame_time_s"].get<double>(), clip.frame_time());
  ASSERT_EQ(json["joints"].size(), expected.joints);
  ASSERT_EQ(clip.joints().size(), expected.joints);
  for (std::size_t j = 0; j < expected.joints; ++j) {
    const auto& entry = json["joints"][j];
    const BvhJoint& joint = clip.joints()[j];
    EXPECT_EQ(entry["name"], joint.name);
    EXPECT_EQ(entry["parent"], joint.parent ? nlohmann::json(clip.joints()[*joint.parent].name) : nlohmann::json());
    EXPECT_EQ(entry["rotation_order"], joint.rotation_order()) << joint.name;
    ASSERT_EQ(entry["channels"].size(), joint.channels.size()) << joint.name;
    for (std::size_t k = 0; k < joint.channels.size(); ++k)
      EXPECT_EQ(entry["channels"][k], to_string(joint.channels[k]));
    EXPECT_EQ(entry["offset"], nlohmann::json::array({joint.offset.x(), joint.offset.y(), joint.offset.z()}));
    EXPECT_EQ(entry.contains("end_site"), joint.end_site.has_value()) << joint.name;
  }
  const auto [lo, hi] = clip.root_path_bounds();
  EXPECT_EQ(json["root_path_min"], nlohmann::json::array({lo.x(), lo.y(), lo.z()}));
  EXPECT_EQ(json["root_path_max"], nlohmann::json::array({hi.x(), hi.y(), hi.z()}));

  const CommandResult text = run(std::string(SELFSIM_CLI) + " bvh info '" + file + "'");
  ASSERT_EQ(text.status, 0) << text.out;
  EXPECT_THAT(text.out, HasSubstr(std::to_string(expected.joints) + " joints, " + std::to_string(expected.channels) +
                                  " channels, " + std::to_string(expected.frames) + " frames at "));
  EXPECT_THAT(text.out, HasSubstr(clip.joints().back().name));
}

INSTANTIATE_TEST_SUITE_P(Exporters, BvhInfoOnExporterFiles,
                         ::testing::Values(ExporterFile{"cmu_style.bvh", 25, 78, 12, 120.0},
                                           ExporterFile{"mixamo_style.bvh", 23, 72, 10, 30.0},
                                           ExporterFile{"axis_neuron_style.bvh", 21, 126, 8, 60.0},
                                           ExporterFile{"blender_style.bvh", 20, 81, 20, 24.0}),
                         [](const ::testing::TestParamInfo<ExporterFile>& param) {
                           std::string name = param.param.file;
                           return name.substr(0, name.find('.'));
                         });

// ---------------------------------------------------------------------------------------------
// Other spellings seen in the wild.

TEST(BvhOtherSpellings, JointNamesWithSpaces) {
  // 3ds Max's Biped and hand-named rigs put spaces in joint names.
  const char* text =
      "HIERARCHY\nROOT Bip01\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
      "Yrotation\n"
      "\tJOINT Bip01 L Thigh\n\t{\n\t\tOFFSET 8.5 -3 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tJOINT Bip01 L Calf{\n\t\t\tOFFSET 0 -40 0\n\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\t\tEnd Site\n\t\t\t{\n\t\t\t\tOFFSET 0 -42 0\n\t\t\t}\n\t\t}\n\t}\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.033333\n0 90 0 0 0 0 1 2 3 4 5 6\n";
  const BvhClip clip = BvhClip::parse(text, "biped.bvh");
  EXPECT_THAT(joint_names(clip), ElementsAre("Bip01", "Bip01 L Thigh", "Bip01 L Calf"));
  EXPECT_EQ(clip.joints()[1].offset, Eigen::Vector3d(8.5, -3, 0));
  EXPECT_EQ(clip.joints()[2].parent, 1u);
  const BvhClip again = BvhClip::parse(clip.to_text(), "again.bvh");
  EXPECT_EQ(joint_names(again), joint_names(clip));
}

TEST(BvhOtherSpellings, NumbersAndHeaderSpacing) {
  // Leading and trailing decimal points, an explicit plus, upper-case exponents, and tabs
  // after "Frames:" and "Frame Time:".
  const char* text =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET .5 -0 +1.\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation "
      "Yrotation\n}\n"
      "MOTION\nFrames:\t2\nFrame Time:\t.0083333\n"
      "+2.5 -.25 5. 1.5E-03 -0 1e+02\n\t1 2 3 4 5 6\t\n";
  const BvhClip clip = BvhClip::parse(text, "numbers.bvh");
  EXPECT_EQ(clip.joints()[0].offset, Eigen::Vector3d(0.5, 0.0, 1.0));
  EXPECT_DOUBLE_EQ(clip.frame_time(), 0.0083333);
  EXPECT_THAT(std::vector<double>(clip.frame(0).begin(), clip.frame(0).end()),
              ElementsAre(2.5, -0.25, 5.0, 1.5e-3, 0.0, 100.0));
  EXPECT_EQ(clip.frame_count(), 2u);
}

TEST(BvhOtherSpellings, RootWithoutChannels) {
  // Blender wraps an armature with several root bones in a root of its own, "__0", that has
  // no channels.
  const char* text =
      "HIERARCHY\nROOT __0\n{\n\tOFFSET 0.0 0.0 0.0\n\tCHANNELS 0\n"
      "\tJOINT body\n\t{\n\t\tOFFSET 0.000000 0.000000 1.000000\n\t\tCHANNELS 6 Xposition Yposition Zposition "
      "Xrotation Yrotation Zrotation\n"
      "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0.000000 0.000000 0.500000\n\t\t}\n\t}\n"
      "\tJOINT prop\n\t{\n\t\tOFFSET 1.000000 0.000000 0.000000\n\t\tCHANNELS 3 Xrotation Yrotation Zrotation\n\t}\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.041667\n0.000000 0.000000 1.000000 0.000000 0.000000 90.000000 0.000000 "
      "0.000000 0.000000 \n";
  const BvhClip clip = BvhClip::parse(text, "two_bones.bvh");
  ASSERT_EQ(clip.joints().size(), 3u);
  EXPECT_TRUE(clip.joints()[0].channels.empty());
  EXPECT_EQ(clip.joints()[0].rotation_order(), "");
  EXPECT_EQ(clip.joints()[1].first_channel, 0u);
  EXPECT_EQ(clip.joints()[2].first_channel, 6u);
  EXPECT_EQ(clip.channel_count(), 9u);
  EXPECT_EQ(clip.frame(0)[5], 90.0);
}
