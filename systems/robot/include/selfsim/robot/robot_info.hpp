// What `selfsim robot info` prints about a robot model: its links, joints, degrees of
// freedom, limits, geometry and meshes (with vertex and triangle counts), as text for a
// person or as JSON for a program.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "selfsim/robot/robot_model.hpp"

namespace selfsim::robot {

[[nodiscard]] std::string robot_info_text(const RobotModel& model);

// {"name", "file", "root_link", "dof", "dof_names": [...],
//  "joints": [{"name", "type", "parent", "child", "axis", "origin": {"xyz", "rpy"},
//              "dof_index" (null if none), "mimic" (null or {"joint","multiplier","offset"}),
//              "limits": {"lower","upper","velocity","effort"} (null where unbounded)}],
//  "links": [{"name", "parent_joint" (null for the root), "collision": [...], "visual": [...]}],
//  "meshes": [{"uri", "path", "scale", "vertices", "triangles"}]}
// A geometry is {"type": "box"|"cylinder"|"sphere"|"mesh", "origin", and "size" | "radius",
// "length" | "radius" | "uri", "path", "scale", "vertices", "triangles"}.
[[nodiscard]] nlohmann::json robot_info_json(const RobotModel& model);

}  // namespace selfsim::robot
