// A loaded shared object (dlopen with RTLD_NOW | RTLD_LOCAL), closed when the last owner
// lets go. Registered types and the components made from them share ownership, so a
// plugin's code cannot be unmapped while anything made from it is alive.
#pragma once

#include <memory>
#include <string>

namespace selfsim {

class Library {
 public:
  // Throws selfsim::Error naming the file: missing, not a shared object, unresolved symbols.
  [[nodiscard]] static std::shared_ptr<Library> open(const std::string& path);

  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;
  ~Library();

  [[nodiscard]] void* symbol(const char* name) const;  // nullptr when absent
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  Library(std::string path, void* handle) : path_(std::move(path)), handle_(handle) {}
  std::string path_;
  void* handle_;
};

}  // namespace selfsim
