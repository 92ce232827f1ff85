// Percept kinds from plugins: the Perception System's extension point on the registrar.
// A plugin adds a kind that every percept tree built afterwards can use:
//
//   selfsim::perception_system::add_percept_kind(registrar, "percept.pressure",
//       "pad pressure {full: newtons}",
//       [](const std::string& name, const PerceptParams& p) { return std::make_unique<Pressure>(name, ...); });
//
// and a tree file writes `kind: pressure`. PerceptFactory::with_registered_kinds reads
// them back from the registry.
#pragma once

#include <string>

#include "selfsim/perception_system/percept_factory.hpp"
#include "selfsim/registry/registry.hpp"

namespace selfsim::perception_system {

// The extension point's name, as the registry lists it.
inline constexpr const char* kPerceptKindPoint = "percept kind";

// Adds the kind `name` ("percept.KIND", KIND made of letters, digits and '_') to what the
// plugin registers. Throws selfsim::Error (so nothing of the plugin is registered) for a
// malformed name, a name of a standard kind, or no builder.
void add_percept_kind(PluginRegistrar& registrar, std::string name, std::string summary, PerceptFactory::Builder build);

// The builder a registered percept kind carries; throws selfsim::Error if `extension` is
// not a percept kind.
[[nodiscard]] const PerceptFactory::Builder& percept_kind_builder(const RegisteredExtension& extension);

}  // namespace selfsim::perception_system
