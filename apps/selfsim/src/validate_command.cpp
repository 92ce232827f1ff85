#include <iostream>
#include <memory>

#include "commands.hpp"
#include "selfsim/runtime/runtime.hpp"

namespace selfsim::cli {

void add_validate_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "validate", "Check a configuration without running it: plugins load, types exist, parameters fit, wiring");
  struct Options {
    std::string config;
    std::vector<std::string> plugin_paths;
  };
  auto options = std::make_shared<Options>();
  cmd->add_option("CONFIG", options->config, "The YAML configuration")->required();
  cmd->add_option("--plugin-path", options->plugin_paths, "Also search DIR for plugins (repeatable)");
  cmd->callback([options] {
    try {
      EventLog events;
      RuntimeOptions runtime_options;
      runtime_options.extra_plugin_paths = options->plugin_paths;
      Runtime runtime(load_config(options->config), events, runtime_options);
      runtime.prepare();
      std::cout << options->config << ": ok (" << runtime.registry().plugins().size() << " plugins, "
                << runtime.scheduler().components().size() << " components, " << runtime.bus().channel_names().size()
                << " channels)\n";
    } catch (const std::exception& e) {
      throw Exit{print_problems(e)};
    }
  });
}

}  // namespace selfsim::cli
