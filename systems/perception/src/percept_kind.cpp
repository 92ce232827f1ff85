#include "selfsim/perception_system/percept_kind.hpp"

#include <algorithm>
#include <any>

#include "selfsim/util/error.hpp"

namespace selfsim::perception_system {

namespace {

bool is_kind_character(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

}  // namespace

void add_percept_kind(PluginRegistrar& registrar, std::string name, std::string summary,
                      PerceptFactory::Builder build) {
  const std::string prefix = "percept.";
  const std::string kind = name.starts_with(prefix) ? name.substr(prefix.size()) : std::string();
  if (kind.empty() || !std::all_of(kind.begin(), kind.end(), is_kind_character)) {
    throw Error("percept kind '" + name +
                "' is not of the form percept.KIND with KIND made of letters, digits and '_' "
                "(for example percept.pressure, written 'kind: pressure' in a percept tree)");
  }
  if (PerceptFactory::is_standard_kind(kind)) {
    throw Error("percept kind '" + name + "': '" + kind + "' is one of the core's standard percept kinds");
  }
  if (!build) throw Error("percept kind '" + name + "' has no builder");
  ExtensionInfo info;
  info.point = kPerceptKindPoint;
  info.usage = "'kind: " + kind + "' in a percept.tree's tree";
  info.name = std::move(name);
  info.summary = std::move(summary);
  info.factory = std::move(build);
  registrar.add_extension(std::move(info));
}

const PerceptFactory::Builder& percept_kind_builder(const RegisteredExtension& extension) {
  const auto* build = std::any_cast<PerceptFactory::Builder>(&extension.info.factory);
  if (extension.info.point != kPerceptKindPoint || !build) {
    throw Error("'" + extension.info.name + "' from plugin '" + extension.plugin.name + "' is a " +
                extension.info.point + ", not a percept kind");
  }
  return *build;
}

}  // namespace selfsim::perception_system
