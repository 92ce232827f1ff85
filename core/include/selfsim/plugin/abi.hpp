// The plugin ABI: the one symbol a plugin exports and the manifest it returns.
//
// The loader looks up `selfsim_plugin_entry`, calls it, and checks the manifest's
// first three fields (which never move, whatever the ABI version) before it reads
// the rest: the ABI version, then the manifest's size and alignment. Anything that
// does not match is refused with a sentence naming the file, what was expected and
// what was found (the habit of gz-plugin's Info checks).
#pragma once

#include <cstdint>

#include "selfsim/version.hpp"

// The ABI number covers exactly the kernel's headers, and nothing else:
//   selfsim/plugin/abi.hpp, plugin.hpp, library.hpp, loader.hpp
//   selfsim/registry/registry.hpp
//   selfsim/component/component.hpp, services.hpp, stage.hpp
//   selfsim/params/param_spec.hpp, params.hpp
//   selfsim/bus/bus.hpp
//   selfsim/events/event.hpp, event_log.hpp
//   selfsim/context/context.hpp, context_error.hpp, context_scope.hpp, context_tree.hpp, value.hpp
//   selfsim/config/config.hpp, yaml_reader.hpp
//   selfsim/scheduler/scheduler.hpp, tick_stats.hpp
//   selfsim/runtime/runtime.hpp, selfsim/control/control_server.hpp
//   selfsim/util/error.hpp, nearest.hpp, type_name.hpp, selfsim/log.hpp, selfsim/version.hpp
// Bump it whenever one of them changes a layout or a meaning that crosses the plugin
// boundary. The systems' headers (systems/<name>/include) are not ABI: a plugin links the
// system libraries it uses, which are versioned with selfsim itself, and the loader
// refuses a plugin built against another selfsim major.minor.
//   2: PluginRegistrar collects percept kinds; TypeInfo gained factory_with_registry;
//      PluginInfo lists percept_kinds; TickContext carries the stop flag; VirtualWorld
//      gained robot_bodies().
//   3: percept kinds became extensions (ExtensionInfo, PluginRegistrar::add_extension,
//      PluginInfo::extensions); the kernel includes no system header.
//   4: declared services: Setup::provide, require, require_optional, Required<T>; Services records them.
#define SELFSIM_PLUGIN_ABI_VERSION 4u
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
