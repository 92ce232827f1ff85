// Every in-tree plugin's README carries the parameter table of each type the plugin
// registers, between `<!-- params: TYPE -->` and `<!-- /params -->`, exactly as
// `selfsim plugins --describe TYPE --markdown` prints it from the type's declared
// params(). scripts/update-plugin-docs rewrites the blocks; this test fails when one is
// stale, missing, or names a type its plugin does not register.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Result {
  int status;
  std::string out;  // stdout only: --json and --markdown print nothing else there
};

Result run(const std::string& args) {
  const std::string command = std::string(SELFSIM_CLI) + " " + args + " 2>/dev/null";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return {-1, ""};
  std::string out;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// An in-tree plugin: its name (selfsim_NAME.so) and its folder in the source tree.
struct Plugin {
  std::string name;
  std::string dir;  // relative to the source tree: "plugins/example"
};

void PrintTo(const Plugin& plugin, std::ostream* out) { *out << plugin.name << " (" << plugin.dir << ")"; }

// SELFSIM_IN_TREE_PLUGINS is "NAME=DIR,NAME=DIR,..." (tests/apps/selfsim/CMakeLists.txt).
std::vector<Plugin> in_tree_plugins() {
  std::vector<Plugin> plugins;
  std::stringstream list(SELFSIM_IN_TREE_PLUGINS);
  std::string entry;
  while (std::getline(list, entry, ',')) {
    const auto eq = entry.find('=');
    if (eq != std::string::npos) plugins.push_back({entry.substr(0, eq), entry.substr(eq + 1)});
  }
  return plugins;
}

// The types every plugin that `selfsim plugins --json` loaded registers, by plugin name.
const std::map<std::string, std::vector<std::string>>& loaded_types() {
  static const std::map<std::string, std::vector<std::string>> types = [] {
    std::map<std::string, std::vector<std::string>> out;
    const Result r = run("plugins --json");
    if (r.status != 0) return out;
    const auto json = nlohmann::json::parse(r.out, nullptr, false);
    if (json.is_discarded()) return out;
    for (const auto& plugin : json.value("plugins", nlohmann::json::array())) {
      auto& list = out[plugin.value("name", "")];
      for (const auto& type : plugin.value("types", nlohmann::json::array())) list.push_back(type.value("type", ""));
    }
    return out;
  }();
  return types;
}

// The README's parameter blocks: type -> the lines between its markers, each ending "\n".
struct Blocks {
  std::map<std::string, std::string> tables;
  std::vector<std::string> problems;  // unclosed or repeated blocks
};

std::string trimmed(std::string line) {
  while (!line.empty() && (line.back() == ' ' || line.back() == '\t' || line.back() == '\r')) line.pop_back();
  return line;
}

Blocks read_blocks(const fs::path& readme) {
  Blocks blocks;
  std::ifstream in(readme);
  const std::string open = "<!-- params: ";
  const std::string close = "<!-- /params -->";
  std::string line;
  std::string type;  // the block being read, if any
  std::string table;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    line = trimmed(line);
    if (type.empty()) {
      if (line.starts_with(open) && line.ends_with(" -->")) {
        type = line.substr(open.size(), line.size() - open.size() - 4);
        table.clear();
        if (blocks.tables.count(type)) {
          blocks.problems.push_back("line " + std::to_string(number) + ": a second block for " + type);
        }
      } else if (line == close) {
        blocks.problems.push_back("line " + std::to_string(number) + ": " + close + " without an opening marker");
      }
    } else if (line == close) {
      blocks.tables[type] = table;
      type.clear();
    } else {
      table += line + "\n";
    }
  }
  if (!type.empty()) blocks.problems.push_back("the block for " + type + " has no " + close + " line");
  return blocks;
}

std::string source(const std::string& relative) { return std::string(SELFSIM_SOURCE_DIR) + "/" + relative; }

class PluginDocs : public ::testing::TestWithParam<Plugin> {};

TEST_P(PluginDocs, ReadmeHasTheGeneratedParameterTableOfEveryType) {
  const Plugin& plugin = GetParam();
  const std::string readme = plugin.dir + "/README.md";
  ASSERT_TRUE(fs::exists(source(readme))) << "plugin " << plugin.name << " has no " << readme;
  const auto& loaded = loaded_types();
  ASSERT_FALSE(loaded.empty()) << SELFSIM_CLI << " plugins --json failed or printed no plugins";
  const auto types = loaded.find(plugin.name);
  ASSERT_NE(types, loaded.end()) << "selfsim plugins did not load plugin " << plugin.name << " (built? `" << SELFSIM_CLI
                                 << " plugins` says why it was skipped)";

  const Blocks blocks = read_blocks(source(readme));
  for (const auto& problem : blocks.problems) ADD_FAILURE() << readme << ", " << problem;
  for (const auto& type : types->second) {
    const auto block = blocks.tables.find(type);
    if (block == blocks.tables.end()) {
      ADD_FAILURE() << readme << " has no parameter table for " << type << ": add the lines\n  <!-- params: " << type
                    << " -->\n  <!-- /params -->\nwhere it belongs and run scripts/update-plugin-docs";
      continue;
    }
    const Result generated = run("plugins --describe " + type + " --markdown");
    ASSERT_EQ(generated.status, 0) << "selfsim plugins --describe " << type << " --markdown failed";
    EXPECT_EQ(block->second, generated.out)
        << readme << ": the parameter table of " << type << " is stale (it differs from `selfsim plugins --describe "
        << type << " --markdown`); run scripts/update-plugin-docs";
  }
  for (const auto& [type, table] : blocks.tables) {
    if (std::find(types->second.begin(), types->second.end(), type) == types->second.end()) {
      ADD_FAILURE() << readme << " has a parameter table for " << type << ", which plugin " << plugin.name
                    << " does not register";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(InTree, PluginDocs, ::testing::ValuesIn(in_tree_plugins()),
                         [](const ::testing::TestParamInfo<Plugin>& info) { return info.param.name; });

TEST(PluginDocs, EveryInTreePluginIsChecked) {
  // The list comes from the build (selfsim_add_plugin records each in-tree plugin); an
  // empty one would make the checks above vacuous.
  EXPECT_FALSE(in_tree_plugins().empty());
  for (const auto& plugin : in_tree_plugins()) EXPECT_TRUE(fs::is_directory(source(plugin.dir))) << plugin.dir;
}

}  // namespace
