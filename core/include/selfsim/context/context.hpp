// One node of the Context Tree: a map from keys to values whose lookups fall back to the
// parent's. Systems read their parameters from the context they run in; a Condition may
// open a sub-context, override or remap parameters for its children there, and its
// parent's values stay intact (thesis sections 1.4.5, 4.6 and 5.2).
//
// Lifetime. A Context is made by ContextTree::begin_root or Context::begin_context and
// is owned by the ContextScope they return; ending the scope ends the context. A child
// holds shared ownership of its parent, so a parent's memory outlives its children
// whatever order the scopes are destroyed in. Ending a context first ends every context
// still open below it (an open context always has open ancestors); any later use of an
// ended context, except the name/path/is_active queries, throws a ContextError saying
// which context ended it. Destroying scopes in any order is therefore safe. A Context&
// taken from a scope stays valid while that scope holds it (moving the scope does not
// move the context); parent() is valid while this context is open.
//
// Thread-safety: none inside. A tree and all its contexts are used by one thread at a
// time (the tick thread, which also evaluates the simulation contexts). Separate
// ContextTrees share nothing and may be used from different threads; a scope may be handed
// to another thread as long as its tree is never used by two threads at once.
#pragma once

#include <functional>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "selfsim/context/context_error.hpp"
#include "selfsim/context/context_scope.hpp"
#include "selfsim/context/value.hpp"

namespace selfsim {

namespace detail {
struct RootRegistry;
}

// How a sub-context takes a parameter from its parent (see Context::begin_context).
struct Remap {
  enum class Mode {
    Copy,   // the child's key is set to the parent's value as it is when the child opens
    Alias,  // the child's key reads the parent's key live, every lookup
  };
  std::string key;   // the key as the children read it ("target")
  std::string from;  // the key in the parent ("lock_of_target")
  Mode mode = Mode::Copy;

  [[nodiscard]] static Remap copy(std::string key, std::string from) {
    return {std::move(key), std::move(from), Mode::Copy};
  }
  [[nodiscard]] static Remap alias(std::string key, std::string from) {
    return {std::move(key), std::move(from), Mode::Alias};
  }
};

class Context : public std::enable_shared_from_this<Context> {
 public:
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  ~Context();

  // --- Identity (safe to call on an ended context) ---------------------------------
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  // Names from the root down joined by '/': "robot/button_on/push_button". Paths are
  // for people (messages, dumps); siblings may share a name.
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] std::size_t depth() const noexcept { return depth_; }
  [[nodiscard]] bool is_root() const noexcept { return depth_ == 0; }
  [[nodiscard]] bool is_active() const noexcept { return active_; }
  // The parent while this context is open; nullptr for a root or an ended context.
  [[nodiscard]] const Context* parent() const noexcept { return parent_.get(); }

  // --- Sub-contexts ---------------------------------------------------------------
  // Opens a child context. Each remap is applied in the new child before it is returned
  // (Copy: child.set(key, this->get(from)); Alias: child.alias(key, from)). A Copy remap
  // whose `from` is missing throws and no child is opened.
  [[nodiscard]] ContextScope begin_context(std::string_view name, std::initializer_list<Remap> remaps = {});
  // Names of the children currently open, in the order they were opened.
  [[nodiscard]] std::vector<std::string> child_names() const;

  // --- Writing (local to this context; never visible to the parent or siblings) ---
  template <typename T>
  void set(std::string_view key, T&& value) {
    set_value(key, make_value(std::forward<T>(value)));
  }
  void set_value(std::string_view key, Value value);
  // Copies the value `parent_key` has for the parent now (through its chain) into this
  // context as `key`. Throws like get() if the parent has no such key.
  void set_from_parent(std::string_view key, std::string_view parent_key);
  // Makes `key` read the parent's `parent_key` live: each lookup of `key` here or in a
  // descendant resolves `parent_key` starting at the parent. Not allowed on a root.
  void alias(std::string_view key, std::string_view parent_key);
  // Removes the local value or alias of `key`; lookups then fall back to the parent
  // again. Returns whether there was one. Never touches the parent.
  bool erase(std::string_view key);

  // --- Reading (falls back to the parent, then its parent, ...) -------------------
  [[nodiscard]] bool contains(std::string_view key) const;
  [[nodiscard]] bool contains_local(std::string_view key) const;
  [[nodiscard]] std::optional<Value> find(std::string_view key) const;

  // The value of `key` as T. Throws ContextError naming the key, this context's path,
  // the expected type and the actual one ("missing" if no context in the chain has it).
  // An int is accepted where a double is asked for (a parameter written as `1`).
  template <ContextValueType T>
  [[nodiscard]] T get(std::string_view key) const {
    const Value* value = lookup_checked(key, value_type_of<T>());
    return convert<T>(key, *value);
  }
  // As get(), but std::nullopt if the key is missing. A wrong type still throws: it is
  // a bug, not an absent parameter.
  template <ContextValueType T>
  [[nodiscard]] std::optional<T> try_get(std::string_view key) const {
    const Value* value = lookup(key);
    if (value == nullptr) return std::nullopt;
    return convert<T>(key, *value);
  }
  // As try_get(), with a default for a missing key.
  template <ContextValueType T>
  [[nodiscard]] T get_or(std::string_view key, T fallback) const {
    std::optional<T> found = try_get<T>(key);
    return found ? std::move(*found) : std::move(fallback);
  }

  // Keys set (or aliased) in this context itself, sorted.
  [[nodiscard]] std::vector<std::string> local_keys() const;
  // Every key a lookup here can find, through the whole chain, sorted.
  [[nodiscard]] std::vector<std::string> visible_keys() const;

  // --- Debugging -------------------------------------------------------------------
  // The chain from the root down to this context, each with its local entries; entries
  // hidden by a more specific context are marked "(shadowed)". For logs.
  [[nodiscard]] std::string dump() const;

 private:
  friend class ContextTree;
  friend class ContextScope;

  struct Alias {
    std::string from;
  };
  using Entry = std::variant<Value, Alias>;

  Context(std::string name, std::shared_ptr<Context> parent, std::weak_ptr<detail::RootRegistry> registry);

  // Throws ContextError if this context has ended: "...; cannot <verb> '<key>'".
  void require_active(std::string_view verb, std::optional<std::string_view> key) const;
  // Where a lookup ended: the value (nullptr if none), the context whose entry held it,
  // and the aliases followed on the way ("'target' -> 'lock_of_target' in 'robot'").
  struct Resolution {
    const Value* value = nullptr;
    const Context* owner = nullptr;
    std::string aliases;
  };
  // Follows `key` from `start` up the chain, through aliases. Does not check activity.
  [[nodiscard]] static Resolution resolve(const Context* start, std::string_view key, bool record_aliases);

  // The value `key` resolves to from here, or nullptr. Throws if this context has ended.
  [[nodiscard]] const Value* lookup(std::string_view key) const;
  // As lookup(), but a missing key throws (naming `expected`, if given).
  [[nodiscard]] const Value* lookup_checked(std::string_view key, std::optional<ValueType> expected) const;
  [[noreturn]] void throw_wrong_type(std::string_view key, ValueType expected, const Value& actual) const;

  template <ContextValueType T>
  [[nodiscard]] T convert(std::string_view key, const Value& value) const {
    if (const T* typed = std::get_if<T>(&value)) return *typed;
    if constexpr (std::same_as<T, double>) {
      if (const auto* integer = std::get_if<std::int64_t>(&value)) return static_cast<double>(*integer);
    }
    throw_wrong_type(key, value_type_of<T>(), value);
  }

  // Ends this context and its open descendants. `ended_by` is empty when it is this
  // context's own end, else the path of the ancestor whose end cascaded here.
  void end(const std::string& ended_by) noexcept;
  void dump_tree(std::string& out, int indent) const;
  void dump_entries(std::string& out, int indent, const std::vector<std::string>& shadowing_keys) const;

  std::string name_;
  std::string path_;
  std::size_t depth_ = 0;
  bool active_ = true;
  std::string ended_by_;                          // set when an ancestor's end ended this one
  std::shared_ptr<Context> parent_;               // keeps the parent alive; reset on end
  std::vector<std::weak_ptr<Context>> children_;  // open children, in opening order
  std::map<std::string, Entry, std::less<>> entries_;
  std::weak_ptr<detail::RootRegistry> registry_;  // roots only: the tree's list of roots
};

}  // namespace selfsim
