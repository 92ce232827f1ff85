// The plugin ABI: the one symbol a plugin exports and the manifest it returns.
//
// The loader looks up `selfsim_plugin_entry`, calls it, and checks the manifest's
// first three fields (which never move, whatever the ABI version) before it reads
// the rest: the ABI version, then the manifest's size and alignment. Anything that
// does not match is refused with a sentence naming the file, what was expected and
// what was found (DESIGN section 2; the habit of gz-plugin's Info checks).
#pragma once

#include <cstdint>

#include "selfsim/version.hpp"

// Bump whenever PluginManifest, PluginRegistrar, Component or any type crossing the
// plugin boundary changes layout or meaning.
//   2: PluginRegistrar collects percept kinds; TypeInfo gained factory_with_registry;
//      PluginInfo lists percept_kinds; TickContext carries the stop flag; VirtualWorld
//      gained robot_bodies().
#define SELFSIM_PLUGIN_ABI_VERSION 2u
#define SELFSIM_PLUGIN_ENTRY_SYMBOL "selfsim_plugin_entry"

#if defined(__clang__)
#define SELFSIM_COMPILER_STRING "clang-" __clang_version__
#elif defined(__GNUC__)
#define SELFSIM_COMPILER_STRING "gcc-" __VERSION__
#else
#define SELFSIM_COMPILER_STRING "unknown"
#endif

namespace selfsim {
class PluginRegistrar;
}

extern "C" {

struct selfsim_plugin_manifest {
  // These three fields stay first in every ABI version.
  std::uint32_t abi_version;
  std::uint32_t manifest_size;
  std::uint32_t manifest_align;

  const char* compiler;         // SELFSIM_COMPILER_STRING of the plugin's build
  const char* selfsim_version;  // SELFSIM_VERSION_STRING the plugin was built against
  const char* name;             // the plugin's name, e.g. "vision"
  const char* version;          // the plugin's own version, e.g. "1.2.0"
  void (*register_types)(selfsim::PluginRegistrar& registrar);
};

typedef const selfsim_plugin_manifest* (*selfsim_plugin_entry_fn)();
}

namespace selfsim {
using PluginManifest = selfsim_plugin_manifest;
}
