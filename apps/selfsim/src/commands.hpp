// The `selfsim` command line's subcommands. Each adds itself to the app; main() wires them.
#pragma once

#include <CLI/CLI.hpp>

namespace selfsim::cli {

void add_run_command(CLI::App& app);
void add_validate_command(CLI::App& app);
void add_plugins_command(CLI::App& app);
void add_version_command(CLI::App& app);
void add_robot_command(CLI::App& app);
void add_guard_command(CLI::App& app);
void add_bvh_command(CLI::App& app);
void add_motor_server_command(CLI::App& app);
void add_camera_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_map_command(CLI::App& app);
void add_recognize_command(CLI::App& app);

// Prints an error (every problem of a ValidationError, one a line) to stderr; returns 1.
int print_problems(const std::exception& e);

// Thrown by a subcommand to end the program with a status after printing its own message.
struct Exit {
  int code;
};

}  // namespace selfsim::cli
