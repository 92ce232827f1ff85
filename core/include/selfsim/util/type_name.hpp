// Type names across plugins. Channels and services are matched by their type's mangled
// name (a std::type_info's address differs from one shared object to the next), so a type
// is shared by name only if its name is unique: a type in an anonymous namespace is not
// (two plugins' "(anonymous namespace)::Reading" have the same name and would be cast
// into each other), and the bus and the services refuse one.
#pragma once

#include <string>
#include <typeinfo>

namespace selfsim {

// The type's full demangled name, e.g. "selfsim::world::VirtualWorld" (the mangled name
// if it does not demangle).
[[nodiscard]] std::string demangled_type_name(const std::type_info& type);

// Whether the type, or a type in its name (a template argument), is declared in an
// anonymous namespace.
[[nodiscard]] bool in_anonymous_namespace(const std::type_info& type);

// The same for T, worked out once per type (cheap enough for every call of a lookup).
template <typename T>
[[nodiscard]] bool in_anonymous_namespace() {
  static const bool anonymous = in_anonymous_namespace(typeid(T));
  return anonymous;
}

// Throws selfsim::Error if the type is in an anonymous namespace, with a sentence that
// starts with `use` ("component 'a' produces channel 'x'") and says to declare the type
// in a named namespace.
void refuse_anonymous_type(const std::type_info& type, const std::string& use);

}  // namespace selfsim
