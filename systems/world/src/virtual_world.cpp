// The out-of-line parts of the VirtualWorld interface (virtual_world.hpp).
#include "selfsim/world/virtual_world.hpp"

namespace selfsim::world {

VirtualWorld::~VirtualWorld() = default;
WorldError::~WorldError() = default;

std::vector<guard::WorldObject> VirtualWorld::robot_bodies() const { return {}; }

const ButtonState* WorldState::button(std::string_view id) const {
  for (const auto& b : buttons) {
    if (b.id == id) return &b;
  }
  return nullptr;
}

const DoorState* WorldState::door(std::string_view id) const {
  for (const auto& d : doors) {
    if (d.id == id) return &d;
  }
  return nullptr;
}

}  // namespace selfsim::world
