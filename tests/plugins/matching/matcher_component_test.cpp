// matcher.dtw and matcher.movement_axis as components on Leo: they build Leo's own
// movements from the pose graph the motor plugin shares, follow a segmenter's chunks of a
// performance of Leo's wave, and say so (motion_candidate while it grows, one decision per
// chunk, motion_judged at the pause; the DTW matcher: wave, also on its output channel); a
// run without the pose graph is refused naming who provides it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../../support/component_rig.hpp"
#include "../../support/events.hpp"
#include "../../systems/matching/leo_test_util.hpp"
#include "selfsim/config/config.hpp"
#include "selfsim/events/event_log.hpp"
#include "selfsim/matching/recognizer.hpp"
#include "selfsim/motor_system/pose_graph_service.hpp"
#include "selfsim/runtime/runtime.hpp"
#include "selfsim/segmentation/pause_segmenter.hpp"

namespace {

using selfsim::Services;
using selfsim::matching::ChunkVerdict;
using selfsim::matching::testing::leo;
using selfsim::matching::testing::perform;
using selfsim::segmentation::MotionChunk;
using selfsim::segmentation::PauseOptions;
using selfsim::test_support::ComponentRig;
using selfsim::test_support::of_type;
using ::testing::HasSubstr;

const std::string kPlugin = std::string(SELFSIM_PLUGIN_DIR) + "/selfsim_matching.so";

void provide_leo(Services& services) {
  services.put(std::make_shared<selfsim::motor_system::PoseGraphService>(
      selfsim::motor_system::PoseGraphService{leo().graph, leo().model, 0.8, "posegraph.yaml"}));
  services.put(std::make_shared<PauseOptions>(), "human.motion");
}

class MatcherComponent : public ::testing::TestWithParam<std::string> {};

TEST_P(MatcherComponent, FollowsTheSegmentersChunksOfAWaveAndSaysItIsLeosWave) {
  ComponentRig rig(kPlugin, GetParam(), {}, "matcher", {}, provide_leo);
  rig.start();
  auto in = rig.produce<MotionChunk>("human.motion");
  auto out = rig.consume<ChunkVerdict>("human.recognition");
  selfsim::segmentation::PauseSegmenter segmenter;
  const auto samples = perform("wave", {});
  std::uint64_t k = 0;
  for (const auto& s : samples) {
    const auto step = segmenter.add(s);
    rig.tick(k++, 0.01, [&] {
      if (step != selfsim::segmentation::SegmentStep::Still && step != selfsim::segmentation::SegmentStep::Rejected) {
        in.post(segmenter.chunk());
      }
    });
  }
  const auto events = rig.events();
  const auto judged = of_type(events, "motion_judged");
  ASSERT_FALSE(judged.empty());
  EXPECT_FALSE(of_type(events, "motion_candidate").empty());
  EXPECT_EQ(judged.size(), of_type(events, "motion_recognized").size() + of_type(events, "motion_unknown").size());
  if (GetParam() == "matcher.dtw") {
    for (const auto& j : judged) EXPECT_EQ(j.payload["final"], "wave") << j.payload.dump();
    const auto recognized = of_type(events, "motion_recognized");
    ASSERT_EQ(recognized.size(), judged.size());
    for (const auto& r : recognized) {
      EXPECT_EQ(r.payload["movement"], "wave");
      EXPECT_EQ(r.payload["matcher"], "dtw");
    }
    ASSERT_NE(out.latest(), nullptr);
    EXPECT_EQ(out.latest()->movement, "wave");
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, MatcherComponent, ::testing::Values("matcher.dtw", "matcher.movement_axis"));

TEST(MatcherComponentConfig, ARunWithoutThePoseGraphIsRefusedNamingWhoProvidesIt) {
  selfsim::EventLog log;
  auto config = selfsim::load_config(std::string(SELFSIM_SOURCE_DIR) + "/configs/recognition.yaml");
  std::erase_if(config.components, [](const auto& c) { return c.type == "motor.pose_graph"; });
  try {
    selfsim::Runtime runtime(std::move(config), log);
    runtime.prepare();
    FAIL() << "prepared";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("PoseGraphService"));
    EXPECT_THAT(e.what(), HasSubstr("motor.pose_graph provides it"));
  }
}

}  // namespace
