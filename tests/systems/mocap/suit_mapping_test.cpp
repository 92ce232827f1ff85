// SuitMapping: a BVH skeleton's channels renamed to the suit's and converted to metres.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "selfsim/mocap/suit_mapping.hpp"

using namespace selfsim::mocap;

TEST(SuitMapping, KeepsMappedJointsConvertsPositionsAndDropsTheRest) {
  BvhClip clip;
  clip.add_joint("Hips", std::nullopt, Eigen::Vector3d::Zero(),
                 {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition, BvhChannel::Yrotation});
  clip.add_joint("Spine", 0, Eigen::Vector3d(0, 10, 0), {BvhChannel::Xrotation});
  clip.add_joint("RightArm", 1, Eigen::Vector3d(-10, 0, 0), {BvhChannel::Zrotation, BvhChannel::Xrotation});
  SuitMapping mapping(clip, {{"Hips", "pelvis"}, {"RightArm", "right_shoulder"}}, 0.01);
  EXPECT_THAT(*mapping.channels(),
              ::testing::ElementsAre("pelvis.Xposition", "pelvis.Yposition", "pelvis.Zposition", "pelvis.Yrotation",
                                     "right_shoulder.Zrotation", "right_shoulder.Xrotation"));
  std::vector<double> bvh = {100, 200, -50, 30, 5, 45, -10};
  std::vector<double> suit;
  mapping.apply(bvh, suit);
  EXPECT_THAT(suit, ::testing::ElementsAre(1.0, 2.0, -0.5, 30.0, 45.0, -10.0));
}

TEST(SuitMapping, EmptyMapKeepsEveryJointsName) {
  BvhClip clip;
  clip.add_joint("root", std::nullopt, Eigen::Vector3d::Zero(), {BvhChannel::Zrotation});
  SuitMapping mapping(clip, {}, 1.0);
  EXPECT_THAT(*mapping.channels(), ::testing::ElementsAre("root.Zrotation"));
}
