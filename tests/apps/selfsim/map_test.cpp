// `selfsim map` as a user runs it: the virtual human's button scenario exported as BVH, and
// the same take as another tool would write it (Mixamo's joint names, Z up, metres instead
// of Y up and centimetres), retarget onto the same Leo joints and hands; the CSV has the
// header the README gives; a skeleton without arms is refused with a sentence.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "../../support/files.hpp"
#include "run_cli.hpp"
#include "selfsim/mocap/bvh.hpp"

using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

using selfsim::cli_test::run_cli;

// The clip in Z-up metres with Mixamo's names: the root turned from Y up to Z up, every
// length scaled by 1/100.
std::string as_other_tool(const selfsim::mocap::BvhClip& clip) {
  const std::map<std::string, std::string> names = {{"hips", "Hips"},
                                                    {"neck", "Neck"},
                                                    {"head", "Head"},
                                                    {"right_shoulder", "RightArm"},
                                                    {"right_elbow", "RightForeArm"},
                                                    {"right_wrist", "RightHand"},
                                                    {"left_shoulder", "LeftArm"},
                                                    {"left_elbow", "LeftForeArm"},
                                                    {"left_wrist", "LeftHand"}};
  Eigen::Matrix3d y_to_z;  // (x, y, z) Y-up -> (x, -z, y) Z-up
  y_to_z << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  selfsim::mocap::BvhClip out;
  for (const auto& j : clip.joints()) {
    const Eigen::Vector3d offset = (j.parent ? Eigen::Matrix3d::Identity() : y_to_z) * j.offset * 0.01;
    std::optional<Eigen::Vector3d> end;
    if (j.end_site) end = *j.end_site * 0.01;
    (void)out.add_joint(names.at(j.name), j.parent, offset, j.channels, end);
  }
  std::string text = out.to_text();
  text = text.substr(0, text.find("Frames:"));
  std::ostringstream frames;
  frames.precision(12);
  frames << "Frames: " << clip.frame_count() << "\nFrame Time: " << clip.frame_time() << "\n";
  const auto& root = clip.joints()[0];
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    std::vector<double> v(clip.frame(f).begin(), clip.frame(f).end());
    // The root: positions, then Z X Y rotations (degrees).
    const Eigen::Vector3d p(v[0], v[1], v[2]);
    const double d = M_PI / 180.0;
    const Eigen::Matrix3d r =
        (Eigen::AngleAxisd(v[3] * d, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(v[4] * d, Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(v[5] * d, Eigen::Vector3d::UnitY()))
            .toRotationMatrix();
    const Eigen::Vector3d moved = y_to_z * p * 0.01;
    const Eigen::Vector3d zxy = (y_to_z * r).eulerAngles(2, 0, 1) / d;
    v[0] = moved.x(), v[1] = moved.y(), v[2] = moved.z(), v[3] = zxy[0], v[4] = zxy[1], v[5] = zxy[2];
    EXPECT_EQ(root.rotation_order(), "ZXY");
    for (std::size_t i = 0; i < v.size(); ++i) frames << (i ? " " : "") << v[i];
    frames << "\n";
  }
  return text + frames.str();
}

std::vector<std::vector<double>> read_csv(const fs::path& file, std::string& header) {
  std::ifstream in(file);
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(std::move(row));
  }
  return rows;
}

const std::string kSource = SELFSIM_SOURCE_DIR;

TEST(MapCommand, AnotherToolsAxesUnitsAndNamesGiveTheSameLeo) {
  const fs::path dir = selfsim::test_support::scratch_dir("map_tools");
  const auto exported = run_cli("bvh export " + kSource + "/configs/scenarios/buttons.yaml " +
                                (dir / "take.bvh").string() + " --rate 20");
  ASSERT_EQ(exported.status, 0) << exported.text;
  const auto clip = selfsim::mocap::BvhClip::load(dir / "take.bvh");
  std::ofstream(dir / "other.bvh") << as_other_tool(clip);

  const std::string robot = " --robot " + kSource + "/configs/robots/leo/leo.urdf";
  const auto a = run_cli("map " + (dir / "take.bvh").string() + " --csv " + (dir / "a.csv").string() + robot);
  ASSERT_EQ(a.status, 0) << a.text;
  EXPECT_THAT(a.text, HasSubstr("frames mapped onto leo by retargeting"));
  const auto b = run_cli("map " + (dir / "other.bvh").string() + " --csv " + (dir / "b.csv").string() + robot);
  ASSERT_EQ(b.status, 0) << b.text;
  EXPECT_THAT(b.text, HasSubstr("arms from RightArm/RightForeArm/RightHand"));

  std::string header_a, header_b;
  const auto rows_a = read_csv(dir / "a.csv", header_a), rows_b = read_csv(dir / "b.csv", header_b);
  EXPECT_EQ(header_a, header_b);
  EXPECT_EQ(header_a.rfind("t,torso_yaw,", 0), 0u) << header_a.substr(0, 80);
  EXPECT_THAT(header_a, HasSubstr(",right_hand_x,right_hand_y,right_hand_z,left_hand_x,left_hand_y,left_hand_z,head_x,"
                                  "head_y,head_z"));
  ASSERT_EQ(rows_a.size(), clip.frame_count());
  ASSERT_EQ(rows_b.size(), rows_a.size());
  double worst = 0.0, lo = 1e9, hi = -1e9;
  const std::size_t hand_x = rows_a[0].size() - 9;
  for (std::size_t f = 0; f < rows_a.size(); ++f) {
    for (std::size_t c = 0; c < rows_a[f].size(); ++c) worst = std::max(worst, std::abs(rows_a[f][c] - rows_b[f][c]));
    lo = std::min(lo, rows_a[f][hand_x]);
    hi = std::max(hi, rows_a[f][hand_x]);
  }
  EXPECT_LT(worst, 1e-4) << "the same joints and hands, whoever wrote the file";
  EXPECT_GT(hi - lo, 0.1) << "m: Leo's right hand reaches forward when the person presses";
  fs::remove_all(dir);
}

TEST(MapCommand, ASkeletonWithoutArmsIsRefused) {
  const fs::path dir = selfsim::test_support::scratch_dir("map_no_arms");
  std::ofstream(dir / "legs.bvh")
      << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n"
         "  JOINT Spine\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
         "    End Site\n    {\n      OFFSET 0 10 0\n    }\n  }\n}\nMOTION\nFrames: 1\n"
         "Frame Time: 0.01\n0 0 0 0 0 0\n";
  const auto r = run_cli("map " + (dir / "legs.bvh").string() + " --robot " + kSource + "/configs/robots/leo/leo.urdf");
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.text, HasSubstr("cannot be retargeted: no left arm"));
  fs::remove_all(dir);
}

}  // namespace
