// selfsim: run, validate and inspect robot configurations. `selfsim --help` lists the
// subcommands; the README's "The command line" describes them.
#include <iostream>

#include "commands.hpp"
#include "selfsim/log.hpp"
#include "selfsim/util/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"selfsim: robots that infer what a person is trying to do by using their own actions as the simulator"};
  app.require_subcommand(1);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical or off")->capture_default_str();
  app.parse_complete_callback([&] { selfsim::set_log_level(log_level); });

  selfsim::cli::add_run_command(app);
  selfsim::cli::add_validate_command(app);
  selfsim::cli::add_plugins_command(app);
  selfsim::cli::add_version_command(app);
  selfsim::cli::add_robot_command(app);
  selfsim::cli::add_guard_command(app);
  selfsim::cli::add_bvh_command(app);
  selfsim::cli::add_motor_server_command(app);
  selfsim::cli::add_camera_command(app);
  selfsim::cli::add_calibrate_command(app);
  selfsim::cli::add_map_command(app);
  selfsim::cli::add_recognize_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const selfsim::cli::Exit& e) {
    return e.code;
  } catch (const std::exception& e) {
    std::cerr << "selfsim: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
