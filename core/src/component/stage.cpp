#include "selfsim/component/stage.hpp"

namespace selfsim {

const char* to_string(Stage stage) {
  switch (stage) {
    case Stage::Sense:
      return "sense";
    case Stage::Perceive:
      return "perceive";
    case Stage::Believe:
      return "believe";
    case Stage::Map:
      return "map";
    case Stage::Segment:
      return "segment";
    case Stage::Match:
      return "match";
    case Stage::Infer:
      return "infer";
    case Stage::Act:
      return "act";
    case Stage::Motor:
      return "motor";
    case Stage::Guard:
      return "guard";
    case Stage::Actuate:
      return "actuate";
  }
  return "?";
}

std::optional<Stage> stage_from_string(std::string_view name) {
  for (Stage stage : kAllStages) {
    if (name == to_string(stage)) return stage;
  }
  return std::nullopt;
}

}  // namespace selfsim
