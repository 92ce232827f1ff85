#include "selfsim/segmentable_actions/motion_port.hpp"

#include "selfsim/segmentable_actions/binding.hpp"

namespace selfsim::segmentable_actions {

MotionPort::~MotionPort() = default;

std::string MotionRequest::describe() const {
  std::string text = motion;
  if (target) text += " on " + target->id;
  if (position) text += " to " + to_string(Value{*position});
  return text;
}

const char* to_string(MotionState state) noexcept {
  switch (state) {
    case MotionState::Running:
      return "running";
    case MotionState::Succeeded:
      return "succeeded";
    case MotionState::Failed:
      return "failed";
  }
  return "?";
}

}  // namespace selfsim::segmentable_actions
