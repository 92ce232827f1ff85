// PerceptFactory: builders of percepts keyed by kind ("colour", "visual"...), so a tree
// can be built from a file (BehaviorTree.CPP's factory, for percepts). A value: each
// tree component owns one; with_standard_kinds() has the kinds of percepts.hpp, and a
// plugin may add its own kinds (a class with virtual functions: define it in the core,
// or keep it inside the plugin that builds the tree).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "selfsim/perception_system/percept.hpp"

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
