// The part of an SRDF (MoveIt's semantic robot description) the guard reads: its
// <disable_collisions link1=".." link2=".." reason=".."/> elements. Comments are skipped;
// everything else in the file is ignored.
#pragma once

#include <filesystem>
#include <string>

#include "selfsim/guard/allowed_collisions.hpp"

namespace selfsim::guard {

// The SRDF's disable_collisions pairs, reason "srdf:REASON". Throws InputError naming the
// file (and line) if it cannot be read or an element lacks link1 / link2.
[[nodiscard]] AllowedCollisions load_srdf_disabled_collisions(const std::filesystem::path& file);
[[nodiscard]] AllowedCollisions parse_srdf_disabled_collisions(const std::string& text, const std::string& source);

}  // namespace selfsim::guard
