#include "selfsim/robot/resource.hpp"

#include <cctype>

#include "selfsim/util/error.hpp"

namespace selfsim::robot {
namespace {

std::string percent_decode(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '%' && i + 2 < text.size() && std::isxdigit(static_cast<unsigned char>(text[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(text[i + 2]))) {
      out.push_back(static_cast<char>(std::stoi(std::string(text.substr(i + 1, 2)), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(text[i]);
    }
  }
  return out;
}

std::string known_packages(const PackagePaths& packages) {
  if (packages.empty()) return "no package paths were given";
  std::string out = "known packages:";
  for (const auto& [name, dir] : packages) out += " " + name;
  return out;
}

}  // namespace

std::filesystem::path resolve_resource(std::string_view uri, const std::filesystem::path& base_dir,
                                       const PackagePaths& packages) {
  if (uri.empty()) throw Error("empty file name");
  constexpr std::string_view package_scheme = "package://";
  constexpr std::string_view file_scheme = "file://";
  if (uri.starts_with(package_scheme)) {
    std::string_view rest = uri.substr(package_scheme.size());
    const auto slash = rest.find('/');
    const std::string_view name = rest.substr(0, slash);
    const std::string_view inside = slash == std::string_view::npos ? std::string_view() : rest.substr(slash + 1);
    if (name.empty()) throw Error("'" + std::string(uri) + "' names no package");
    const auto it = packages.find(name);
    if (it == packages.end()) {
      throw Error("'" + std::string(uri) + "' is in package '" + std::string(name) +
                  "', whose folder is not known (give it as a package path " + std::string(name) + "=DIR; " +
                  known_packages(packages) + ")");
    }
    return (it->second / percent_decode(inside)).lexically_normal();
  }
  std::filesystem::path path;
  if (uri.starts_with(file_scheme)) {
    path = percent_decode(uri.substr(file_scheme.size()));
  } else {
    const auto colon = uri.find("://");
    if (colon != std::string_view::npos) {
      throw Error("'" + std::string(uri) + "' uses the scheme '" + std::string(uri.substr(0, colon)) +
                  "://'; only package://, file:// and file paths are supported");
    }
    path = percent_decode(uri);
  }
  if (path.is_relative()) path = base_dir / path;
  return path.lexically_normal();
}

void add_package_path(PackagePaths& packages, std::string_view name_equals_dir) {
  const auto eq = name_equals_dir.find('=');
  if (eq == std::string_view::npos || eq == 0 || eq + 1 == name_equals_dir.size()) {
    throw Error("package path '" + std::string(name_equals_dir) + "' is not of the form NAME=DIR");
  }
  const std::string name(name_equals_dir.substr(0, eq));
  std::filesystem::path dir(std::string(name_equals_dir.substr(eq + 1)));
  dir = std::filesystem::absolute(dir).lexically_normal();
  const auto [it, inserted] = packages.emplace(name, dir);
  if (!inserted && it->second != dir) {
    throw Error("package '" + name + "' is given twice, as " + it->second.string() + " and " + dir.string());
  }
}

}  // namespace selfsim::robot
