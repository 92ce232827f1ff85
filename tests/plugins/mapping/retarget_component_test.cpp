// mapper.retarget as a component on Leo: suit frames named after a BVH skeleton's joints
// (positions in metres, the skeleton in centimetres) are retargeted as the Retargeter does
// on the file itself; the arms, torso and head are marked as mapped; a frame lacking a
// channel or holding a NaN is skipped and counted.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "../../support/component_rig.hpp"
#include "../../support/events.hpp"
#include "../../support/files.hpp"
#include "selfsim/mapping/other_body.hpp"
#include "selfsim/mapping/retarget.hpp"
#include "selfsim/mocap/bvh.hpp"
#include "selfsim/mocap/mocap_frame.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace {

using selfsim::RobotModelRef;
using selfsim::test_support::ComponentRig;
using ::testing::HasSubstr;

const std::string kPlugin = std::string(SELFSIM_PLUGIN_DIR) + "/selfsim_mapping.so";
const std::string kLeo = std::string(SELFSIM_SOURCE_DIR) + "/configs/robots/leo/leo.urdf";

// One BVH joint block: `inner` its children, or an End Site when there are none.
std::string joint(const std::string& name, const std::string& offset, const std::string& inner, bool root = false) {
  return std::string(root ? "ROOT " : "JOINT ") + name + "\n{\nOFFSET " + offset + "\nCHANNELS " +
         (root ? "6 Xposition Yposition Zposition " : "3 ") + "Zrotation Xrotation Yrotation\n" + inner +
         (inner.empty() ? "End Site\n{\nOFFSET 0 -5 0\n}\n" : "") + "}\n";
}

// A T-pose skeleton in Y-up centimetres, two frames: rest, then the right elbow bent.
std::string skeleton_text() {
  const auto arm = [](const std::string& side, double x) {
    const std::string s = std::to_string(x);
    return joint(side + "Shoulder", s.substr(0, s.find('.') + 2) + " 45 0",
                 joint(side + "Arm", std::to_string(x * 2) + " 0 0",
                       joint(side + "ForeArm", std::to_string(x * 6) + " 0 0",
                             joint(side + "Hand", std::to_string(x * 5.4) + " 0 0", ""))));
  };
  std::string h =
      "HIERARCHY\n" +
      joint("Hips", "0 0 0",
            joint("Spine", "0 20 0",
                  joint("Neck", "0 30 0", joint("Head", "0 10 0", "")) + arm("Left", 5.0) + arm("Right", -5.0)),
            true);
  std::string frames = "MOTION\nFrames: 2\nFrame Time: 0.01\n";
  const int channels = 6 + 3 * 11;
  std::string rest, bent;
  for (int i = 0; i < channels; ++i) rest += (i ? " 0" : "0");
  frames += rest + "\n";
  std::vector<double> v(channels, 0.0);
  v[1] = 100;
  v[6 + 3 * 9] = 70;  // the right forearm (the 11th joint, after the root's 6 channels): Zrotation 70 degrees
  for (int i = 0; i < channels; ++i) bent += (i ? " " : "") + std::to_string(v[static_cast<std::size_t>(i)]);
  return h + frames + bent + "\n";
}

TEST(RetargetComponent, MapsSuitFramesAsTheRetargeterMapsTheFile) {
  const auto dir = selfsim::test_support::scratch_dir("retarget_component");
  std::ofstream(dir / "skeleton.bvh") << skeleton_text();
  const auto clip = selfsim::mocap::BvhClip::load(dir / "skeleton.bvh");
  ASSERT_EQ(clip.joints()[10].name, "RightForeArm");

  ComponentRig rig(kPlugin, "mapper.retarget", {{"skeleton", (dir / "skeleton.bvh").string()}}, "retarget",
                   RobotModelRef{kLeo, {}});
  auto in = rig.produce<selfsim::mocap::MocapFrame>("mocap");
  auto out = rig.consume<selfsim::mapping::OtherJointState>("human.joint_state");
  auto names = std::make_shared<std::vector<std::string>>();
  for (const auto& j : clip.joints()) {
    for (const auto c : j.channels) names->push_back(j.name + "." + selfsim::mocap::to_string(c));
  }
  std::reverse(names->begin(), names->end());  // any order will do
  const auto frame_of = [&](std::size_t f) {
    selfsim::mocap::MocapFrame m;
    m.channels = names;
    for (const auto& name : *names) {
      const auto j = clip.find_joint(name.substr(0, name.find('.'))).value();
      const auto& joint = clip.joints()[j];
      for (std::size_t k = 0; k < joint.channels.size(); ++k) {
        if (name.ends_with(selfsim::mocap::to_string(joint.channels[k]))) {
          const double v = clip.frame(f)[joint.first_channel + k];
          m.values.push_back(selfsim::mocap::is_rotation(joint.channels[k]) ? v : v * 0.01);
        }
      }
    }
    return m;
  };
  rig.start();
  rig.tick(0, 0.01, [&] { in.post(frame_of(1)); });
  ASSERT_NE(out.latest(), nullptr);
  const auto model = std::make_shared<const selfsim::robot::RobotModel>(selfsim::robot::RobotModel::load(kLeo));
  selfsim::mapping::Retargeter direct(clip, model);
  Eigen::VectorXd expected;
  direct.map(clip.frame(1), expected);
  EXPECT_LT((out.latest()->positions - expected).cwiseAbs().maxCoeff(), 1e-9);
  const auto elbow = model->dof_index("right_elbow");
  EXPECT_GT(out.latest()->positions[static_cast<Eigen::Index>(elbow)], 0.5) << "the bent elbow";
  EXPECT_EQ(out.latest()->mapped[elbow], 1);
  EXPECT_EQ(out.latest()->mapped[model->dof_index("right_ear_pitch")], 0);

  rig.tick(1, 0.01, [&] {
    auto nan = frame_of(1);
    nan.values[3] = std::nan("");
    in.post(nan);
  });
  const auto dropped = selfsim::test_support::of_type(rig.events(), "mapping_dropped");
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_THAT(dropped[0].payload["problem"].get<std::string>(), HasSubstr("not a finite number"));
  std::filesystem::remove_all(dir);
}

}  // namespace
