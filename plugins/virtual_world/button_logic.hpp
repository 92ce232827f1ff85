// ButtonLogic: what the buttons do with the reach the scene measures each step. A free
// button's cap follows the deepest intruder down (clamped to its travel) and springs back
// when released; pushed to its press depth it toggles (once: it is re-armed only when the
// cap comes back above its release depth). A locked button (its lock is on) does not move
// or toggle; a push on it that would have been a press is reported once as blocked. When
// a lock toggles, the button it locks is locked or freed at the end of that step, so what
// one step does never depends on the order the buttons are visited in.
#pragma once

#include <cstddef>
#include <vector>

#include "bullet_scene.hpp"
#include "world_file.hpp"

namespace selfsim::world {

struct ButtonEvent {
  enum class Kind { Toggled, Blocked, LockChanged };
  Kind kind = Kind::Toggled;
  std::size_t button = 0;
  bool value = false;      // Toggled: on; LockChanged: locked
  std::ptrdiff_t by = -1;  // Toggled, Blocked: the intruder (BulletScene::intruders())
};

class ButtonLogic {
 public:
  // `buttons` as WorldFile gives them (locks resolved both ways).
  explicit ButtonLogic(const std::vector<ButtonSpec>& buttons);

  // One step with each button's reach (indexed like `buttons`); appends what happened to
  // `events`, in button order: toggles and blocked presses first, then lock changes.
  void step(const std::vector<BulletScene::Reach>& reach, std::vector<ButtonEvent>& events);

  [[nodiscard]] std::size_t size() const { return buttons_.size(); }
  [[nodiscard]] double depth(std::size_t b) const { return buttons_[b].depth; }
  [[nodiscard]] bool on(std::size_t b) const { return buttons_[b].on; }
  [[nodiscard]] bool locked(std::size_t b) const { return buttons_[b].locked; }
  // The button that locks b (-1: none).
  [[nodiscard]] std::ptrdiff_t lock_of(std::size_t b) const { return buttons_[b].lock; }

 private:
  struct Button {
    double travel = 0.0;
    double press_depth = 0.0;
    double release_depth = 0.0;
    std::ptrdiff_t lock = -1;  // index of the button that locks this one
    bool on = false;
    bool locked = false;
    bool armed = true;  // a push past the press depth counts
    double depth = 0.0;
  };
  std::vector<Button> buttons_;
  std::vector<std::size_t> toggled_;  // scratch, reused every step
};

}  // namespace selfsim::world
