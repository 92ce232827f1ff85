// The built `selfsim` command line run as a user runs it, for the command-line tests: its
// exit status and what it printed (stdout and stderr together, or stderr apart).
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace selfsim::cli_test {

struct CliOutput {
  int status = -1;
  std::string text;  // stdout (and stderr, unless it went to a file)
  std::string err;   // stderr, when asked for apart
};

// `selfsim ARGS`; with `err_file`, stderr goes there and into `err`, else into `text`.
inline CliOutput run_cli(const std::string& args, const std::filesystem::path& err_file = {}) {
  const std::string command =
      std::string(SELFSIM_CLI) + " " + args + (err_file.empty() ? " 2>&1" : " 2>" + err_file.string());
  FILE* pipe = ::popen(command.c_str(), "r");
  CliOutput out;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.text.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  out.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (!err_file.empty()) {
    std::ifstream in(err_file);
    out.err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return out;
}

}  // namespace selfsim::cli_test
