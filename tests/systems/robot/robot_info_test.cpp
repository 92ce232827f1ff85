// `selfsim robot info`: the report functions, and the command line itself.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "selfsim/robot/robot_info.hpp"

namespace selfsim::robot {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kSource = SELFSIM_SOURCE_DIR;
const std::filesystem::path kData = kSource / "tests/systems/robot/data";

struct CliRun {
  int status = -1;
  std::string output;  // stdout and stderr
};

CliRun run_cli(const std::string& arguments) {
  CliRun run;
  const std::string command = std::string("\"") + SELFSIM_CLI + "\" " + arguments + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) run.output.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

// Whether the selfsim executable lists the `robot` subcommand (main.cpp calls
// add_robot_command).
bool cli_has_robot_command() {
  static const bool has = run_cli("--help").output.find("\n  robot ") != std::string::npos;
  return has;
}

TEST(RobotInfo, TextListsLinksJointsLimitsAndMeshes) {
  const RobotModel chain = RobotModel::load(kData / "chain.urdf");
  const std::string text = robot_info_text(chain);
  EXPECT_THAT(text, HasSubstr("robot 'chain'"));
  EXPECT_THAT(text, HasSubstr("8 links, 7 joints, 4 degrees of freedom (2 fixed, 1 mimic joints)"));
  EXPECT_THAT(text, HasSubstr("root link: base"));
  EXPECT_THAT(text, HasSubstr("slide"));
  EXPECT_THAT(text, HasSubstr("prismatic"));
  EXPECT_THAT(text, HasSubstr("(mimics yaw x 0.5 + 0.1)"));
  EXPECT_THAT(text, HasSubstr("-3.2"));

  LoadOptions options;
  options.package_paths["testpkg"] = kData / "testpkg";
  const RobotModel meshes = RobotModel::load(kData / "meshes.urdf", options);
  const std::string mesh_text = robot_info_text(meshes);
  EXPECT_THAT(mesh_text, HasSubstr("meshes (6):"));
  EXPECT_THAT(mesh_text,
              HasSubstr((kData / "testpkg/meshes/box.stl").string() + " (scale 2 3 4): 8 vertices, 12 triangles"));
  EXPECT_THAT(mesh_text, HasSubstr("box 0.4 0.3 0.2"));
  EXPECT_THAT(mesh_text, HasSubstr("mesh box.obj (8 vertices)"));
}

TEST(RobotInfo, Json) {
  LoadOptions options;
  options.package_paths["testpkg"] = kData / "testpkg";
  const nlohmann::json info = robot_info_json(RobotModel::load(kData / "meshes.urdf", options));
  EXPECT_EQ(info["name"], "meshes");
  EXPECT_EQ(info["dof"], 0);
  EXPECT_EQ(info["links"].size(), 4u);
  EXPECT_EQ(info["meshes"].size(), 6u);
  const auto& scaled = info["links"][1]["collision"][0];
  EXPECT_EQ(scaled["type"], "mesh");
  EXPECT_EQ(scaled["uri"], "package://testpkg/meshes/box.stl");
  EXPECT_EQ(scaled["vertices"], 8);
  EXPECT_EQ(scaled["triangles"], 12);
  EXPECT_EQ(scaled["scale"], nlohmann::json({2.0, 3.0, 4.0}));
  EXPECT_NEAR(scaled["origin"]["rpy"][2].get<double>(), 1.5707963, 1e-6);
  EXPECT_EQ(info["links"][0]["collision"][0]["size"], nlohmann::json({0.4, 0.3, 0.2}));

  const nlohmann::json chain = robot_info_json(RobotModel::load(kData / "chain.urdf"));
  EXPECT_EQ(chain["dof_names"], nlohmann::json({"yaw", "pitch", "slide", "spin"}));
  const auto& spin = chain["joints"][4];
  EXPECT_EQ(spin["name"], "spin");
  EXPECT_EQ(spin["type"], "continuous");
  EXPECT_TRUE(spin["limits"]["lower"].is_null());
  EXPECT_EQ(spin["limits"]["velocity"], 6.0);
  EXPECT_EQ(chain["joints"][5]["mimic"]["joint"], "yaw");
  EXPECT_TRUE(chain["joints"][5]["dof_index"].is_null());
  EXPECT_TRUE(chain["joints"][3]["limits"].is_null());  // fixed
}

TEST(RobotInfoCli, PrintsLeo) {
  if (!cli_has_robot_command())
    GTEST_SKIP() << "selfsim has no `robot` subcommand: main.cpp must call add_robot_command";
  const CliRun text = run_cli("robot info " + (kSource / "configs/robots/leo/leo.urdf").string());
  ASSERT_EQ(text.status, 0) << text.output;
  EXPECT_THAT(text.output, HasSubstr("robot 'leo'"));
  EXPECT_THAT(text.output, HasSubstr("63 degrees of freedom"));
  EXPECT_THAT(text.output, HasSubstr("right_fingertip"));
  EXPECT_THAT(text.output, HasSubstr("head.dae"));

  const CliRun json = run_cli("robot info --json " + (kSource / "configs/robots/leo/leo.urdf").string());
  ASSERT_EQ(json.status, 0) << json.output;
  const nlohmann::json info = nlohmann::json::parse(json.output);
  EXPECT_EQ(info["dof"], 63);
  EXPECT_EQ(info["links"].size(), 68u);
}

TEST(RobotInfoCli, PackagePathsAndErrors) {
  if (!cli_has_robot_command())
    GTEST_SKIP() << "selfsim has no `robot` subcommand: main.cpp must call add_robot_command";
  const std::string urdf = (kData / "meshes.urdf").string();
  const CliRun ok =
      run_cli("robot info " + urdf + " --package-path testpkg=" + (kData / "testpkg").string() + " --json");
  ASSERT_EQ(ok.status, 0) << ok.output;
  EXPECT_EQ(nlohmann::json::parse(ok.output)["meshes"].size(), 6u);

  const CliRun no_package = run_cli("robot info " + urdf);
  EXPECT_NE(no_package.status, 0);
  EXPECT_THAT(no_package.output, HasSubstr("package 'testpkg'"));

  const CliRun bad_option = run_cli("robot info " + urdf + " --package-path testpkg");
  EXPECT_NE(bad_option.status, 0);
  EXPECT_THAT(bad_option.output, HasSubstr("NAME=DIR"));

  const CliRun missing = run_cli("robot info " + (kData / "missing_mesh.urdf").string());
  EXPECT_NE(missing.status, 0);
  EXPECT_THAT(missing.output, HasSubstr("link 'forearm'"));
  EXPECT_THAT(missing.output, HasSubstr("no_such_forearm.stl"));
}

}  // namespace
}  // namespace selfsim::robot
