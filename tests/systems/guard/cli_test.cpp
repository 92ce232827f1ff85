// `selfsim guard check` and `selfsim guard allowed` (run through the guard_cli harness).
#include <gtest/gtest.h>

#include <fstream>

#include "guard_test_util.hpp"

using guard_test::data;
using guard_test::run;

namespace {
std::string leo() { return guard_test::leo_urdf().string(); }
}  // namespace

TEST(GuardCli, CheckLeoPoses) {
  const auto r = run("guard check " + leo() + " --poses " + data("leo_poses.csv").string() + " --margin 0");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output,
            "ok\n"
            "self_collision torso right_hand\n"
            "self_collision right_hand left_hand\n"
            "limit right_elbow\n"
            "ok\n");
}

TEST(GuardCli, AdjacentSrdfAndMargin) {
  const std::string poses = data("leo_poses.csv").string();
  // Adjacent pairs only: at the default margin the neutral pose's fingers are too close.
  auto r = run("guard check " + leo() + " --poses " + poses + " --allowed adjacent");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.substr(0, r.output.find('\n')), "self_collision right_index_finger right_middle_finger");
  // The SRDF's disable_collisions pairs join the allowed set.
  r = run("guard check " + leo() + " --poses " + poses + " --allowed adjacent --srdf " + data("leo.srdf").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.substr(0, r.output.find('\n')), "ok");
  // Margin 0: true contact only.
  r = run("guard check " + leo() + " --poses " + poses + " --allowed adjacent --margin 0 --details");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output.substr(0, r.output.find('\n')), "ok");
  EXPECT_NE(r.output.find("limit right_elbow value 3 bound 2.3"), std::string::npos) << r.output;
}

TEST(GuardCli, BadInputIsAClearError) {
  auto r = run("guard check " + leo() + " --poses " + data("unknown_joint.csv").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("did you mean 'right_elbow'"), std::string::npos) << r.output;
  r = run("guard check " + leo() + " --poses " + data("wrong_length.csv").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("wrong_length.csv:3"), std::string::npos) << r.output;
  r = run("guard check " + leo() + " --poses " + data("nan.csv").string());
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.output, "nan left_elbow\n");
  r = run("guard check " + data("degenerate.urdf").string() + " --poses " + data("nan.csv").string() +
          " --allowed adjacent");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("degenerate"), std::string::npos) << r.output;
  r = run("guard check " + leo() + " --poses " + data("nan.csv").string() + " --allowed everything");
  EXPECT_NE(r.status, 0);
}

TEST(GuardCli, AllowedForAnotherRobot) {
  const auto out = std::filesystem::temp_directory_path() / "guard_cli_oracle.allowed.yaml";
  auto r = run("guard allowed " + data("oracle.urdf").string() + " --samples 200 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("allowed pairs"), std::string::npos);
  std::ifstream f(out);
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_NE(ss.str().find("robot: oracle"), std::string::npos) << ss.str();
  const auto csv = std::filesystem::temp_directory_path() / "guard_cli_oracle.csv";
  std::ofstream(csv) << "slide\n0.12\n0.5\n";
  r = run("guard check " + data("oracle.urdf").string() + " --poses " + csv.string() + " --allowed-file " +
          out.string() + " --margin 0");
  ASSERT_EQ(r.status, 0) << r.output;
  // wall and slider are both children of base_link, which has no geometry: adjacent.
  EXPECT_EQ(r.output, "ok\nok\n");
  std::filesystem::remove(out);
  std::filesystem::remove(csv);
}
