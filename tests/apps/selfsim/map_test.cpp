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
#include "other_tool.hpp"
#include "run_cli.hpp"
#include "selfsim/mocap/bvh.hpp"

using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

using selfsim::cli_test::as_other_tool;
using selfsim::cli_test::run_cli;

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
