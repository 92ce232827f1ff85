// A tiny buttons domain built from the core classes only, for the core tests (the real
// one is the actions.buttons plugin): button_on <- push_button (precondition
// button_unlocked) and button_unlocked <- unlock_button (a push on the button's lock, in
// a sub-context that maps target to its lock).
#pragma once

#include <memory>

#include "selfsim/segmentable_actions/repertoire.hpp"

namespace selfsim::segmentable_actions::mini {

inline bool object_flag(const Context& context, const WorldView& world, const char* key, const char* flag) {
  auto ref = context.try_get<ObjectRef>(key);
  const WorldObject* object = ref ? world.find(ref->id) : nullptr;
  return object != nullptr && object->flag(flag);
}

inline std::shared_ptr<const Condition> button_on() {
  return std::make_shared<PredicateCondition>(
      Condition::Spec{"button_on", {"target"}, {}, {}},
      [](const Context& c, const WorldView& w) { return object_flag(c, w, "target", "lit"); });
}

inline std::shared_ptr<const Condition> button_unlocked() {
  return std::make_shared<PredicateCondition>(
      Condition::Spec{"button_unlocked",
                      {"target"},
                      {},
                      {Binding::copy("button", "target"), Binding::related("target", "target", "lock_of")}},
      [](const Context& c, const WorldView& w) {
        auto ref = c.try_get<ObjectRef>("target");
        const WorldObject* object = ref ? w.find(ref->id) : nullptr;
        return object != nullptr && !object->flag("locked");
      });
}

inline std::shared_ptr<const ActionSegment> push_button(std::vector<Precondition> preconditions = {"button_unlocked"}) {
  return std::make_shared<MotionSegment>(
      ActionSegment::Spec{
          "push_button", "button_on", std::move(preconditions), {}, std::make_shared<NearestToHand>("button", 0.15)},
      MotionSpec{.motion = "push", .target_key = "target", .target_class = "button"});
}

inline std::shared_ptr<const ActionSegment> unlock_button(std::vector<Precondition> preconditions = {}) {
  return std::make_shared<MotionSegment>(ActionSegment::Spec{"unlock_button",
                                                             "button_unlocked",
                                                             std::move(preconditions),
                                                             {},
                                                             std::make_shared<NearestToHand>("lock", 0.15)},
                                         MotionSpec{.motion = "push", .target_key = "target", .target_class = "lock"});
}

inline ActionLibrary library() {
  return ActionLibrary{"mini_buttons", {button_on(), button_unlocked()}, {push_button(), unlock_button()}};
}

}  // namespace selfsim::segmentable_actions::mini
