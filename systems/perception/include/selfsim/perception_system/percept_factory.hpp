// PerceptFactory: builders of percepts keyed by kind ("colour", "visual"...), so a tree
// can be built from a file (BehaviorTree.CPP's factory, for percepts). A value: each
// tree component owns one. with_standard_kinds() has the kinds of percepts.hpp;
// with_registered_kinds(registry) adds every kind plugins registered
// (add_percept_kind(registrar, "percept.KIND", ...), written `kind: KIND` in a tree), each
// percept they build keeping its plugin's library loaded.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "selfsim/perception_system/percept.hpp"

namespace selfsim {
class Registry;
}

namespace selfsim::perception_system {

class PerceptFactory {
 public:
  // Builds a percept named `name` from its parameters; throws InputError (params.fail).
  using Builder = std::function<std::unique_ptr<Percept>(const std::string& name, const PerceptParams& params)>;

  struct Kind {
    std::string summary;  // one line, with its parameters
    Builder build;
  };

  // The kinds of percepts.hpp.
  [[nodiscard]] static PerceptFactory with_standard_kinds();
  // The standard kinds plus every percept kind in `registry` (`percept.KIND` as `KIND`).
  // A plugin kind's builder and every percept it builds hold the plugin's library, so the
  // factory and its trees may outlive the registry. A builder that throws something other
  // than InputError, or builds nothing, fails as an InputError at the node.
  [[nodiscard]] static PerceptFactory with_registered_kinds(const Registry& registry);
  // Whether `kind` ("colour") is one of the standard kinds; a plugin may not register it.
  [[nodiscard]] static bool is_standard_kind(const std::string& kind);

  // Throws selfsim::Error if the kind exists.
  void add(const std::string& kind, std::string summary, Builder build);
  [[nodiscard]] bool has(const std::string& kind) const { return kinds_.count(kind) != 0; }
  [[nodiscard]] std::vector<std::string> kinds() const;  // sorted
  [[nodiscard]] const Kind* find(const std::string& kind) const;
  // "kind: summary" lines, for documentation.
  [[nodiscard]] std::string describe() const;

  // Builds one percept; an unknown kind fails at `params.node_location()` with the nearest
  // known kind; unused parameters fail at their key.
  [[nodiscard]] std::unique_ptr<Percept> build(const std::string& kind, const std::string& name,
                                               const PerceptParams& params) const;

 private:
  std::map<std::string, Kind> kinds_;
};

}  // namespace selfsim::perception_system
