#include "selfsim/segmentable_actions/testing/test_world.hpp"

#include <algorithm>
#include <sstream>

#include "selfsim/util/error.hpp"

namespace selfsim::segmentable_actions::testing {

TestWorld::TestWorld() : TestWorld(Options{}) {}
TestWorld::TestWorld(Options options) : options_(options) {}

WorldObject& TestWorld::add(WorldObject object) {
  const std::string id = object.id;
  auto [it, inserted] = objects_.insert_or_assign(id, std::move(object));
  return it->second;
}

WorldObject& TestWorld::add_button(const std::string& id, const Eigen::Vector3d& position, bool lit) {
  return add(WorldObject{id, "button", position, {{"lit", Value{lit}}, {"locked", Value{false}}}});
}

WorldObject& TestWorld::add_lock(const std::string& id, const std::string& button, const Eigen::Vector3d& position,
                                 bool on) {
  WorldObject& b = object(button);
  b.properties["lock_of"] = Value{ObjectRef{id}};
  b.properties["locked"] = Value{on};
  return add(WorldObject{id, "lock", position, {{"on", Value{on}}, {"locks", Value{ObjectRef{button}}}}});
}

WorldObject& TestWorld::add_door(const std::string& id, const std::string& key, const Eigen::Vector3d& position,
                                 bool locked) {
  return add(WorldObject{
      id, "door", position, {{"locked", Value{locked}}, {"open", Value{false}}, {"key_of", Value{ObjectRef{key}}}}});
}

WorldObject& TestWorld::add_key(const std::string& id, const Eigen::Vector3d& position) {
  return add(WorldObject{id, "key", position, {{"held", Value{false}}}});
}

WorldObject& TestWorld::add_block(const std::string& id, const Eigen::Vector3d& position) {
  return add(WorldObject{id, "block", position, {}});
}

bool TestWorld::remove(const std::string& id) { return objects_.erase(id) != 0; }

WorldObject& TestWorld::object(const std::string& id) {
  auto it = objects_.find(id);
  if (it == objects_.end()) throw Error("the test world has no object '" + id + "'");
  return it->second;
}

void TestWorld::set_agent(Agent agent, AgentState state) { agents_[agent] = std::move(state); }

void TestWorld::reject(const std::string& motion, const std::string& target, const std::string& reason, int times) {
  rejections_.push_back({motion, target, reason, times});
}

void TestWorld::clear_rejections() { rejections_.clear(); }

const WorldObject* TestWorld::find(std::string_view id) const {
  auto it = objects_.find(id);
  return it == objects_.end() ? nullptr : &it->second;
}

void TestWorld::visit(const std::function<void(const WorldObject&)>& visit) const {
  for (const auto& [id, object] : objects_) visit(object);
}

std::optional<AgentState> TestWorld::agent(Agent agent) const {
  auto it = agents_.find(agent);
  if (it == agents_.end()) return std::nullopt;
  return it->second;
}

MotionId TestWorld::request(const MotionRequest& request) {
  requests_.push_back(request);
  const MotionId id = next_id_++;
  Motion motion{request, {}, options_.motion_ticks};
  for (Rejection& r : rejections_) {
    if (r.times == 0 || r.motion != request.motion) continue;
    if (!r.target.empty() && !(request.target && request.target->id == r.target)) continue;
    motion.status = {MotionState::Failed, r.reason};
    if (r.times > 0) --r.times;
    break;
  }
  motions_.emplace(id, std::move(motion));
  return id;
}

MotionStatus TestWorld::status(MotionId id) const {
  auto it = motions_.find(id);
  if (it == motions_.end()) return {MotionState::Failed, "unknown motion " + std::to_string(id)};
  return it->second.status;
}

void TestWorld::cancel(MotionId id) {
  auto it = motions_.find(id);
  if (it != motions_.end() && it->second.status.state == MotionState::Running) {
    it->second.status = {MotionState::Failed, "cancelled"};
  }
}

void TestWorld::tick() {
  ++ticks_;
  for (auto& [id, motion] : motions_) {
    if (motion.status.state != MotionState::Running) continue;
    if (--motion.remaining > 0) continue;
    if (auto failure = apply(motion.request)) {
      motion.status = {MotionState::Failed, *failure};
    } else {
      motion.status = {MotionState::Succeeded, {}};
    }
  }
}

std::optional<std::string> TestWorld::apply(const MotionRequest& request) {
  WorldObject* target = nullptr;
  if (request.target) {
    auto it = objects_.find(request.target->id);
    if (it == objects_.end()) return "there is no " + request.target->id;
    target = &it->second;
  }
  auto needs_target = [&]() -> std::optional<std::string> {
    if (target == nullptr) return request.motion + " needs a target";
    return std::nullopt;
  };
  if (request.motion == "push") {
    if (auto bad = needs_target()) return bad;
    if (target->object_class == "button") {
      if (!target->flag("locked")) target->properties["lit"] = Value{true};
      return std::nullopt;
    }
    if (target->object_class == "lock") {
      const bool on = !target->flag("on");
      target->properties["on"] = Value{on};
      for (auto& [id, object] : objects_) {
        if (auto lock = object.relation("lock_of"); lock && lock->id == target->id)
          object.properties["locked"] = Value{on};
      }
      return std::nullopt;
    }
    return std::nullopt;  // pushing anything else does nothing
  }
  if (request.motion == "pick_up") {
    if (auto bad = needs_target()) return bad;
    if (target->object_class != "key") return target->id + " cannot be picked up";
    target->properties["held"] = Value{true};
    return std::nullopt;
  }
  if (request.motion == "unlock") {
    if (auto bad = needs_target()) return bad;
    auto key = request.parameters.find("key");
    const ObjectRef* ref = key == request.parameters.end() ? nullptr : std::get_if<ObjectRef>(&key->second);
    if (ref == nullptr) return "unlock needs a key";
    const WorldObject* k = find(ref->id);
    if (k == nullptr || !k->flag("held")) return "the key " + ref->id + " is not held";
    if (auto door_key = target->relation("key_of"); !door_key || door_key->id != ref->id) {
      return ref->id + " does not fit " + target->id;
    }
    target->properties["locked"] = Value{false};
    return std::nullopt;
  }
  if (request.motion == "open") {
    if (auto bad = needs_target()) return bad;
    if (target->flag("locked")) return target->id + " is locked";
    target->properties["open"] = Value{true};
    return std::nullopt;
  }
  if (request.motion == "move_block") {
    if (auto bad = needs_target()) return bad;
    if (!request.position) return "move_block needs a position";
    for (const auto& [id, object] : objects_) {
      if (id != target->id && object.object_class == "block" &&
          (object.position - *request.position).norm() <= options_.block_tolerance) {
        return "the destination is occupied by " + id;
      }
    }
    target->position = *request.position;
    return std::nullopt;
  }
  return "unknown motion '" + request.motion + "'";
}

std::vector<std::string> TestWorld::motion_log() const {
  std::vector<std::string> log;
  for (const auto& r : requests_) log.push_back(r.motion + (r.target ? " " + r.target->id : std::string()));
  return log;
}

std::string TestWorld::state_text() const {
  std::ostringstream out;
  for (const auto& [id, object] : objects_) {
    out << id << " (" << object.object_class << ") at " << to_string(Value{object.position});
    for (const auto& [name, value] : object.properties) out << " " << name << "=" << to_string(value);
    out << "\n";
  }
  return out.str();
}

}  // namespace selfsim::segmentable_actions::testing
