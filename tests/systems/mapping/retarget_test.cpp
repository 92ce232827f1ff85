// Retargeting any humanoid BVH skeleton onto Leo: one person's motion written in three
// conventions (Hips/Shoulder_L/UpperArm_L/LowerArm_L/Hand_L in Y-up centimetres,
// LeftShoulder/LeftArm/LeftForeArm/LeftHand in Z-up metres, the virtual human's
// right_shoulder/right_elbow/right_wrist with every bone's rest offset along x) gives the
// same Leo joints; Leo's upper arm and forearm point where the person's do; the torso's
// lean and turn follow the spine; a skeleton without arms is refused with a sentence.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <map>

#include "selfsim/mapping/retarget.hpp"
#include "selfsim/mocap/bvh.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace {

namespace mapping = selfsim::mapping;
namespace mocap = selfsim::mocap;
using ::testing::HasSubstr;

std::shared_ptr<const selfsim::robot::RobotModel> leo() {
  static const auto model = std::make_shared<const selfsim::robot::RobotModel>(
      selfsim::robot::RobotModel::load(std::filesystem::path(SELFSIM_SOURCE_DIR) / "configs/robots/leo/leo.urdf"));
  return model;
}

// One pose of the person in its own frame (x forward, y left, z up, metres).
struct Pose {
  Eigen::Vector3d right_upper, right_fore, right_hand;  // unit directions
  Eigen::Vector3d left_upper, left_fore, left_hand;
  double lean = 0.0, turn = 0.0;  // the torso's, about the hips (rad)
};

std::map<std::string, Eigen::Vector3d> positions(const Pose& pose) {
  const Eigen::Matrix3d torso =
      (Eigen::AngleAxisd(pose.turn, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pose.lean, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
  const Eigen::Vector3d hips(0, 0, 1.0);
  std::map<std::string, Eigen::Vector3d> p;
  p["hips"] = hips;
  p["spine"] = hips + torso * Eigen::Vector3d(0, 0, 0.2);
  p["neck"] = hips + torso * Eigen::Vector3d(0, 0, 0.5);
  p["head"] = hips + torso * Eigen::Vector3d(0.02, 0, 0.62);
  p["left_hip"] = hips + Eigen::Vector3d(0, 0.1, -0.05);
  p["right_hip"] = hips + Eigen::Vector3d(0, -0.1, -0.05);
  p["left_knee"] = p["left_hip"] + Eigen::Vector3d(0, 0, -0.45);
  p["right_knee"] = p["right_hip"] + Eigen::Vector3d(0, 0, -0.45);
  for (const auto& [side, sign] : {std::pair{"left", 1.0}, std::pair{"right", -1.0}}) {
    const std::string s = side;
    const bool left = s == "left";
    p[s + "_clavicle"] = hips + torso * Eigen::Vector3d(0, sign * 0.05, 0.45);
    p[s + "_shoulder"] = hips + torso * Eigen::Vector3d(0, sign * 0.19, 0.45);
    p[s + "_elbow"] = p[s + "_shoulder"] + 0.30 * (torso * (left ? pose.left_upper : pose.right_upper)).normalized();
    p[s + "_wrist"] = p[s + "_elbow"] + 0.27 * (torso * (left ? pose.left_fore : pose.right_fore)).normalized();
    p[s + "_hand_end"] = p[s + "_wrist"] + 0.09 * (torso * (left ? pose.left_hand : pose.right_hand)).normalized();
  }
  return p;
}

struct Convention {
  std::map<std::string, std::string> names;  // our part -> the file's joint name
  Eigen::Matrix3d axes;                      // file = scale * axes * ours
  double scale = 1.0;
  bool offsets_along_x = false;  // rest offsets that are no T-pose
};

const std::vector<std::pair<std::string, std::string>> kHierarchy = {{"hips", ""},
                                                                     {"spine", "hips"},
                                                                     {"neck", "spine"},
                                                                     {"head", "neck"},
                                                                     {"left_clavicle", "spine"},
                                                                     {"left_shoulder", "left_clavicle"},
                                                                     {"left_elbow", "left_shoulder"},
                                                                     {"left_wrist", "left_elbow"},
                                                                     {"left_hand_end", "left_wrist"},
                                                                     {"right_clavicle", "spine"},
                                                                     {"right_shoulder", "right_clavicle"},
                                                                     {"right_elbow", "right_shoulder"},
                                                                     {"right_wrist", "right_elbow"},
                                                                     {"right_hand_end", "right_wrist"},
                                                                     {"left_hip", "hips"},
                                                                     {"left_knee", "left_hip"},
                                                                     {"right_hip", "hips"},
                                                                     {"right_knee", "right_hip"}};

// The poses as BVH text in `c`: every joint with position channels (its place relative to
// its parent) and rotations left at zero, as some exporters write them.
mocap::BvhClip clip_of(const std::vector<Pose>& poses, const Convention& c) {
  mocap::BvhClip clip;
  using C = mocap::BvhChannel;
  const std::vector<C> channels = {C::Xposition, C::Yposition, C::Zposition, C::Zrotation, C::Xrotation, C::Yrotation};
  std::map<std::string, std::size_t> index;
  const auto rest = positions(poses.front());
  for (const auto& [part, parent] : kHierarchy) {
    Eigen::Vector3d offset =
        c.offsets_along_x
            ? Eigen::Vector3d(7.0, 0, 0)
            : Eigen::Vector3d(c.scale * c.axes *
                              (rest.at(part) - (parent.empty() ? Eigen::Vector3d::Zero() : rest.at(parent))));
    index[part] = clip.add_joint(c.names.at(part), parent.empty() ? std::nullopt : std::optional(index.at(parent)),
                                 offset, channels);
  }
  clip.set_frame_time(0.01);
  std::string text = clip.to_text();
  text = text.substr(0, text.find("Frames:"));
  text += "Frames: " + std::to_string(poses.size()) + "\nFrame Time: 0.01\n";
  for (const auto& pose : poses) {
    const auto p = positions(pose);
    for (const auto& [part, parent] : kHierarchy) {
      const Eigen::Vector3d local =
          c.scale * c.axes * (p.at(part) - (parent.empty() ? Eigen::Vector3d::Zero() : p.at(parent)));
      text += std::to_string(local.x()) + " " + std::to_string(local.y()) + " " + std::to_string(local.z()) + " 0 0 0 ";
    }
    text += "\n";
  }
  return mocap::BvhClip::parse(text, "person.bvh");
}

Convention y_up_cm() {  // X left, Y up, Z forward; Shoulder_L is the clavicle
  Convention c;
  c.names = {{"hips", "Hips"},
             {"spine", "Chest"},
             {"neck", "Neck"},
             {"head", "Head"},
             {"left_clavicle", "Shoulder_L"},
             {"left_shoulder", "UpperArm_L"},
             {"left_elbow", "LowerArm_L"},
             {"left_wrist", "Hand_L"},
             {"left_hand_end", "Middle1_L"},
             {"right_clavicle", "Shoulder_R"},
             {"right_shoulder", "UpperArm_R"},
             {"right_elbow", "LowerArm_R"},
             {"right_wrist", "Hand_R"},
             {"right_hand_end", "Middle1_R"},
             {"left_hip", "UpperLeg_L"},
             {"left_knee", "LowerLeg_L"},
             {"right_hip", "UpperLeg_R"},
             {"right_knee", "LowerLeg_R"}};
  c.axes << 0, 1, 0, 0, 0, 1, 1, 0, 0;
  c.scale = 100.0;
  return c;
}

Convention z_up_m() {  // X forward, Y left, Z up; LeftShoulder is the clavicle
  Convention c;
  c.names = {{"hips", "Hips"},
             {"spine", "Spine"},
             {"neck", "Neck"},
             {"head", "Head"},
             {"left_clavicle", "LeftShoulder"},
             {"left_shoulder", "LeftArm"},
             {"left_elbow", "LeftForeArm"},
             {"left_wrist", "LeftHand"},
             {"left_hand_end", "LeftHandMiddle1"},
             {"right_clavicle", "RightShoulder"},
             {"right_shoulder", "RightArm"},
             {"right_elbow", "RightForeArm"},
             {"right_wrist", "RightHand"},
             {"right_hand_end", "RightHandMiddle1"},
             {"left_hip", "LeftUpLeg"},
             {"left_knee", "LeftLeg"},
             {"right_hip", "RightUpLeg"},
             {"right_knee", "RightLeg"}};
  c.axes.setIdentity();
  return c;
}

Convention virtual_human_along_x() {  // the virtual human's names, every rest offset along x
  Convention c = y_up_cm();
  c.names = {{"hips", "hips"},
             {"spine", "chest"},
             {"neck", "neck"},
             {"head", "head"},
             {"left_clavicle", "left_collar"},
             {"left_shoulder", "left_shoulder"},
             {"left_elbow", "left_elbow"},
             {"left_wrist", "left_wrist"},
             {"left_hand_end", "left_fingers"},
             {"right_clavicle", "right_collar"},
             {"right_shoulder", "right_shoulder"},
             {"right_elbow", "right_elbow"},
             {"right_wrist", "right_wrist"},
             {"right_hand_end", "right_fingers"},
             {"left_hip", "left_hip"},
             {"left_knee", "left_knee"},
             {"right_hip", "right_hip"},
             {"right_knee", "right_knee"}};
  c.offsets_along_x = true;
  return c;
}

std::vector<Pose> poses() {
  const Eigen::Vector3d down(0, 0, -1), fwd(1, 0, 0), up(0, 0, 1);
  const Eigen::Vector3d right_out(0, -1, 0), left_out(0, 1, 0);
  std::vector<Pose> out;
  out.push_back(
      {(fwd + down).normalized(), fwd, fwd, (fwd + down).normalized(), fwd, fwd, 0.0, 0.0});  // forearms forward
  out.push_back({fwd, fwd, (fwd + down).normalized(), down, fwd, fwd, 0.2, 0.0});             // reach ahead, lean
  out.push_back({(right_out + fwd).normalized(), (up + fwd).normalized(), up, (fwd + down).normalized(), fwd, fwd, 0.0,
                 0.15});  // a wave, turned
  out.push_back({(fwd + down * 0.5).normalized(), (fwd + left_out * 0.5).normalized(), fwd,
                 (left_out + down).normalized(), fwd, (fwd + down).normalized(), 0.1, -0.1});
  return out;
}

Eigen::Vector3d direction_in_torso(const std::vector<Eigen::Isometry3d>& fk, const std::string& from,
                                   const std::string& to) {
  const auto& m = *leo();
  const Eigen::Isometry3d torso = fk[m.link_index("torso")];
  return (torso.inverse() * fk[m.link_index(to)].translation() - torso.inverse() * fk[m.link_index(from)].translation())
      .normalized();
}

double degrees_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

std::vector<Eigen::VectorXd> retarget(const mocap::BvhClip& clip) {
  mapping::Retargeter r(clip, leo());
  std::vector<Eigen::VectorXd> out;
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    Eigen::VectorXd q;
    r.map(clip.frame(f), q);
    out.push_back(q);
  }
  return out;
}

TEST(Retargeter, FindsTheArmsInEveryNamingConvention) {
  for (const auto& c : {y_up_cm(), z_up_m(), virtual_human_along_x()}) {
    const auto clip = clip_of(poses(), c);
    const auto roles = mapping::SkeletonRoles::find(clip);
    EXPECT_EQ(clip.joints()[roles.right.wrist].name, c.names.at("right_wrist"));
    EXPECT_EQ(clip.joints()[roles.right.elbow].name, c.names.at("right_elbow"));
    EXPECT_EQ(clip.joints()[roles.right.shoulder].name, c.names.at("right_shoulder"));
    EXPECT_EQ(clip.joints()[roles.left.shoulder].name, c.names.at("left_shoulder"));
    EXPECT_EQ(clip.joints()[roles.neck].name, c.names.at("neck"));
    ASSERT_TRUE(roles.left_hip.has_value());
  }
}

// CMU's skeletons put an LHipJoint at the hips' centre above LeftUpLeg: the thigh turns the hips.
TEST(Retargeter, TheThighNotAHipJointAtTheCentreGivesTheHipsLine) {
  mocap::BvhClip clip;
  using C = mocap::BvhChannel;
  const std::vector<C> r3 = {C::Zrotation, C::Xrotation, C::Yrotation};
  const auto hips = clip.add_joint("Hips", std::nullopt, Eigen::Vector3d::Zero(), r3);
  for (const std::string side : {"Left", "Right"}) {
    const double x = side == "Left" ? 1.0 : -1.0;
    const auto joint = clip.add_joint(std::string(1, side[0]) + "HipJoint", hips, Eigen::Vector3d::Zero(), r3);
    (void)clip.add_joint(side + "UpLeg", joint, Eigen::Vector3d(x * 9, -5, 0), r3);
  }
  const auto spine = clip.add_joint("Spine", hips, Eigen::Vector3d(0, 20, 0), r3);
  (void)clip.add_joint("Neck", spine, Eigen::Vector3d(0, 25, 0), r3);
  for (const std::string side : {"Left", "Right"}) {
    const double x = side == "Left" ? 1.0 : -1.0;
    const auto arm = clip.add_joint(side + "Arm", spine, Eigen::Vector3d(x * 18, 22, 0), r3);
    const auto fore = clip.add_joint(side + "ForeArm", arm, Eigen::Vector3d(x * 28, 0, 0), r3);
    (void)clip.add_joint(side + "Hand", fore, Eigen::Vector3d(x * 26, 0, 0), r3);
  }
  const auto roles = mapping::SkeletonRoles::find(clip);
  ASSERT_TRUE(roles.left_hip && roles.right_hip);
  EXPECT_EQ(clip.joints()[*roles.left_hip].name, "LeftUpLeg");
  EXPECT_EQ(clip.joints()[*roles.right_hip].name, "RightUpLeg");
  EXPECT_EQ(clip.joints()[roles.left.shoulder].name, "LeftArm");
}

TEST(Retargeter, LeosArmsPointWhereThePersonsDoInEveryConvention) {
  const auto ps = poses();
  const auto reference = retarget(clip_of(ps, y_up_cm()));
  for (const auto& c : {z_up_m(), virtual_human_along_x()}) {
    const auto other = retarget(clip_of(ps, c));
    for (std::size_t f = 0; f < ps.size(); ++f) {
      EXPECT_LT((other[f] - reference[f]).cwiseAbs().maxCoeff(), 1e-3) << "frame " << f << ": units, up axis and "
                                                                       << "rest offsets change nothing";
    }
  }
  const auto& m = *leo();
  for (std::size_t f = 0; f < ps.size(); ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    const auto fk = m.forward_kinematics(reference[f]);
    EXPECT_LT(degrees_between(direction_in_torso(fk, "right_upper_arm", "right_forearm"), ps[f].right_upper), 4.0);
    std::printf("frame %zu: right upper %.2f fore %.2f, left upper %.2f fore %.2f deg\n", f,
                degrees_between(direction_in_torso(fk, "right_upper_arm", "right_forearm"), ps[f].right_upper),
                degrees_between(direction_in_torso(fk, "right_forearm", "right_wrist"), ps[f].right_fore),
                degrees_between(direction_in_torso(fk, "left_upper_arm", "left_forearm"), ps[f].left_upper),
                degrees_between(direction_in_torso(fk, "left_forearm", "left_wrist"), ps[f].left_fore));
    EXPECT_LT(degrees_between(direction_in_torso(fk, "right_forearm", "right_wrist"), ps[f].right_fore), 4.0);
    EXPECT_LT(degrees_between(direction_in_torso(fk, "left_upper_arm", "left_forearm"), ps[f].left_upper), 4.0);
    EXPECT_LT(degrees_between(direction_in_torso(fk, "left_forearm", "left_wrist"), ps[f].left_fore), 4.0);
    EXPECT_NEAR(reference[f][static_cast<Eigen::Index>(m.dof_index("torso_pitch"))], ps[f].lean, 0.01);
    EXPECT_NEAR(reference[f][static_cast<Eigen::Index>(m.dof_index("torso_yaw"))], ps[f].turn, 0.01);
  }
}

TEST(Retargeter, ASkeletonWithoutArmsIsRefused) {
  mocap::BvhClip clip;
  using C = mocap::BvhChannel;
  const auto hips =
      clip.add_joint("Hips", std::nullopt, Eigen::Vector3d::Zero(), {C::Zrotation, C::Xrotation, C::Yrotation});
  const auto spine =
      clip.add_joint("Spine", hips, Eigen::Vector3d(0, 20, 0), {C::Zrotation, C::Xrotation, C::Yrotation});
  (void)clip.add_joint("Head", spine, Eigen::Vector3d(0, 30, 0), {C::Zrotation, C::Xrotation, C::Yrotation});
  try {
    mapping::Retargeter r(clip, leo());
    FAIL() << "no arms";
  } catch (const selfsim::Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot be retargeted: no left arm"));
  }
}

}  // namespace
