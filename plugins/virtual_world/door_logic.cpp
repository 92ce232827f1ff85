#include "door_logic.hpp"

#include <algorithm>

namespace selfsim::world {

DoorLogic::DoorLogic(const std::vector<DoorSpec>& doors) {
  for (const auto& spec : doors) {
    Door d;
    d.travel = spec.travel;
    d.open_at = spec.open_at;
    d.offset = std::clamp(spec.offset, 0.0, spec.travel);
    d.open = d.offset >= d.open_at;
    doors_.push_back(d);
  }
}

void DoorLogic::step(const std::vector<BulletScene::Push>& push, std::vector<DoorEvent>& events) {
  for (std::size_t i = 0; i < doors_.size(); ++i) {
    Door& d = doors_[i];
    const BulletScene::Push& p = push[i];
    const bool from_back = p.forward_by >= 0 && p.forward > 0.0;
    const bool from_front = p.back_by >= 0 && p.back > 0.0;
    if (from_back == from_front) continue;  // untouched, or held from both sides
    const std::ptrdiff_t by = from_back ? p.forward_by : p.back_by;
    d.offset = std::clamp(from_back ? d.offset + p.forward : d.offset - p.back, 0.0, d.travel);
    const bool open = d.offset >= d.open_at;
    if (open == d.open) continue;
    d.open = open;
    events.push_back({open ? DoorEvent::Kind::Opened : DoorEvent::Kind::Closed, i, by});
  }
}

}  // namespace selfsim::world
