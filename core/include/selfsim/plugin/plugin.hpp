// What a plugin's source includes. Declare the plugin once, then register its types; each
// type declares its parameters on its class, next to the constructor that reads them:
//
//   #include "selfsim/plugin/plugin.hpp"
//
//   class Sine final : public selfsim::Component {
//    public:
//     static std::vector<selfsim::ParamSpec> params() {
//       return {selfsim::ParamSpec::Double("hz", 1.0, "Frequency").range(0, 100)};
//     }
//     explicit Sine(const selfsim::ComponentArgs& args) : hz_(args.params.get_double("hz")) {}
//     ...
//   };
//
//   SELFSIM_PLUGIN(example, "1.0.0") {
//     registrar.add<Sine>("sensor.example_sine", "A sine wave on a channel");  // schema: Sine::params()
//   }
//
// `registrar.add<T>(name, summary, stage)` also sets the stage. The older form with the
// list as the third argument, add<T>(name, summary, {ParamSpec...}), still serves a class
// that declares no params(); for one that does it does not compile.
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
