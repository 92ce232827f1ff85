// belief.system with world_view: the run's segmentable_actions::WorldView is its beliefs
// (with the task knowledge's classes and locks, and a history), refused beside another
// provider; with human_effectors the human's hand is the person's mapped right hand placed
// by human_frame, and the person's hands keep what they cover from being culled.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>

#include "../../support/component_rig.hpp"
#include "../../support/files.hpp"
#include "selfsim/belief_system/belief_system.hpp"
#include "selfsim/mapping/other_body.hpp"
#include "selfsim/perception_system/percept_datum.hpp"
#include "selfsim/segmentable_actions/world_view.hpp"

namespace {

namespace sa = selfsim::segmentable_actions;
using selfsim::mapping::OtherEffectors;
using selfsim::perception_system::PerceptCollection;
using selfsim::test_support::ComponentRig;
using ::testing::HasSubstr;

const std::string kPlugin = std::string(SELFSIM_PLUGIN_DIR) + "/selfsim_belief.so";
const std::string kTask = std::string(SELFSIM_SOURCE_DIR) + "/configs/task/buttons.yaml";

PerceptCollection button(double t, const std::string& colour, Eigen::Vector3d p, bool lit) {
  PerceptCollection c;
  c.sensor = "camera";
  c.t = t;
  c.object_class = "button";
  c.colour_name = colour;
  c.lit = lit;
  c.position = p;
  c.evaluations = {{"visual", 1.0}, {"button", 1.0}};
  return c;
}

std::vector<std::string> culled(const std::vector<selfsim::Event>& events) {
  std::vector<std::string> out;
  for (const auto& e : events) {
    if (e.type == "belief_culled") out.push_back(e.payload.value("id", ""));
  }
  return out;
}

}  // namespace

TEST(BeliefWorldViewComponent, ProvidesTheWorldViewOfItsBeliefsWithTheTaskKnowledge) {
  ComponentRig rig(kPlugin, "belief.system", {{"world_view", true}, {"task_knowledge", kTask}}, "beliefs");
  auto in = rig.produce<PerceptCollection>("collections");
  auto world = rig.services().find<sa::WorldView>("");
  ASSERT_NE(world, nullptr);
  EXPECT_TRUE(world->keeps_history());
  for (std::uint64_t k = 0; k < 10; ++k) {
    rig.tick(k, 0.1, [&] {
      const double t = 0.1 * static_cast<double>(k);
      in.post(button(t, "red", {0.27, -0.06, 0}, k < 5));  // red goes dark at 0.5 s
      in.post(button(t, "blue", {0.34, -0.17, 0}, false));
      in.post(button(t, "green", {0.36, -0.30, 0}, false));
    });
  }
  std::vector<std::string> ids;
  world->visit([&](const sa::WorldObject& o) { ids.push_back(o.id + ":" + o.object_class); });
  EXPECT_THAT(ids, ::testing::ElementsAre("blue:button", "green:button", "red:lock"));
  const sa::WorldObject* red = world->find("red");
  const sa::WorldObject* blue = world->find("blue");
  ASSERT_TRUE(red && blue);
  EXPECT_EQ(red->relation("locks")->id, "blue");
  EXPECT_EQ(blue->relation("lock_of")->id, "red");
  EXPECT_FALSE(blue->flag("locked"));
  EXPECT_TRUE(world->at(0.35)->find("blue")->flag("locked"));  // while red was lit
  EXPECT_FALSE(world->agent(sa::Agent::Human));                // no hand perceived
}

TEST(BeliefWorldViewComponent, WithoutWorldViewItProvidesNone) {
  ComponentRig rig(kPlugin, "belief.system", {}, "beliefs");
  EXPECT_EQ(rig.services().find<sa::WorldView>(""), nullptr);
  EXPECT_NE(rig.services().find<selfsim::belief_system::BeliefSystem>("beliefs"), nullptr);
}

TEST(BeliefWorldViewComponent, RefusesToShareASecondWorldView) {
  auto other = std::make_shared<sa::WorldSnapshot>();
  try {
    ComponentRig rig(kPlugin, "belief.system", {{"world_view", true}}, "beliefs", {},
                     [&](selfsim::Services& s) { s.provide<sa::WorldView>(other, "", "world", "world.virtual"); });
    FAIL() << "no error";
  } catch (const selfsim::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("belief.system 'beliefs' cannot share its world view: another component already "
                                    "shares the segmentable_actions::WorldView; set world_view: false on one of them"));
  }
}

TEST(BeliefWorldViewComponent, TheHumansHandIsTheMappedRightHandPlacedAcrossTheTable) {
  ComponentRig rig(kPlugin, "belief.system",
                   {{"world_view", true}, {"human_effectors", "human.effectors"}, {"human_reach", 0.7}}, "beliefs");
  auto effectors = rig.produce<OtherEffectors>("human.effectors");
  rig.tick(0, 0.1, [&] {
    OtherEffectors e;
    e.right_hand = Eigen::Vector3d(0.3, -0.15, 0.17);  // the robot's right, in its own body
    e.left_hand = Eigen::Vector3d(0.3, 0.15, 0.17);
    e.head = Eigen::Vector3d(0.0, 0.0, 0.5);
    effectors.publish(e);
  });
  auto world = rig.services().find<sa::WorldView>("");
  auto human = world->agent(sa::Agent::Human);
  ASSERT_TRUE(human);
  // The person stands at x = 1.2 facing the robot: a mirror, so the right hand is on the
  // robot's left (y > 0), 0.3 m in front of the person.
  EXPECT_TRUE(human->hand.isApprox(Eigen::Vector3d(0.9, 0.15, 0.17), 1e-12)) << human->hand.transpose();
  EXPECT_TRUE(human->base.isApprox(Eigen::Vector3d(1.2, 0.0, 0.0), 1e-12)) << human->base.transpose();
  EXPECT_DOUBLE_EQ(human->reach, 0.7);
  EXPECT_FALSE(world->agent(sa::Agent::Robot));
}

TEST(BeliefWorldViewComponent, AHumanFrameOfItsOwnPlacesTheHand) {
  ComponentRig rig(kPlugin, "belief.system",
                   {{"world_view", true},
                    {"human_effectors", "human.effectors"},
                    {"human_frame", {{"position", {1.0, 0.1, 0.05}}, {"yaw", std::numbers::pi / 2}}}},
                   "beliefs");
  auto effectors = rig.produce<OtherEffectors>("human.effectors");
  rig.tick(0, 0.1, [&] {
    OtherEffectors e;
    e.right_hand = Eigen::Vector3d(0.3, -0.15, 0.17);
    effectors.publish(e);
  });
  auto human = rig.services().find<sa::WorldView>("")->agent(sa::Agent::Human);
  ASSERT_TRUE(human);
  EXPECT_TRUE(human->hand.isApprox(Eigen::Vector3d(1.15, 0.4, 0.22), 1e-12)) << human->hand.transpose();
}

TEST(BeliefWorldViewComponent, TheMappedHandKeepsTheButtonItCoversUntilItGoesStale) {
  ComponentRig rig(kPlugin, "belief.system",
                   {{"world_view", true}, {"human_effectors", "human.effectors"}, {"cull_after_s", 0.25}}, "beliefs");
  auto in = rig.produce<PerceptCollection>("collections");
  auto effectors = rig.produce<OtherEffectors>("human.effectors");
  auto world = rig.services().find<sa::WorldView>("");
  // Blue, seen at 0; from 0.1 s to 1 s the person's right hand is over it (world (0.34,
  // -0.17): other body (0.86, 0.17)) and the camera does not see it; then the mapping
  // stops (the last effectors stay on the channel, going stale).
  for (std::uint64_t k = 0; k <= 20; ++k) {
    rig.tick(k, 0.1, [&] {
      if (k == 0) in.post(button(0.0, "blue", {0.34, -0.17, 0}, false));
      if (k >= 1 && k <= 10) {
        OtherEffectors e;
        e.time = 0.1 * static_cast<double>(k);
        e.right_hand = Eigen::Vector3d(0.86, 0.17 + 0.001 * static_cast<double>(k), 0.1);
        e.left_hand = Eigen::Vector3d(0.3, -0.15, 0.17);
        effectors.publish(e);
      }
    });
    if (k <= 10) {
      EXPECT_THAT(culled(rig.events()), ::testing::IsEmpty()) << k;
      EXPECT_NE(world->find("button_1"), nullptr) << k;
    }
    if (k == 10) {
      ASSERT_TRUE(world->agent(sa::Agent::Human));
    }
  }
  // Stale effectors: no human, and the uncovered button is culled.
  EXPECT_FALSE(world->agent(sa::Agent::Human));
  EXPECT_THAT(culled(rig.events()), ::testing::ElementsAre("button_1"));
  EXPECT_EQ(world->find("button_1"), nullptr);
}

TEST(BeliefWorldViewComponent, RefusesAHumanFrameWithAnUnknownKey) {
  try {
    ComponentRig rig(kPlugin, "belief.system", {{"human_frame", {{"positon", {1.0, 0.0, 0.0}}}}}, "beliefs");
    FAIL() << "no error";
  } catch (const selfsim::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("belief.system 'beliefs': human_frame has an unknown key 'positon' (did you "
                                    "mean 'position'?)"));
  }
}

TEST(BeliefWorldViewComponent, RefusesAMalformedTaskKnowledgeFileAtItsLine) {
  const auto file = selfsim::test_support::scratch_dir("belief_task") / "task.yaml";
  std::ofstream(file) << "objects:\n  red: {class: lock, locks: bleu}\n  blue: {class: button}\n";
  try {
    ComponentRig rig(kPlugin, "belief.system", {{"world_view", true}, {"task_knowledge", file.string()}}, "beliefs");
    FAIL() << "no error";
  } catch (const selfsim::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(file.string() +
                                    ":2:29: 'locks' of colour 'red' names colour 'bleu', which is not in 'objects' "
                                    "(did you mean 'blue'?)"));
  }
}
