// Helpers shared by the guard tests.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>

#include "selfsim/guard/allowed_collisions.hpp"
#include "selfsim/guard/collision_guard.hpp"
#include "selfsim/robot/robot_model.hpp"

namespace guard_test {

inline std::filesystem::path data(const std::string& name) { return std::filesystem::path(GUARD_TEST_DATA) / name; }
inline std::filesystem::path leo_urdf() {
  return std::filesystem::path(SELFSIM_SOURCE_DIR) / "configs/robots/leo/leo.urdf";
}

inline const selfsim::robot::RobotModel& leo() {
  static const selfsim::robot::RobotModel model = selfsim::robot::RobotModel::load(leo_urdf());
  return model;
}

// Leo's stored allowed set (adjacent + computed), as the guard uses it.
inline selfsim::guard::AllowedCollisions leo_allowed() {
  selfsim::guard::AllowedCollisions allowed = selfsim::guard::adjacent_pairs(leo());
  const auto file = selfsim::guard::default_allowed_file(leo_urdf());
  allowed.merge(selfsim::guard::load_allowed_collisions(file).allowed);
  return allowed;
}

struct RunResult {
  int status = -1;
  std::string output;  // stdout and stderr
};

inline RunResult run(const std::string& args) {
  RunResult r;
  const std::string cmd = std::string(SELFSIM_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace guard_test
