#include "selfsim/segmentable_actions/binding.hpp"

namespace selfsim::segmentable_actions {

Binding Binding::copy(std::string key, std::string from) {
  Binding b;
  b.key = std::move(key);
  b.source = Source::Key;
  b.from = std::move(from);
  return b;
}

Binding Binding::related(std::string key, std::string from, std::string relation) {
  Binding b;
  b.key = std::move(key);
  b.source = Source::Relation;
  b.from = std::move(from);
  b.relation = std::move(relation);
  return b;
}

Binding Binding::fixed(std::string key, Value value) {
  Binding b;
  b.key = std::move(key);
  b.source = Source::Constant;
  b.constant = std::move(value);
  return b;
}

Binding Binding::computed(std::string key, std::string what, Compute compute) {
  Binding b;
  b.key = std::move(key);
  b.source = Source::Computed;
  b.what = std::move(what);
  b.compute = std::move(compute);
  return b;
}

std::string Binding::describe() const {
  switch (source) {
    case Source::Key:
      return key + " := " + from;
    case Source::Relation:
      return key + " := " + relation + "(" + from + ")";
    case Source::Constant:
      return key + " := " + to_string(constant);
    case Source::Computed:
      return key + " := " + what;
  }
  return key;
}

std::string label_value(const Value& value) {
  if (const auto* ref = std::get_if<ObjectRef>(&value)) return ref->id;
  if (const auto* text = std::get_if<std::string>(&value)) return *text;
  return to_string(value);
}

BoundValues resolve_bindings(const std::vector<Binding>& bindings, const Context& parent, const WorldView& world) {
  BoundValues out;
  out.values.reserve(bindings.size());
  for (const Binding& b : bindings) {
    switch (b.source) {
      case Binding::Source::Key: {
        std::optional<Value> v = parent.find(b.from);
        if (!v) {
          out.error = "cannot bind " + b.describe() + ": no '" + b.from + "' parameter";
          return out;
        }
        out.values.emplace_back(b.key, std::move(*v));
        break;
      }
      case Binding::Source::Relation: {
        std::optional<Value> v = parent.find(b.from);
        if (!v) {
          out.error = "cannot bind " + b.describe() + ": no '" + b.from + "' parameter";
          return out;
        }
        const auto* ref = std::get_if<ObjectRef>(&*v);
        if (ref == nullptr) {
          out.error = "cannot bind " + b.describe() + ": '" + b.from + "' is " + describe(*v) + ", not an object";
          return out;
        }
        const WorldObject* object = world.find(ref->id);
        if (object == nullptr) {
          out.error = "cannot bind " + b.describe() + ": " + ref->id + " is not in the world";
          return out;
        }
        std::optional<ObjectRef> related = object->relation(b.relation);
        if (!related) {
          out.error = "cannot bind " + b.describe() + ": " + ref->id + " has no " + b.relation;
          return out;
        }
        out.values.emplace_back(b.key, Value{*related});
        break;
      }
      case Binding::Source::Constant:
        out.values.emplace_back(b.key, b.constant);
        break;
      case Binding::Source::Computed: {
        std::string why;
        std::optional<Value> v = b.compute ? b.compute(parent, world, why) : std::nullopt;
        if (!v) {
          out.error = "cannot bind " + b.describe() + (why.empty() ? std::string() : ": " + why);
          return out;
        }
        out.values.emplace_back(b.key, std::move(*v));
        break;
      }
    }
  }
  return out;
}

}  // namespace selfsim::segmentable_actions
