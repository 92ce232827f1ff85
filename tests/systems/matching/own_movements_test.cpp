// OwnMovements on Leo's repertoire: every movement a person can perform has parts cut by the
// pause segmenter (a push is cut at its hold on the button) and every run of consecutive
// parts is a model too, the push blend is sampled over its parameters, wiggles are left
// out, a movement the effectors do not follow is listed as still, and a movement the graph
// lacks is refused by name.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "leo_test_util.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim::matching {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::leo;

TEST(OwnMovements, LeosRepertoireIsEveryMovementButTheWigglesInGraphOrder) {
  EXPECT_THAT(leo().movements->movement_names(), ElementsAre("push", "point", "wave", "reach", "nod", "shrug"));
  EXPECT_TRUE(leo().movements->still().empty());
}

TEST(OwnMovements, APushIsCutAtItsHoldOnTheButtonAndEveryRunOfItsPartsIsAModelToo) {
  std::map<motor_system::PoseParameters, std::vector<const OwnMovementPart*>> pushes;
  for (const auto& p : leo().movements->parts()) {
    if (p.movement == "push" && p.part == p.last_part) pushes[p.parameters].push_back(&p);
  }
  ASSERT_EQ(pushes.size(), 25u);
  for (const auto& [parameters, singles] : pushes) {
    ASSERT_GE(singles.size(), 2u);
    // The part that ends lowest ends on the button; the next one starts there, after the hold.
    std::size_t pressed = 0;
    for (std::size_t i = 1; i < singles.size(); ++i) {
      if (singles[i]->samples.back().points[0].z() < singles[pressed]->samples.back().points[0].z()) pressed = i;
    }
    ASSERT_LT(pressed + 1, singles.size());
    const auto& on = singles[pressed]->samples.back();
    const auto& off = singles[pressed + 1]->samples.front();
    EXPECT_LT((on.points[0] - off.points[0]).norm(), 0.01);
    EXPECT_GE(off.time - on.time, 0.2) << "the 0.3 s hold is between them";
    // Runs: a part for each i <= j of consecutive parts (at most max_run long).
    std::size_t runs = 0;
    for (const auto& p : leo().movements->parts()) {
      if (p.movement == "push" && p.parameters == parameters) {
        ++runs;
        EXPECT_DOUBLE_EQ(p.start, singles[p.part]->start);
        EXPECT_DOUBLE_EQ(p.end, singles[p.last_part]->end);
      }
    }
    const std::size_t n = singles.size();
    EXPECT_EQ(runs, n * (n + 1) / 2);  // fewer parts than max_run
  }
}

TEST(OwnMovements, TheBlendedPushIsSampledOnAGridOverItsWholeRange) {
  std::set<std::pair<double, double>> grid;
  for (const auto& p : leo().movements->parts()) {
    if (p.movement == "push") grid.insert({p.parameters.at("x"), p.parameters.at("y")});
  }
  ASSERT_EQ(grid.size(), 25u);
  EXPECT_DOUBLE_EQ(grid.begin()->first, 0.22);
  EXPECT_DOUBLE_EQ(grid.rbegin()->first, 0.36);
}

TEST(OwnMovements, AMovementTheEffectorsDoNotFollowIsStill) {
  OwnMovementOptions options;
  options.movements = {"wiggle_ears", "wave"};
  const auto m = OwnMovements::build(*leo().graph, leo().model, options);
  EXPECT_THAT(m.movement_names(), ElementsAre("wave"));
  EXPECT_THAT(m.still(), ElementsAre("wiggle_ears"));
}

TEST(OwnMovements, RefusesAMovementTheGraphLacksNamingTheNearest) {
  OwnMovementOptions options;
  options.movements = {"wavee"};
  try {
    (void)OwnMovements::build(*leo().graph, leo().model, options);
    FAIL();
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no movement 'wavee' (did you mean 'wave'?)"));
  }
}

}  // namespace
}  // namespace selfsim::matching
