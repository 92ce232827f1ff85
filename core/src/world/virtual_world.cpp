#include "selfsim/world/virtual_world.hpp"

namespace selfsim::world {

VirtualWorld::~VirtualWorld() = default;
WorldError::~WorldError() = default;

const ButtonState* WorldState::button(std::string_view id) const {
  for (const auto& b : buttons) {
    if (b.id == id) return &b;
  }
  return nullptr;
}

}  // namespace selfsim::world
