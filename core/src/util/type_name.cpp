#include "selfsim/util/type_name.hpp"

#include <cxxabi.h>

#include <cstdlib>

#include "selfsim/util/error.hpp"

namespace selfsim {

std::string demangled_type_name(const std::type_info& type) {
  int status = 0;
  char* demangled = abi::__cxa_demangle(type.name(), nullptr, nullptr, &status);
  std::string name = status == 0 && demangled != nullptr ? demangled : type.name();
  std::free(demangled);
  return name;
}

bool in_anonymous_namespace(const std::type_info& type) {
  return demangled_type_name(type).find("(anonymous namespace)") != std::string::npos;
}

void refuse_anonymous_type(const std::type_info& type, const std::string& use) {
  const std::string name = demangled_type_name(type);
  if (name.find("(anonymous namespace)") == std::string::npos) return;
  throw Error(use + " with the type " + name +
              ", which is declared in an anonymous namespace; declare it in a named namespace: channel and "
              "service types are matched by name across plugins, and two plugins' anonymous-namespace types "
              "of the same name would be confused with each other");
}

}  // namespace selfsim
