// segmenter.pause as a component: the person's effectors in, a reach cut into one chunk
// with motion_started and motion_paused giving its span, the ongoing chunk posted every
// tick it grows and the completed one once, the segmenter's options shared under its
// output channel's name, and a NaN sample dropped with a sentence and a count.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "../../support/component_rig.hpp"
#include "../../support/events.hpp"
#include "selfsim/mapping/other_body.hpp"
#include "selfsim/segmentation/pause_segmenter.hpp"

namespace {

using selfsim::mapping::OtherEffectors;
using selfsim::segmentation::MotionChunk;
using selfsim::test_support::ComponentRig;
using selfsim::test_support::of_type;
using ::testing::HasSubstr;

const std::string kPlugin = std::string(SELFSIM_PLUGIN_DIR) + "/selfsim_segmentation.so";

// The right hand still for 1 s, a 0.3 m reach in 1 s (minimum jerk), still for 1 s.
Eigen::Vector3d hand_at(double t) {
  const double tau = std::clamp(t - 1.0, 0.0, 1.0);
  const double s = 10 * std::pow(tau, 3) - 15 * std::pow(tau, 4) + 6 * std::pow(tau, 5);
  return Eigen::Vector3d(0.2 + 0.3 * s, -0.15, 0.17);
}

TEST(SegmenterComponent, CutsAReachIntoOneChunkAndSaysWhenItStartedAndPaused) {
  ComponentRig rig(kPlugin, "segmenter.pause", {});
  auto in = rig.produce<OtherEffectors>("human.effectors");
  auto out = rig.consume<MotionChunk>("human.motion");
  ASSERT_NE(rig.services().find<selfsim::segmentation::PauseOptions>("human.motion"), nullptr);
  std::size_t ongoing = 0, complete = 0;
  for (std::uint64_t k = 0; k < 300; ++k) {
    rig.tick(k, 0.01, [&] {
      OtherEffectors e;
      e.time = static_cast<double>(k) * 0.01;
      e.right_hand = hand_at(e.time);
      e.left_hand = Eigen::Vector3d(0.2, 0.15, 0.17);
      e.head = Eigen::Vector3d(0.0, 0.0, 0.5);
      in.post(e);
    });
    for (const auto& c : out.events()) (c.complete ? complete : ongoing) += 1;
  }
  const auto events = rig.events();
  const auto started = of_type(events, "motion_started");
  const auto paused = of_type(events, "motion_paused");
  ASSERT_EQ(started.size(), 1u);
  ASSERT_EQ(paused.size(), 1u);
  EXPECT_NEAR(paused[0].payload["start"].get<double>(), 1.0, 0.15);
  EXPECT_NEAR(paused[0].payload["end"].get<double>(), 2.0, 0.15);
  EXPECT_GT(ongoing, 60u);
  EXPECT_EQ(complete, 1u);
  ASSERT_NE(out.latest(), nullptr);
  EXPECT_TRUE(out.latest()->complete);
  EXPECT_EQ(out.latest()->count, paused[0].payload["samples"].get<std::size_t>());
}

TEST(SegmenterComponent, ANaNSampleIsDroppedWithASentenceAndCounted) {
  ComponentRig rig(kPlugin, "segmenter.pause", {{"report_every", 1}});
  auto in = rig.produce<OtherEffectors>("human.effectors");
  for (std::uint64_t k = 0; k < 3; ++k) {
    rig.tick(k, 0.01, [&] {
      OtherEffectors e;
      e.time = static_cast<double>(k) * 0.01;
      if (k == 1) e.head.x() = std::numeric_limits<double>::quiet_NaN();
      in.post(e);
    });
  }
  const auto dropped = of_type(rig.events(), "segmentation_dropped");
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_THAT(dropped[0].payload["problem"].get<std::string>(), HasSubstr("non-finite"));
  EXPECT_EQ(dropped[0].payload["dropped"].get<std::size_t>(), 1u);
}

}  // namespace
