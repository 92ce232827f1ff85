// The Context Tree (thesis 1.4.5): hierarchical runtime scoping for parameters and
// state. A tree holds separate roots: the robot's own execution context ("robot") and
// one simulation context per hypothesis about the human ("sim_h1", ...). Roots share
// nothing, so a write under one root is never seen under another.
//
//   ContextTree tree;
//   ContextScope robot = tree.begin_root("robot");
//   robot->set("target", ObjectRef{"door_1"});
//   ContextScope unlock = robot->begin_context("unlock", {Remap::copy("target", "key_of_target")});
//   unlock->get<ObjectRef>("target");   // the key; robot's "target" is still the door
//
// Lifetime and threading are described in context.hpp. A root outlives the tree object
// if its scope does (the tree only lists roots; it does not own them).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "selfsim/context/context.hpp"
#include "selfsim/context/context_error.hpp"
#include "selfsim/context/context_scope.hpp"
#include "selfsim/context/value.hpp"

namespace selfsim {

class ContextTree {
 public:
  ContextTree();
  ~ContextTree();
  ContextTree(const ContextTree&) = delete;
  ContextTree& operator=(const ContextTree&) = delete;
  ContextTree(ContextTree&&) noexcept;
  ContextTree& operator=(ContextTree&&) noexcept;

  // Opens a new root. Names are unique among the open roots of this tree and may not
  // be empty or contain '/'; a clash throws ContextError.
  [[nodiscard]] ContextScope begin_root(std::string_view name);

  // Names of the open roots, in opening order.
  [[nodiscard]] std::vector<std::string> root_names() const;
  // Paths of every open context, depth first, children in opening order.
  [[nodiscard]] std::vector<std::string> paths() const;
  // Every open context with its local entries, indented by depth. For logs.
  [[nodiscard]] std::string dump() const;

 private:
  std::shared_ptr<detail::RootRegistry> registry_;
};

}  // namespace selfsim
