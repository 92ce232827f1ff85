// What a plugin's source includes. Declare the plugin once, then register its types:
//
//   #include "selfsim/plugin/plugin.hpp"
//
//   class Sine final : public selfsim::Component { ... };
//
//   SELFSIM_PLUGIN(example, "1.0.0") {
//     registrar.add<Sine>("sensor.example_sine", "A sine wave on a channel",
//                         {selfsim::ParamSpec::Double("hz", 1.0, "Frequency").range(0, 100)});
//   }
//
// A plugin may also add extensions that a system builds from, through that system's
// helper; for example a percept kind for every percept tree (`kind: pressure` in a tree
// file; see plugins/perception/README.md):
//
//     #include "selfsim/perception_system/percept_kind.hpp"
//     selfsim::perception_system::add_percept_kind(registrar, "percept.pressure", "pad pressure {full: newtons}",
//         [](const std::string& name, const selfsim::perception_system::PerceptParams& p) {
//           return std::make_unique<Pressure>(name, p.number("full", 10.0));
//         });
//
// The body runs when the plugin is loaded. If it throws, or registers a type or extension
// name that already exists, nothing it registered is kept.
#pragma once

#include "selfsim/component/component.hpp"
#include "selfsim/plugin/abi.hpp"
#include "selfsim/registry/registry.hpp"

#define SELFSIM_PLUGIN_EXPORT __attribute__((visibility("default")))

#define SELFSIM_PLUGIN(NAME, VERSION)                                                        \
  static void selfsim_register_types_##NAME(::selfsim::PluginRegistrar& registrar);          \
  extern "C" SELFSIM_PLUGIN_EXPORT const ::selfsim::PluginManifest* selfsim_plugin_entry() { \
    static const ::selfsim::PluginManifest manifest{SELFSIM_PLUGIN_ABI_VERSION,              \
                                                    sizeof(::selfsim::PluginManifest),       \
                                                    alignof(::selfsim::PluginManifest),      \
                                                    SELFSIM_COMPILER_STRING,                 \
                                                    SELFSIM_VERSION_STRING,                  \
                                                    #NAME,                                   \
                                                    VERSION,                                 \
                                                    &selfsim_register_types_##NAME};         \
    return &manifest;                                                                        \
  }                                                                                          \
  static void selfsim_register_types_##NAME([[maybe_unused]] ::selfsim::PluginRegistrar& registrar)
