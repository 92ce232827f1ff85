#include "button_logic.hpp"

#include <algorithm>

namespace selfsim::world {

ButtonLogic::ButtonLogic(const std::vector<ButtonSpec>& buttons) {
  for (const auto& spec : buttons) {
    Button b;
    b.travel = spec.travel;
    b.press_depth = spec.press_depth;
    b.release_depth = spec.release_depth;
    b.on = spec.on;
    for (std::size_t i = 0; i < buttons.size(); ++i) {
      if (buttons[i].id == spec.locked_by) b.lock = static_cast<std::ptrdiff_t>(i);
    }
    buttons_.push_back(b);
  }
  for (auto& b : buttons_) b.locked = b.lock >= 0 && buttons_[static_cast<std::size_t>(b.lock)].on;
  toggled_.reserve(buttons_.size());
}

void ButtonLogic::step(const std::vector<BulletScene::Reach>& reach, std::vector<ButtonEvent>& events) {
  toggled_.clear();
  for (std::size_t i = 0; i < buttons_.size(); ++i) {
    Button& b = buttons_[i];
    // Where the intruder would push the cap; a locked cap stays where it is, at rest.
    const double pushed = std::clamp(reach[i].depth, 0.0, b.travel);
    b.depth = b.locked ? 0.0 : pushed;
    if (pushed >= b.press_depth && b.armed) {
      b.armed = false;
      if (b.locked) {
        events.push_back({ButtonEvent::Kind::Blocked, i, b.on, reach[i].intruder});
      } else {
        b.on = !b.on;
        toggled_.push_back(i);
        events.push_back({ButtonEvent::Kind::Toggled, i, b.on, reach[i].intruder});
      }
    } else if (pushed < b.release_depth) {
      b.armed = true;
    }
  }
  if (toggled_.empty()) return;
  for (std::size_t i = 0; i < buttons_.size(); ++i) {
    Button& b = buttons_[i];
    if (b.lock < 0) continue;
    const bool locked = buttons_[static_cast<std::size_t>(b.lock)].on;
    if (locked == b.locked) continue;
    b.locked = locked;
    if (locked) b.depth = 0.0;
    events.push_back({ButtonEvent::Kind::LockChanged, i, locked, -1});
  }
}

}  // namespace selfsim::world
