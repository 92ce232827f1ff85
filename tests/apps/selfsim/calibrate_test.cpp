// `selfsim calibrate` as a user runs it on configs/calibration.yaml: Leo babbles the torso
// through the guard while the virtual human imitates it, and the command prints the learned
// map's held-out error and the linear baseline's, as JSON, and saves the map; a zone the
// robot lacks and a config without motor babbling are refused with a sentence.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include <string>
#include "../../support/files.hpp"
#include "run_cli.hpp"

using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

using selfsim::cli_test::run_cli;

const std::string kConfig = std::string(SELFSIM_SOURCE_DIR) + "/configs/calibration.yaml";

TEST(CalibrateCommand, TheTorsoIsLearnedBetterThanTheLinearBaseline) {
  const fs::path dir = selfsim::test_support::scratch_dir("calibrate_torso");
  const auto r =
      run_cli("calibrate " + kConfig + " --zone torso --json --out " + (dir / "torso.yaml").string(), dir / "err.txt");
  ASSERT_EQ(r.status, 0) << r.text << r.err;
  const auto j = nlohmann::json::parse(r.text);
  EXPECT_EQ(j["zone"], "torso");
  EXPECT_EQ(j["mapper"], "rbf_residual");
  EXPECT_EQ(j["poses"], 9) << "the torso's basis set: " << r.err;
  EXPECT_EQ(j["held_out"], 4);
  for (const char* key : {"rms_deg", "ee_cm", "linear_rms_deg", "linear_ee_cm"}) {
    ASSERT_TRUE(j[key].is_number()) << key;
    EXPECT_GT(j[key].get<double>(), 0.0) << key << ": a suit with noise is never exact";
  }
  EXPECT_LE(j["rms_deg"].get<double>(), 3.0) << r.text;
  EXPECT_LT(j["rms_deg"].get<double>(), j["linear_rms_deg"].get<double>()) << r.text;
  EXPECT_LT(j["simulated_s"].get<double>(), 180.0) << "a few simulated minutes";
  EXPECT_THAT(r.err, HasSubstr("9/14")) << "the progress line";
  const std::string text = selfsim::test_support::read_text(dir / "torso.yaml");
  EXPECT_THAT(text, HasSubstr("zone: torso"));
  EXPECT_THAT(text, HasSubstr("mapper: rbf_residual"));
  EXPECT_THAT(text, HasSubstr("samples: 9"));
}

// The thesis's arm: 15 babbled poses train its six joints to within 3 degrees and 2 cm at
// the fingertip on poses it never babbled, in a couple of simulated minutes.
TEST(CalibrateCommand, TheRightArmFromFifteenPosesIsWithinThreeDegreesAndTwoCentimetres) {
  const fs::path dir = selfsim::test_support::scratch_dir("calibrate_arm");
  const auto r = run_cli("calibrate " + kConfig + " --zone right_arm --json --out " + (dir / "arm.yaml").string(),
                         dir / "err.txt");
  ASSERT_EQ(r.status, 0) << r.text << r.err;
  const auto j = nlohmann::json::parse(r.text);
  EXPECT_EQ(j["poses"], 15);
  EXPECT_EQ(j["held_out"], 6);
  EXPECT_LE(j["rms_deg"].get<double>(), 3.0) << r.text;
  EXPECT_LE(j["ee_cm"].get<double>(), 2.0) << r.text;
  EXPECT_LT(j["rms_deg"].get<double>(), j["linear_rms_deg"].get<double>()) << r.text;
  EXPECT_LT(j["simulated_s"].get<double>(), 300.0) << "a few simulated minutes";
  // Fewer poses: the same command babbles a random subset of the basis set.
  const auto few =
      run_cli("calibrate " + kConfig + " --zone right_arm --poses 5 --json --out " + (dir / "arm5.yaml").string(),
              dir / "err5.txt");
  ASSERT_EQ(few.status, 0) << few.text << few.err;
  EXPECT_EQ(nlohmann::json::parse(few.text)["poses"], 5);
}

TEST(CalibrateCommand, AZoneTheRobotLacksAndAConfigWithoutBabblingAreRefused) {
  const fs::path dir = selfsim::test_support::scratch_dir("calibrate_bad");
  const auto nose = run_cli("calibrate " + kConfig + " --zone nose", dir / "err.txt");
  EXPECT_EQ(nose.status, 1);
  EXPECT_THAT(nose.err, HasSubstr("no zone 'nose'"));
  EXPECT_THAT(nose.err, HasSubstr("right_arm"));
  const auto plain = run_cli("calibrate " + std::string(SELFSIM_SOURCE_DIR) + "/configs/human_demo.yaml --zone torso",
                             dir / "err2.txt");
  EXPECT_EQ(plain.status, 1);
  EXPECT_THAT(plain.err, HasSubstr("has no actions.motor_babbling component"));
}

}  // namespace
