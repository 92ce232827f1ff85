#include "selfsim/plugin/library.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <fstream>

#include "selfsim/util/error.hpp"

namespace selfsim {

namespace {
bool has_elf_magic(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  return in.gcount() == 4 && magic[0] == 0x7f && magic[1] == 'E' && magic[2] == 'L' && magic[3] == 'F';
}
}  // namespace

std::shared_ptr<Library> Library::open(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error("plugin file '" + path + "' does not exist");
  if (fs::is_directory(path, ec)) throw Error("plugin file '" + path + "' is a folder, not a shared object");
  if (!has_elf_magic(path)) {
    throw Error("plugin file '" + path + "' is not a shared object (it does not start with an ELF header)");
  }
  dlerror();
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    throw Error("cannot load plugin file '" + path + "': " + (why ? why : "dlopen failed"));
  }
  return std::shared_ptr<Library>(new Library(path, handle));
}

Library::~Library() {
  if (handle_) dlclose(handle_);
}

void* Library::symbol(const char* name) const {
  dlerror();
  return dlsym(handle_, name);
}

}  // namespace selfsim
