// Occlusion: a belief that a hand covers is not culled while it is covered (and so not
// re-created under a new id when the hand lifts), and is culled cull_after_s after the
// hand left it if it is still not seen; the hand may be a belief or a point given by
// set_occluders().
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "seen.hpp"
#include "selfsim/belief_system/belief_system.hpp"

using namespace selfsim;
using namespace selfsim::belief_system;
using selfsim::perception_system::PerceptCollection;

namespace {

using selfsim::belief_system::testing::seen;

PerceptCollection human_hand(double t, Eigen::Vector3d p) {
  PerceptCollection c = seen(t, "hand", p, "mocap");
  c.agent = "human";
  return c;
}

std::vector<std::string> culled(const std::vector<BeliefEvent>& events) {
  std::vector<std::string> out;
  for (const auto& e : events) {
    if (e.kind == BeliefEvent::Kind::Culled) out.push_back(e.id);
  }
  return out;
}

}  // namespace

TEST(Occlusion, ABeliefUnderTheHandIsNotCulledAndKeepsItsId) {
  BeliefSystemOptions o;
  o.cull_after_s = 0.3;
  BeliefSystem system(o);
  std::vector<BeliefEvent> events;
  const Eigen::Vector3d button(0.34, -0.17, 0.0);
  // Seen at 0, with the hand beside it; then the hand over it (0.05 m off in x, y, 0.1 m
  // above) for 1 s.
  const Eigen::Vector3d over = button + Eigen::Vector3d(0.05, 0.0, 0.1);
  std::vector<PerceptCollection> first = {seen(0.0, "button", button),
                                          human_hand(0.0, button + Eigen::Vector3d(0.12, 0.0, 0.1))};
  system.update(first, 0.0, events);
  for (int k = 1; k <= 10; ++k) {
    const double t = 0.1 * k;
    std::vector<PerceptCollection> now = {human_hand(t, over)};
    system.update(now, t, events);
    EXPECT_TRUE(system.covered("button_1")) << t;
  }
  EXPECT_THAT(culled(events), ::testing::IsEmpty());
  ASSERT_NE(system.find("button_1"), nullptr);
  EXPECT_FALSE(system.covered("hand_1"));  // a hand does not cover itself

  // The hand lifts; the button is seen again: the same belief, not a new one.
  std::vector<PerceptCollection> again = {seen(1.1, "button", button),
                                          human_hand(1.1, over + Eigen::Vector3d(0.1, 0.1, 0))};
  system.update(again, 1.1, events);
  EXPECT_EQ(system.find("button_1")->updates(), 2u);
  EXPECT_EQ(system.size(), 2u);
  EXPECT_THAT(culled(events), ::testing::IsEmpty());
}

TEST(Occlusion, AnUncoveredBeliefStillNotSeenIsCulledCullAfterLater) {
  BeliefSystemOptions o;
  o.cull_after_s = 0.25;
  BeliefSystem system(o);
  std::vector<BeliefEvent> events;
  const Eigen::Vector3d button(0.34, -0.17, 0.0);
  std::vector<PerceptCollection> first = {seen(0.0, "button", button)};
  system.update(first, 0.0, events);
  // The person's mapped hand (not a belief) covers it from 0.1 s to 1.0 s.
  for (int k = 1; k <= 20; ++k) {
    const double t = 0.1 * k;
    if (k <= 10)
      system.set_occluders({button + Eigen::Vector3d(0.0, 0.11, 0.15)});  // 0.11 m away in x, y: covered
    else
      system.set_occluders({button + Eigen::Vector3d(0.0, 0.13, 0.0)});  // 0.13 m away: not covered
    system.update({}, t, events);
    if (t < 1.25) {  // last covered at 1.0
      EXPECT_THAT(culled(events), ::testing::IsEmpty()) << t;
    } else {
      EXPECT_THAT(culled(events), ::testing::ElementsAre("button_1")) << t;
    }
  }
  EXPECT_EQ(system.find("button_1"), nullptr);
}

TEST(Occlusion, WithoutAHandOrWithRadiusZeroItIsCulledAsBefore) {
  for (double radius : {0.12, 0.0}) {
    BeliefSystemOptions o;
    o.cull_after_s = 0.3;
    o.occlusion_radius = radius;
    BeliefSystem system(o);
    std::vector<BeliefEvent> events;
    std::vector<PerceptCollection> first = {seen(0.0, "button", {0.3, 0.1, 0})};
    system.update(first, 0.0, events);
    if (radius == 0.0) system.set_occluders({Eigen::Vector3d(0.3, 0.1, 0.1)});
    system.update({}, 0.35, events);
    EXPECT_THAT(culled(events), ::testing::ElementsAre("button_1")) << radius;
  }
  BeliefSystemOptions bad;
  bad.occlusion_radius = -1;
  EXPECT_THROW(BeliefSystem{bad}, Error);
}
