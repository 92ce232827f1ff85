// Where the files a URDF names are: `package://NAME/rest` resolves to DIR/rest for a
// package path NAME=DIR given by the caller; `file:///abs` is absolute; `file://rel`, and
// a plain relative path, resolve against the URDF's folder; a plain absolute path is
// taken as is. Percent escapes (%20) are decoded.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <string_view>

namespace selfsim::robot {

// Package name -> its folder.
using PackagePaths = std::map<std::string, std::filesystem::path, std::less<>>;

// The file `uri` names. Does not check that it exists. Throws selfsim::Error for a
// package:// URI whose package is not in `packages` (naming the known ones), an empty
// URI, or an unsupported scheme (http://, ...).
[[nodiscard]] std::filesystem::path resolve_resource(std::string_view uri, const std::filesystem::path& base_dir,
                                                     const PackagePaths& packages);

// Parses "NAME=DIR" (the CLI's --package-path) into `packages`. A relative DIR is taken
// relative to the current directory. Throws selfsim::Error on a malformed entry or a
// name given twice with different folders.
void add_package_path(PackagePaths& packages, std::string_view name_equals_dir);

}  // namespace selfsim::robot
