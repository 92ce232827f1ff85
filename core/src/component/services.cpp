#include "selfsim/component/services.hpp"

#include <cxxabi.h>

#include <cstdlib>

#include "selfsim/util/nearest.hpp"

namespace selfsim {

std::string readable_type_name(const std::type_info& type) {
  int status = 0;
  char* demangled = abi::__cxa_demangle(type.name(), nullptr, nullptr, &status);
  std::string name = status == 0 && demangled != nullptr ? demangled : type.name();
  std::free(demangled);
  const std::string prefix = "selfsim::";
  for (auto at = name.find(prefix); at != std::string::npos; at = name.find(prefix, at)) name.erase(at, prefix.size());
  return name;
}

namespace {

std::string who(const std::string& component, const std::string& type) {
  return "component '" + component + "'" + (type.empty() ? std::string() : " (" + type + ")");
}

std::string service(const Services::Declaration& d) {
  return d.readable + (d.instance.empty() ? std::string() : " '" + d.instance + "'");
}

}  // namespace

std::string Services::service_use(const std::string& component, const std::string& component_type,
                                  const std::string& verb, const std::string& instance) {
  const std::string name = instance.empty() ? std::string() : " '" + instance + "'";
  if (component.empty()) return "a shared service" + name;
  return who(component, component_type) + " " + verb + " the service" + name;
}

void Services::install(Declaration declaration, std::shared_ptr<void> service_ptr) {
  auto& slot = services_[{declaration.type_name, declaration.instance}];
  if (slot) {
    std::string sentence = (declaration.component.empty() ? std::string("a shared ") + service(declaration)
                                                          : who(declaration.component, declaration.component_type) +
                                                                " provides the service " + service(declaration)) +
                           ", which ";
    std::string earlier;
    for (const auto& p : providers_) {
      if (p.type_name == declaration.type_name && p.instance == declaration.instance) earlier = p.component;
    }
    sentence += earlier.empty() ? "the run already has" : "component '" + earlier + "' already provides";
    throw Error(sentence);
  }
  slot = std::move(service_ptr);
  if (!declaration.component.empty()) providers_.push_back(std::move(declaration));
}

std::string Services::unmet_sentence(const Declaration& r) const {
  std::string sentence = who(r.component, r.component_type) + " requires the service " + service(r) +
                         ", which no component of this config provides";
  std::vector<std::string> notes;
  if (!r.provided_by.empty()) {
    std::string note = r.provided_by;
    const std::string placeholder = "{instance}";
    if (auto at = note.find(placeholder); at != std::string::npos) note.replace(at, placeholder.size(), r.instance);
    notes.push_back(note);
  }
  std::vector<std::string> instances;  // the same type under other names
  for (const auto& [key, slot] : services_) {
    if (key.first == r.type_name && slot) instances.push_back(key.second);
  }
  const auto near = r.instance.empty() ? std::nullopt : nearest_name(r.instance, instances);
  if (near) {
    notes.push_back("did you mean '" + *near + "'?");
  } else if (instances.size() == 1 && !instances[0].empty()) {
    notes.push_back("the run has one named '" + instances[0] + "'");
  }
  for (std::size_t k = 0; k < notes.size(); ++k) sentence += (k == 0 ? " (" : "; ") + notes[k];
  if (!notes.empty()) sentence += ")";
  return sentence;
}

std::vector<std::string> Services::requirement_errors(const std::string& component) const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> errors;
  for (const auto& r : requirements_) {
    if (r.optional || (!component.empty() && r.component != component)) continue;
    auto it = services_.find({r.type_name, r.instance});
    if (it != services_.end() && it->second) continue;
    errors.push_back(unmet_sentence(r));
  }
  return errors;
}

std::vector<Services::Declaration> Services::providers() const {
  std::lock_guard lock(mutex_);
  return providers_;
}

std::vector<Services::Declaration> Services::requirements() const {
  std::lock_guard lock(mutex_);
  return requirements_;
}

void Services::forget(const std::string& component) {
  std::lock_guard lock(mutex_);
  std::erase_if(requirements_, [&](const Declaration& d) { return d.component == component; });
  std::erase_if(providers_, [&](const Declaration& d) {
    if (d.component != component) return false;
    services_.erase({d.type_name, d.instance});
    return true;
  });
}

void Services::clear() {
  std::lock_guard lock(mutex_);
  services_.clear();
  providers_.clear();
  requirements_.clear();
}

}  // namespace selfsim
