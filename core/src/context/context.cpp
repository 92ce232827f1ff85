#include "selfsim/context/context.hpp"

#include <algorithm>
#include <set>

#include "context_internal.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim {

namespace {

std::string in_quotes(std::string_view text) { return "'" + std::string(text) + "'"; }

void check_key(std::string_view key, const std::string& path) {
  if (key.empty()) throw ContextError("context " + in_quotes(path) + ": a key may not be empty");
}

void append_indent(std::string& out, int indent) { out.append(static_cast<std::size_t>(indent) * 2, ' '); }

}  // namespace

void detail::validate_context_name(std::string_view name, const std::string& where) {
  if (name.empty()) throw ContextError("cannot open a context with an empty name" + where);
  if (name.find('/') != std::string_view::npos) {
    throw ContextError("cannot open context " + in_quotes(name) + where + ": a context name may not contain '/'");
  }
}

Context::Context(std::string name, std::shared_ptr<Context> parent, std::weak_ptr<detail::RootRegistry> registry)
    : name_(std::move(name)), parent_(std::move(parent)), registry_(std::move(registry)) {
  if (parent_) {
    path_ = parent_->path_ + "/" + name_;
    depth_ = parent_->depth_ + 1;
  } else {
    path_ = name_;
  }
}

Context::~Context() = default;

void Context::require_active(std::string_view verb, std::optional<std::string_view> key) const {
  if (active_) return;
  std::string message = "context " + in_quotes(path_) + " has ended";
  if (!ended_by_.empty()) message += " (its ancestor " + in_quotes(ended_by_) + " ended while it was still open)";
  message += "; cannot " + std::string(verb);
  if (key) message += " " + in_quotes(*key);
  throw ContextError(message);
}

// --- Sub-contexts --------------------------------------------------------------------

ContextScope Context::begin_context(std::string_view name, std::initializer_list<Remap> remaps) {
  require_active("open sub-context", name);
  detail::validate_context_name(name, " under " + in_quotes(path_));
  std::shared_ptr<Context> child(new Context(std::string(name), shared_from_this(), {}));
  for (const Remap& remap : remaps) {
    check_key(remap.key, child->path_);
    check_key(remap.from, path_);
    if (remap.mode == Remap::Mode::Copy) {
      const Value* value = lookup(remap.from);
      if (value == nullptr) {
        throw ContextError("cannot open " + in_quotes(child->path_) + ": it maps " + in_quotes(remap.key) + " to " +
                           in_quotes(remap.from) + ", which is not set in " + in_quotes(path_) + " or its parents");
      }
      child->entries_.insert_or_assign(remap.key, Entry{*value});
    } else {
      child->entries_.insert_or_assign(remap.key, Entry{Alias{remap.from}});
    }
  }
  children_.push_back(child);  // last: a failed remap leaves no trace
  return ContextScope(std::move(child));
}

std::vector<std::string> Context::child_names() const {
  std::vector<std::string> names;
  for (const auto& weak : children_) {
    if (auto child = weak.lock()) names.push_back(child->name_);
  }
  return names;
}

void Context::end(const std::string& ended_by) noexcept {
  if (!active_) return;
  const std::shared_ptr<Context> self = shared_from_this();  // stay alive to the end of this call
  active_ = false;
  ended_by_ = ended_by;
  const std::string& cascade_from = ended_by.empty() ? path_ : ended_by;
  std::vector<std::weak_ptr<Context>> children = std::move(children_);
  children_.clear();
  for (auto& weak : children) {
    if (auto child = weak.lock()) child->end(cascade_from);
  }
  if (parent_ && parent_->active_) {
    std::erase_if(parent_->children_, [this](const std::weak_ptr<Context>& weak) {
      const auto sibling = weak.lock();
      return !sibling || sibling.get() == this;
    });
  }
  if (auto registry = registry_.lock()) {
    std::erase_if(registry->roots, [this](const std::weak_ptr<Context>& weak) {
      const auto root = weak.lock();
      return !root || root.get() == this;
    });
  }
  registry_.reset();
  entries_.clear();
  parent_.reset();
}

// --- Writing -------------------------------------------------------------------------

void Context::set_value(std::string_view key, Value value) {
  require_active("set", key);
  check_key(key, path_);
  if (const auto it = entries_.find(key); it != entries_.end()) {
    it->second = Entry{std::move(value)};
  } else {
    entries_.emplace(std::string(key), Entry{std::move(value)});
  }
}

void Context::set_from_parent(std::string_view key, std::string_view parent_key) {
  require_active("set", key);
  check_key(key, path_);
  if (!parent_) {
    throw ContextError("context " + in_quotes(path_) + " is a root: it has no parent to take " + in_quotes(parent_key) +
                       " from");
  }
  const Value* value = parent_->lookup_checked(parent_key, std::nullopt);
  Value copy = *value;
  set_value(key, std::move(copy));
}

void Context::alias(std::string_view key, std::string_view parent_key) {
  require_active("alias", key);
  check_key(key, path_);
  check_key(parent_key, path_);
  if (!parent_) {
    throw ContextError("context " + in_quotes(path_) + " is a root: " + in_quotes(key) + " cannot alias a parent's " +
                       in_quotes(parent_key));
  }
  entries_.insert_or_assign(std::string(key), Entry{Alias{std::string(parent_key)}});
}

bool Context::erase(std::string_view key) {
  require_active("erase", key);
  const auto it = entries_.find(key);
  if (it == entries_.end()) return false;
  entries_.erase(it);
  return true;
}

// --- Reading -------------------------------------------------------------------------

Context::Resolution Context::resolve(const Context* start, std::string_view key, bool record_aliases) {
  Resolution result;
  std::string_view wanted = key;
  for (const Context* ctx = start; ctx != nullptr; ctx = ctx->parent_.get()) {
    const auto it = ctx->entries_.find(wanted);
    if (it == ctx->entries_.end()) continue;
    if (const Value* value = std::get_if<Value>(&it->second)) {
      result.value = value;
      result.owner = ctx;
      return result;
    }
    // An alias: look for its target from the parent on (always upwards, so no cycles).
    wanted = std::get<Alias>(it->second).from;
    if (record_aliases) {
      result.aliases += (result.aliases.empty() ? in_quotes(it->first) : std::string()) + " -> " + in_quotes(wanted) +
                        " (alias in " + in_quotes(ctx->path_) + ")";
    }
  }
  return result;
}

const Value* Context::lookup(std::string_view key) const {
  require_active("read", key);
  return resolve(this, key, false).value;
}

const Value* Context::lookup_checked(std::string_view key, std::optional<ValueType> expected) const {
  if (const Value* value = lookup(key)) return value;
  const Resolution resolution = resolve(this, key, true);
  std::string message = "context " + in_quotes(path_) + ": key " + in_quotes(key) + " is missing";
  if (expected) message += " (expected " + std::string(to_string(*expected)) + ", found nothing)";
  if (!resolution.aliases.empty()) message += "; followed " + resolution.aliases + " to no value";
  message += "; searched " + in_quotes(path_);
  for (const Context* ctx = parent_.get(); ctx != nullptr; ctx = ctx->parent_.get())
    message += ", " + in_quotes(ctx->path_);
  const std::vector<std::string> keys = visible_keys();
  if (auto near = nearest_name(key, keys)) message += "; did you mean " + in_quotes(*near) + "?";
  if (keys.empty()) {
    message += "; no keys are set";
  } else {
    message += "; visible keys:";
    constexpr std::size_t max_listed = 12;
    for (std::size_t i = 0; i < keys.size() && i < max_listed; ++i) message += (i == 0 ? " " : ", ") + keys[i];
    if (keys.size() > max_listed) message += ", ... (" + std::to_string(keys.size()) + " in all)";
  }
  throw ContextError(message);
}

void Context::throw_wrong_type(std::string_view key, ValueType expected, const Value& actual) const {
  const Resolution resolution = resolve(this, key, true);
  std::string message = "context " + in_quotes(path_) + ": key " + in_quotes(key) + " has type " +
                        to_string(type_of(actual)) + ", expected " + to_string(expected) + " (value " +
                        to_string(actual);
  if (resolution.owner != nullptr) message += ", set in " + in_quotes(resolution.owner->path_);
  if (!resolution.aliases.empty()) message += ", via " + resolution.aliases;
  message += ")";
  throw ContextError(message);
}

bool Context::contains(std::string_view key) const { return lookup(key) != nullptr; }

bool Context::contains_local(std::string_view key) const {
  require_active("read", key);
  return entries_.find(key) != entries_.end();
}

std::optional<Value> Context::find(std::string_view key) const {
  if (const Value* value = lookup(key)) return *value;
  return std::nullopt;
}

std::vector<std::string> Context::local_keys() const {
  require_active("list its keys", std::nullopt);
  std::vector<std::string> keys;
  keys.reserve(entries_.size());
  for (const auto& [key, entry] : entries_) keys.push_back(key);
  return keys;
}

std::vector<std::string> Context::visible_keys() const {
  require_active("list its keys", std::nullopt);
  std::set<std::string, std::less<>> keys;
  for (const Context* ctx = this; ctx != nullptr; ctx = ctx->parent_.get()) {
    for (const auto& [key, entry] : ctx->entries_) {
      if (resolve(this, key, false).value != nullptr) keys.insert(key);
    }
  }
  return {keys.begin(), keys.end()};
}

// --- Debugging -----------------------------------------------------------------------

void Context::dump_entries(std::string& out, int indent, const std::vector<std::string>& shadowing_keys) const {
  for (const auto& [key, entry] : entries_) {
    append_indent(out, indent);
    out += key;
    if (const Value* value = std::get_if<Value>(&entry)) {
      out += " = " + describe(*value);
    } else {
      const std::string& from = std::get<Alias>(entry).from;
      out += " -> " + from + " (alias)";
      const Resolution target = resolve(parent_.get(), from, false);
      out += target.value != nullptr ? " = " + describe(*target.value) : std::string(" = <missing>");
    }
    if (std::find(shadowing_keys.begin(), shadowing_keys.end(), key) != shadowing_keys.end()) out += " (shadowed)";
    out += '\n';
  }
}

std::string Context::dump() const {
  std::string out = "context " + path_;
  if (!active_) {
    out += ended_by_.empty() ? " (ended)\n" : " (ended when " + ended_by_ + " ended)\n";
    return out;
  }
  out += '\n';
  std::vector<const Context*> chain;
  for (const Context* ctx = this; ctx != nullptr; ctx = ctx->parent_.get()) chain.push_back(ctx);
  std::reverse(chain.begin(), chain.end());
  for (std::size_t i = 0; i < chain.size(); ++i) {
    std::vector<std::string> shadowing;  // keys set by a context nearer to this one
    for (std::size_t j = i + 1; j < chain.size(); ++j) {
      for (const auto& [key, entry] : chain[j]->entries_) shadowing.push_back(key);
    }
    out += "  [" + chain[i]->path_ + "]\n";
    if (chain[i]->entries_.empty()) {
      out += "    (no local keys)\n";
    } else {
      chain[i]->dump_entries(out, 2, shadowing);
    }
  }
  return out;
}

void Context::dump_tree(std::string& out, int indent) const {
  append_indent(out, indent);
  out += "[" + name_ + "]\n";
  dump_entries(out, indent + 1, {});
  for (const auto& weak : children_) {
    if (auto child = weak.lock()) child->dump_tree(out, indent + 1);
  }
}

}  // namespace selfsim
