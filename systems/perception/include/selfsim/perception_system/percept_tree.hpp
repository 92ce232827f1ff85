// PerceptTree: the Perception System's tree of percepts (thesis 1.4.1). Each datum is
// pushed from the root: every top-level percept evaluates it, and a percept passes it on
// to its children only when its match reaches its pass threshold (so a colour percept
// under a visual gate never sees auditory data). The evaluations of one datum form one
// PerceptCollection.
//
// The tree file (YAML):
//
//   percepts:
//     - kind: visual                 # name defaults to the kind
//       children:
//         - {kind: position}
//         - {kind: object_class, name: button, class: button}
//         - {kind: colour, name: red, h: [340, 20], s: [0.5, 1], v: [0.3, 1], pass: 0.5}
//
// Keys of a node: kind (required), name (unique in the tree), pass (threshold in [0, 1],
// default 0.5), children; every other key is a parameter of the kind. Errors name
// file:line:column.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "selfsim/perception_system/percept.hpp"
#include "selfsim/perception_system/percept_factory.hpp"

namespace selfsim::perception_system {

class PerceptTree {
 public:
  static constexpr int kRoot = -1;

  PerceptTree() = default;
  PerceptTree(PerceptTree&&) noexcept = default;
  PerceptTree& operator=(PerceptTree&&) noexcept = default;

  // Adds a node under `parent` (kRoot or an index returned earlier); returns its index.
  // Throws selfsim::Error for a duplicate name, a bad parent or a threshold outside [0, 1].
  int add(std::unique_ptr<Percept> percept, int parent = kRoot, double pass_threshold = 0.5);

  // Pushes one datum through the tree. `out` is overwritten (its capacity reused).
  void evaluate(const PerceptDatum& datum, PerceptCollection& out) const;
  [[nodiscard]] PerceptCollection evaluate(const PerceptDatum& datum) const;

  [[nodiscard]] std::size_t size() const noexcept { return nodes_.size(); }
  [[nodiscard]] const Percept& percept(int index) const { return *nodes_.at(static_cast<std::size_t>(index)).percept; }
  // Node names, depth first, indented by two spaces per level (for logs and --describe).
  [[nodiscard]] std::string outline() const;

 private:
  struct Node {
    std::unique_ptr<Percept> percept;
    double pass = 0.5;
    std::vector<int> children;
  };
  void visit(int index, const PerceptDatum& datum, PerceptCollection& out) const;

  std::vector<Node> nodes_;
  std::vector<int> roots_;
};

// Reads a tree file. Throws InputError naming file:line:column.
[[nodiscard]] PerceptTree load_percept_tree(const std::string& path, const PerceptFactory& factory);
// Parses tree YAML text; `file` names it in errors.
[[nodiscard]] PerceptTree parse_percept_tree(const std::string& text, const std::string& file,
                                             const PerceptFactory& factory);
// Builds a tree from the same structure given as JSON (a config's inline `tree` parameter);
// errors name `where` and the node's path, e.g. "percepts[0].children[2]".
[[nodiscard]] PerceptTree build_percept_tree(const nlohmann::json& tree, const SourceLocation& where,
                                             const PerceptFactory& factory);

}  // namespace selfsim::perception_system
