// actions.face_babbling and mapper.face_nn on Leo with the virtual human: the session of
// configs/face_calibration.yaml writes one face map file per region (naming the robot,
// the region, the points and the hidden nodes); the contingency detector drops nearly every
// hold the person did not imitate (left unimitated, or a movement imitating nothing), while
// without it every hold trains the map; mapper.face_nn maps every face
// frame onto Leo's face joints, skips and counts a region whose point is NaN or missing,
// and refuses a file for another robot or region with a sentence naming the file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>

#include "../../support/component_rig.hpp"
#include "../../support/files.hpp"
#include "selfsim/config/config.hpp"
#include "selfsim/events/event_log.hpp"
#include "selfsim/mapping/other_body.hpp"
#include "selfsim/mocap/face_frame.hpp"
#include "selfsim/robot/robot_model.hpp"
#include "selfsim/runtime/runtime.hpp"

namespace {

namespace fs = std::filesystem;
using selfsim::RobotModelRef;
using selfsim::test_support::ComponentRig;
using ::testing::HasSubstr;

const std::string kPlugin = std::string(SELFSIM_PLUGIN_DIR) + "/selfsim_mapping.so";
const fs::path kSource = SELFSIM_SOURCE_DIR;
const std::string kLeo = (kSource / "configs/robots/leo/leo.urdf").string();
const std::vector<std::string> kRegions = {"right_eye_brow", "left_eye_brow", "mouth"};

struct Session {
  std::vector<selfsim::Event> events;
  fs::path dir;
};

// One face babbling session (two rounds of each region's poses) of one seeded person.
Session babble(bool contingency, const std::string& name) {
  Session out;
  out.dir = selfsim::test_support::scratch_dir(name);
  selfsim::Config config = selfsim::load_config((kSource / "configs/face_calibration.yaml").string());
  for (auto& c : config.components) {
    if (c.type != "actions.face_babbling") continue;
    selfsim::override_param(c, "rounds", 2);
    selfsim::override_param(c, "contingency", contingency);
    selfsim::override_param(c, "out", (out.dir / "{robot}_{region}_face_nn.yaml").string());
  }
  selfsim::EventLog events;
  events.add_listener([&](const selfsim::Event& e) { out.events.push_back(e); });
  selfsim::RuntimeOptions options;
  options.seed = 3;
  selfsim::Runtime runtime(std::move(config), events, options);
  runtime.prepare();
  runtime.run();
  return out;
}

const Session& with_detector() {
  static const Session s = babble(true, "face_babbling_on");
  return s;
}

std::vector<selfsim::Event> of_type(const std::vector<selfsim::Event>& events, const std::string& type) {
  std::vector<selfsim::Event> out;
  std::copy_if(events.begin(), events.end(), std::back_inserter(out),
               [&](const selfsim::Event& e) { return e.type == type; });
  return out;
}

TEST(FaceBabblingComponent, EachRegionsMapIsSavedNamingRobotRegionPointsAndHiddenNodes) {
  const Session& s = with_detector();
  const auto results = of_type(s.events, "face_calibration_result");
  EXPECT_TRUE(of_type(s.events, "face_calibration_failed").empty());
  ASSERT_EQ(results.size(), 3u);
  for (const auto& r : results) {
    const std::string region = r.payload["region"];
    const fs::path file = s.dir / ("leo_" + region + "_face_nn.yaml");
    EXPECT_EQ(r.payload["file"], file.string());
    const std::string text = selfsim::test_support::read_text(file);
    EXPECT_THAT(text, HasSubstr("robot: leo"));
    EXPECT_THAT(text, HasSubstr("region: " + region));
    EXPECT_THAT(text, HasSubstr("points: ["));
    EXPECT_THAT(text, HasSubstr("joints: ["));
    EXPECT_THAT(text, HasSubstr("hidden: 7"));
    EXPECT_GE(r.payload["samples"].get<int>(), 2) << region;
    EXPECT_EQ(r.payload["held"], 8) << "two rounds of four poses";
  }
  const auto steps = of_type(s.events, "babbling_pose");
  EXPECT_EQ(steps.size(), 3u * (1 + 8)) << "a wiggle and eight holds per region";
}

// The truth: which regions the person followed at each moment (the virtual human's events).
std::set<std::string> following_at(const std::vector<selfsim::Event>& events, double t) {
  std::set<std::string> now;
  for (const auto& e : events) {
    if (e.t > t) break;
    if (e.type == "human_face_imitation_changed") {
      now.clear();
      for (const auto& r : e.payload["regions"]) now.insert(r.get<std::string>());
    }
  }
  return now;
}

// The detector drops what the person did not imitate: holds left unimitated and movements
// that imitated nothing. Not always (thesis 3.1.4): a distraction that happens to end just as
// the robot moves looks like an answer.
TEST(FaceBabblingComponent, TheDetectorDropsTheHoldsThePersonDidNotImitate) {
  const Session& s = with_detector();
  std::size_t contingent = 0, contingent_unimitated = 0, held = 0, held_unimitated = 0;
  for (const auto& e : of_type(s.events, "face_babbling_sample")) {
    const bool imitated = following_at(s.events, e.t).count(e.payload["region"].get<std::string>()) > 0;
    if (e.payload["kind"] == "contingent") {
      ++contingent;
      contingent_unimitated += !imitated;
    } else {
      ++held;
      held_unimitated += !imitated;
    }
  }
  EXPECT_GE(contingent, 6u);
  EXPECT_LE(contingent_unimitated, contingent / 8) << "nearly every contingent sample is an imitation";
  EXPECT_GE(held_unimitated, held / 4) << "while a quarter of the holds or more were not imitated";
  EXPECT_FALSE(of_type(s.events, "human_face_distraction").empty()) << "and the person moved without imitating";
}

TEST(FaceBabblingComponent, WithoutTheDetectorEveryHoldTrainsTheMap) {
  const Session s = babble(false, "face_babbling_off");
  const auto results = of_type(s.events, "face_calibration_result");
  ASSERT_EQ(results.size(), 3u);
  for (const auto& r : results) {
    EXPECT_EQ(r.payload["contingency"], false);
    EXPECT_EQ(r.payload["samples"], r.payload["held"]);
  }
  fs::remove_all(s.dir);
}

// A face tracker frame of the virtual human's 19 points, neutral, at the image's centre.
selfsim::mocap::FaceFrame neutral_frame(double t) {
  static const auto names = std::make_shared<const std::vector<std::string>>(std::vector<std::string>{
      "left_brow_inner", "left_brow_middle", "left_brow_outer", "right_brow_inner", "right_brow_middle",
      "right_brow_outer", "left_eye_inner", "left_eye_outer", "left_upper_lid", "left_lower_lid", "right_eye_inner",
      "right_eye_outer", "right_upper_lid", "right_lower_lid", "left_mouth_corner", "right_mouth_corner", "upper_lip",
      "lower_lip", "nose_tip"});
  const std::vector<Eigen::Vector2d> shape = {
      {0.08, -0.19},  {0.20, -0.235}, {0.32, -0.205}, {-0.08, -0.19}, {-0.20, -0.235}, {-0.32, -0.205}, {0.09, -0.08},
      {0.31, -0.085}, {0.20, -0.115}, {0.20, -0.055}, {-0.09, -0.08}, {-0.31, -0.085}, {-0.20, -0.115}, {-0.20, -0.055},
      {0.17, 0.27},   {-0.17, 0.27},  {0.0, 0.235},   {0.0, 0.31},    {0.0, 0.10}};
  selfsim::mocap::FaceFrame f;
  f.t = t;
  f.names = names;
  for (const auto& p : shape) f.points.push_back(Eigen::Vector2d(320, 240) + 110.0 * p);
  return f;
}

std::vector<std::string> map_files(const Session& s) {
  std::vector<std::string> files;
  for (const auto& region : kRegions) files.push_back((s.dir / ("leo_" + region + "_face_nn.yaml")).string());
  return files;
}

TEST(FaceMapperComponent, MapsEveryFrameOntoLeosFaceJointsAndCountsABrokenRegion) {
  ComponentRig rig(kPlugin, "mapper.face_nn", {{"mappings", map_files(with_detector())}}, "face_mapper",
                   RobotModelRef{kLeo, {}});
  auto face = rig.produce<selfsim::mocap::FaceFrame>("face");
  auto joints = rig.consume<selfsim::mapping::OtherJointState>("human.face_joint_state");
  rig.start();
  rig.tick(1, 0.03, [&] { face.post(neutral_frame(0.03)); });
  ASSERT_EQ(joints.events().size(), 1u);
  const auto model = selfsim::robot::RobotModel::load(kLeo);
  const auto& mapped = joints.latest()->mapped;
  for (const char* joint : {"right_brow_inner", "left_upper_eyelid", "jaw"}) {
    EXPECT_EQ(mapped[model.dof_index(joint)], 1) << joint;
  }
  EXPECT_EQ(mapped[model.dof_index("right_elbow")], 0) << "the face map drives the face only";
  EXPECT_TRUE(joints.latest()->positions.allFinite());

  auto broken = neutral_frame(0.06);
  broken.points[16].y() = std::numeric_limits<double>::quiet_NaN();  // upper_lip
  rig.tick(2, 0.03, [&] { face.post(broken); });
  ASSERT_EQ(joints.events().size(), 1u) << "the brows are still mapped";
  EXPECT_EQ(joints.latest()->mapped[model.dof_index("jaw")], 0);
  EXPECT_EQ(joints.latest()->mapped[model.dof_index("left_brow_inner")], 1);
  const auto dropped = rig.events();
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0].type, "face_mapping_dropped");
  EXPECT_EQ(dropped[0].payload["region"], "mouth");
  EXPECT_EQ(dropped[0].payload["dropped"], 1);
  EXPECT_EQ(dropped[0].payload["problem"], "point 'upper_lip' is not finite");

  auto partial = neutral_frame(0.09);
  auto names = *partial.names;
  names.erase(names.begin() + 13);  // right_lower_lid
  partial.points.erase(partial.points.begin() + 13);
  partial.names = std::make_shared<const std::vector<std::string>>(names);
  rig.tick(3, 0.03, [&] { face.post(partial); });
  EXPECT_EQ(joints.latest()->mapped[model.dof_index("right_brow_inner")], 0);
  ASSERT_FALSE(rig.events().empty());
  EXPECT_EQ(rig.events().back().payload["problem"], "the frame lacks point 'right_lower_lid'");
}

TEST(FaceMapperComponent, ReadsEachMappedFaceAsABlendOfLeosExpressions) {
  const std::vector<std::string> expressions = {"rest", "babble_mouth_1", "babble_right_eye_brow_1"};
  ComponentRig rig(kPlugin, "mapper.face_nn",
                   {{"mappings", map_files(with_detector())},
                    {"graph", (kSource / "configs/robots/leo/posegraph.yaml").string()},
                    {"expressions", expressions}},
                   "face_mapper", RobotModelRef{kLeo, {}});
  auto face = rig.produce<selfsim::mocap::FaceFrame>("face");
  rig.start();
  rig.tick(1, 0.03, [&] { face.post(neutral_frame(0.03)); });
  const auto events = rig.events();
  ASSERT_EQ(events.size(), 1u);
  const auto& e = events[0];
  EXPECT_EQ(e.type, "face_expression");
  double sum = 0.0;
  for (const auto& name : expressions) {
    const double w = e.payload["weights"][name];
    EXPECT_GE(w, 0.0) << name;
    sum += w;
  }
  EXPECT_NEAR(sum, 1.0, 1e-6);
  EXPECT_THAT(expressions, ::testing::Contains(e.payload["strongest"].get<std::string>()));
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(FaceMapperComponent, AFileForAnotherRobotOrRegionIsRefusedNamingTheFile) {
  const auto dir = selfsim::test_support::scratch_dir("face_mapper_refusals");
  std::string text = selfsim::test_support::read_text(map_files(with_detector())[2]);
  const auto replace = [](std::string s, const std::string& from, const std::string& to) {
    return s.replace(s.find(from), from.size(), to);
  };
  std::ofstream(dir / "baxter.yaml") << replace(text, "robot: leo", "robot: baxter");
  std::ofstream(dir / "tail.yaml") << replace(text, "region: mouth", "region: tail");
  const auto rig = [&](const fs::path& file) {
    ComponentRig r(kPlugin, "mapper.face_nn", {{"mappings", std::vector<std::string>{file.string()}}}, "fm",
                   RobotModelRef{kLeo, {}});
  };
  EXPECT_THAT(error_of([&] { rig(dir / "baxter.yaml"); }),
              HasSubstr((dir / "baxter.yaml").string() + " is a face map for robot 'baxter', but the robot is 'leo'"));
  EXPECT_THAT(error_of([&] { rig(dir / "tail.yaml"); }),
              HasSubstr((dir / "tail.yaml").string() +
                        " is a face map of region 'tail', which is not one of this robot's face regions"));
  EXPECT_THAT(error_of([&] {
                ComponentRig(kPlugin, "mapper.face_nn", nlohmann::json::object(), "fm", RobotModelRef{kLeo, {}});
              }),
              HasSubstr("needs at least one face map file in 'mappings'"));
  fs::remove_all(dir);
}

}  // namespace
