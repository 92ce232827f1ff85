// The ordered stages of one scheduler tick (docs/architecture.md). Components run stage by
// stage; within a stage, in the order the config lists them.
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace selfsim {

enum class Stage { Sense, Perceive, Believe, Map, Segment, Match, Infer, Act, Motor, Guard, Actuate };

inline constexpr std::array<Stage, 11> kAllStages = {Stage::Sense,   Stage::Perceive, Stage::Believe, Stage::Map,
                                                     Stage::Segment, Stage::Match,    Stage::Infer,   Stage::Act,
                                                     Stage::Motor,   Stage::Guard,    Stage::Actuate};

[[nodiscard]] const char* to_string(Stage stage);
[[nodiscard]] std::optional<Stage> stage_from_string(std::string_view name);

// Motor, guard and actuate: a failure here makes the robot hold its last safe pose.
[[nodiscard]] constexpr bool is_motor_path(Stage stage) {
  return stage == Stage::Motor || stage == Stage::Guard || stage == Stage::Actuate;
}

}  // namespace selfsim
