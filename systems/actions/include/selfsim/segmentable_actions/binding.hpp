// How a Condition fills the sub-context it opens for its children (thesis 4.6): each
// Binding sets one key there, from a key of the parent context, from a relation of the
// object a parent key names ("target" := lock_of(target)), from a constant, or from a
// function of the parent context and the world ("target" := the block on the
// destination). All values are read from the parent before any is written, so
// {door := target, target := key_of(target)} swaps correctly.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "selfsim/context/context.hpp"
#include "selfsim/segmentable_actions/world_view.hpp"

namespace selfsim::segmentable_actions {

struct Binding {
  enum class Source { Key, Relation, Constant, Computed };
  // A computed value, or nullopt with `why` filled in.
  using Compute = std::function<std::optional<Value>(const Context& parent, const WorldView& world, std::string& why)>;

  std::string key;  // the key the children read
  Source source = Source::Key;
  std::string from;      // Key, Relation: the parent's key
  std::string relation;  // Relation: the relation of the object at `from` ("lock_of")
  Value constant;        // Constant
  Compute compute;       // Computed
  std::string what;      // Computed: what it computes, for messages ("the block on destination")

  [[nodiscard]] static Binding copy(std::string key, std::string from);
  [[nodiscard]] static Binding related(std::string key, std::string from, std::string relation);
  [[nodiscard]] static Binding fixed(std::string key, Value value);
  [[nodiscard]] static Binding computed(std::string key, std::string what, Compute compute);

  // "target := lock_of(target)", for messages.
  [[nodiscard]] std::string describe() const;
};

// The values a list of bindings gives in `parent`, or the first reason one cannot be
// resolved ("blue has no lock_of").
struct BoundValues {
  std::vector<std::pair<std::string, Value>> values;
  std::optional<std::string> error;
};
[[nodiscard]] BoundValues resolve_bindings(const std::vector<Binding>& bindings, const Context& parent,
                                           const WorldView& world);

// A parameter value as a label shows it: an object by its id, a string unquoted, others
// as selfsim::to_string.
[[nodiscard]] std::string label_value(const Value& value);

}  // namespace selfsim::segmentable_actions
