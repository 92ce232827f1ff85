#include "selfsim/plugin/loader.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "selfsim/plugin/abi.hpp"
#include "selfsim/plugin/library.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim {

namespace fs = std::filesystem;

namespace {

std::string major_minor(const std::string& version) {
  auto first = version.find('.');
  if (first == std::string::npos) return version;
  auto second = version.find('.', first + 1);
  return version.substr(0, second);
}

const char* or_unknown(const char* s) { return s ? s : "(none)"; }

}  // namespace

PluginInfo PluginLoader::load(const std::string& path_in) {
  const std::string path = fs::absolute(path_in).lexically_normal().string();
  std::shared_ptr<Library> library = Library::open(path);

  auto entry = reinterpret_cast<selfsim_plugin_entry_fn>(library->symbol(SELFSIM_PLUGIN_ENTRY_SYMBOL));
  if (!entry) {
    throw Error("'" + path +
                "' is not a selfsim plugin: it has no entry point " SELFSIM_PLUGIN_ENTRY_SYMBOL
                " (declare one with SELFSIM_PLUGIN(name, \"version\") { ... })");
  }
  const PluginManifest* manifest = entry();
  if (!manifest) throw Error("plugin '" + path + "' returned no manifest from " SELFSIM_PLUGIN_ENTRY_SYMBOL);

  if (manifest->abi_version != SELFSIM_PLUGIN_ABI_VERSION) {
    throw Error("plugin '" + path + "' was built for plugin ABI " + std::to_string(manifest->abi_version) +
                ", but this selfsim (" SELFSIM_VERSION_STRING ") expects ABI " +
                std::to_string(SELFSIM_PLUGIN_ABI_VERSION) + "; rebuild the plugin against this selfsim");
  }
  if (manifest->manifest_size != sizeof(PluginManifest) || manifest->manifest_align != alignof(PluginManifest)) {
    throw Error("plugin '" + path + "' has a manifest of " + std::to_string(manifest->manifest_size) +
                " bytes aligned to " + std::to_string(manifest->manifest_align) + ", but this selfsim expects " +
                std::to_string(sizeof(PluginManifest)) + " bytes aligned to " +
                std::to_string(alignof(PluginManifest)) + "; rebuild the plugin against this selfsim");
  }
  if (!manifest->name || !*manifest->name || !manifest->register_types) {
    throw Error("plugin '" + path + "' has a manifest without a name or a register function");
  }
  const std::string built_against = or_unknown(manifest->selfsim_version);
  if (major_minor(built_against) != major_minor(SELFSIM_VERSION_STRING)) {
    throw Error("plugin '" + path + "' was built against selfsim " + built_against + ", but this is selfsim " +
                SELFSIM_VERSION_STRING + "; rebuild the plugin against this selfsim");
  }

  PluginInfo info;
  info.name = manifest->name;
  info.version = or_unknown(manifest->version);
  info.path = path;
  info.compiler = or_unknown(manifest->compiler);
  info.selfsim_version = built_against;

  PluginRegistrar registrar;
  try {
    manifest->register_types(registrar);
  } catch (const std::exception& e) {
    throw Error("plugin '" + info.name + "' (" + path + ") failed while registering its types: " + e.what() +
                "; nothing from it was registered");
  } catch (...) {
    throw Error("plugin '" + info.name + "' (" + path +
                ") threw a non-standard exception while registering its types; nothing from it was registered");
  }
  registry_.commit(info, library, std::move(registrar.types()), std::move(registrar.extensions()));
  return *registry_.find_plugin(info.name);
}

std::string PluginLoader::resolve(const std::string& name, const std::vector<std::string>& search_path) {
  if (name.find('/') != std::string::npos || (name.size() > 3 && name.ends_with(".so"))) return name;
  const std::string file = file_name_for(name);
  for (const auto& dir : search_path) {
    std::error_code ec;
    fs::path candidate = fs::path(dir) / file;
    if (fs::exists(candidate, ec)) return candidate.string();
  }
  std::string dirs;
  for (const auto& dir : search_path) dirs += (dirs.empty() ? "" : ", ") + dir;
  throw Error("plugin '" + name + "' not found: no " + file + " in " +
              (dirs.empty() ? std::string("(no plugin folders configured)") : dirs));
}

std::vector<std::string> PluginLoader::discover(const std::vector<std::string>& search_path) {
  std::vector<std::string> found;
  std::set<std::string> names;
  for (const auto& dir : search_path) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<std::string> here;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      const std::string file = entry.path().filename().string();
      if (file.starts_with("selfsim_") && file.ends_with(".so") && names.insert(file).second) {
        here.push_back(entry.path().string());
      }
    }
    std::sort(here.begin(), here.end());
    found.insert(found.end(), here.begin(), here.end());
  }
  return found;
}

std::vector<std::string> PluginLoader::default_search_path() {
  std::vector<std::string> path;
  if (const char* env = std::getenv("SELFSIM_PLUGIN_PATH")) {
    std::string s = env;
    std::size_t start = 0;
    while (start <= s.size()) {
      auto end = s.find(':', start);
      if (end == std::string::npos) end = s.size();
      if (end > start) path.push_back(s.substr(start, end - start));
      start = end + 1;
    }
  }
  for (const char* dir : {SELFSIM_BUILD_PLUGIN_DIR, SELFSIM_INSTALL_PLUGIN_DIR}) {
    std::error_code ec;
    if (fs::is_directory(dir, ec)) path.emplace_back(dir);
  }
  return path;
}

}  // namespace selfsim
