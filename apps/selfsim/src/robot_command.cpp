// `selfsim robot info URDF [--package-path NAME=DIR ...] [--json]`: load a robot model
// (URDF, meshes) and print its links, joints, degrees of freedom, limits and meshes.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "selfsim/robot/robot_info.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace selfsim::cli {

void add_robot_command(CLI::App& app) {
  auto* robot = app.add_subcommand("robot", "Inspect robot models (URDF and meshes)");
  robot->require_subcommand(1);

  struct Options {
    std::string urdf;
    std::vector<std::string> package_paths;
    bool json = false;
  };
  auto options = std::make_shared<Options>();
  auto* info = robot->add_subcommand("info", "Load a URDF with its meshes and print links, joints, limits and meshes");
  info->add_option("URDF", options->urdf, "The robot's URDF file")->required();
  info->add_option("--package-path", options->package_paths, "Where package://NAME/... resolves: NAME=DIR (repeatable)")
      ->type_name("NAME=DIR");
  info->add_flag("--json", options->json, "Print JSON instead of text");
  info->callback([options] {
    robot::LoadOptions load;
    for (const auto& entry : options->package_paths) robot::add_package_path(load.package_paths, entry);
    const robot::RobotModel model = robot::RobotModel::load(options->urdf, load);
    if (options->json) {
      std::cout << robot::robot_info_json(model).dump(2) << "\n";
    } else {
      std::cout << robot::robot_info_text(model);
    }
  });
}

}  // namespace selfsim::cli
