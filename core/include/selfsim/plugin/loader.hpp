// Loads plugin files into a Registry: opens the library, checks its manifest against
// this build's ABI, runs its register function and commits what it registered, all or
// nothing. Every refusal is a sentence naming the file, what was expected and found.
#pragma once

#include <string>
#include <vector>

#include "selfsim/registry/registry.hpp"

namespace selfsim {

class PluginLoader {
 public:
  explicit PluginLoader(Registry& registry) : registry_(registry) {}

  // Loads one plugin file; returns what it registered. Throws selfsim::Error.
  PluginInfo load(const std::string& path);

  // The file of plugin NAME (selfsim_NAME.so) in the first folder of `search_path` that
  // has it; a NAME containing '/' or ending in ".so" is taken as a path. Throws
  // selfsim::Error listing the folders searched.
  [[nodiscard]] static std::string resolve(const std::string& name, const std::vector<std::string>& search_path);

  // Every plugin file (selfsim_*.so) in the given folders, sorted, first folder winning.
  [[nodiscard]] static std::vector<std::string> discover(const std::vector<std::string>& search_path);

  // SELFSIM_PLUGIN_PATH (colon-separated), then the build tree's and the install's plugin folders.
  [[nodiscard]] static std::vector<std::string> default_search_path();

  [[nodiscard]] static std::string file_name_for(const std::string& plugin_name) {
    return "selfsim_" + plugin_name + ".so";
  }

 private:
  Registry& registry_;
};

}  // namespace selfsim
