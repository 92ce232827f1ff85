// DoorLogic: what the sliding doors do with the pushes the scene measures each step.
// Pushed from its back (an intruder reaching into the half of the panel toward -direction),
// a door slides forward by how far the deepest intruder reaches in; pushed from its front,
// back toward closed by as much; pushed from both sides in one step, it stays. Its slide is
// clamped to [0, travel] and stays where it is left (friction). It is open while it has
// slid at least open_at; opening and closing are reported once each, with who pushed.
#pragma once

#include <cstddef>
#include <vector>

#include "bullet_scene.hpp"
#include "world_file.hpp"

namespace selfsim::world {

struct DoorEvent {
  enum class Kind { Opened, Closed };
  Kind kind = Kind::Opened;
  std::size_t door = 0;
  std::ptrdiff_t by = -1;  // the intruder that pushed (BulletScene::intruders())
};

class DoorLogic {
 public:
  // `doors` as WorldFile gives them (their slide at the start is their offset).
  explicit DoorLogic(const std::vector<DoorSpec>& doors);

  // One step with each door's push (indexed like `doors`); appends openings and closings
  // to `events`, in door order.
  void step(const std::vector<BulletScene::Push>& push, std::vector<DoorEvent>& events);

  [[nodiscard]] std::size_t size() const { return doors_.size(); }
  [[nodiscard]] double offset(std::size_t d) const { return doors_[d].offset; }
  [[nodiscard]] bool open(std::size_t d) const { return doors_[d].open; }

 private:
  struct Door {
    double travel = 0.0;
    double open_at = 0.0;
    double offset = 0.0;
    bool open = false;
  };
  std::vector<Door> doors_;
};

}  // namespace selfsim::world
