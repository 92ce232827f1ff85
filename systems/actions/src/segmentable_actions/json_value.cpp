#include "selfsim/segmentable_actions/json_value.hpp"

#include "selfsim/segmentable_actions/error.hpp"

namespace selfsim::segmentable_actions {

Value value_from_json(const nlohmann::json& json, const std::string& where) {
  if (json.is_boolean()) return Value{json.get<bool>()};
  if (json.is_number_integer()) return Value{json.get<std::int64_t>()};
  if (json.is_number()) return Value{json.get<double>()};
  if (json.is_string()) {
    const std::string text = json.get<std::string>();
    if (text.size() > 1 && text[0] == '@') return Value{ObjectRef{text.substr(1)}};
    return Value{text};
  }
  if (json.is_array() && json.size() == 3 && json[0].is_number() && json[1].is_number() && json[2].is_number()) {
    return Value{Eigen::Vector3d(json[0].get<double>(), json[1].get<double>(), json[2].get<double>())};
  }
  throw SegmentableActionsError(where + ": " + json.dump() +
                                " is not a context value (a bool, number, string, \"@object\" or [x, y, z])");
}

}  // namespace selfsim::segmentable_actions
