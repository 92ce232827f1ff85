#include <iostream>

#include "commands.hpp"
#include "selfsim/plugin/abi.hpp"
#include "selfsim/version.hpp"

namespace selfsim::cli {

void add_version_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("version", "Print selfsim's version, plugin ABI and compiler");
  cmd->callback([] {
    std::cout << "selfsim " << SELFSIM_VERSION_STRING << "\nplugin ABI " << SELFSIM_PLUGIN_ABI_VERSION << "\ncompiler "
              << SELFSIM_COMPILER_STRING << "\n";
  });
}

}  // namespace selfsim::cli
