// Context values written in configs and YAML action libraries: true, 3, 0.5, "text",
// [x, y, z], and "@id" for a world object (ObjectRef).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "selfsim/context/value.hpp"

namespace selfsim::segmentable_actions {

// Throws SegmentableActionsError naming `where` for null, objects and other arrays.
[[nodiscard]] Value value_from_json(const nlohmann::json& json, const std::string& where);

}  // namespace selfsim::segmentable_actions
