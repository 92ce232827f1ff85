// Test support: a scratch folder of this test process's own, and a file's whole text.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace selfsim::test_support {

// <temp>/selfsim_<name>_<pid>, made if missing: the process id keeps test programs run
// side by side (ctest -j) out of each other's files.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("selfsim_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

// The text of `file` ("" if it cannot be read: the test's own assertions say what is missing).
inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace selfsim::test_support
