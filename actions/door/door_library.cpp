// actions.door: the thesis's Door Open hierarchy (figures 4.3, 4.4).
//   door_open(target) <- open_door (motion open at target; precondition door_unlocked)
//   door_unlocked(target) <- unlock_door (motion unlock at door with the key; precondition
//       holding_key). door_unlocked maps door -> its key for its children: in their
//       sub-context target := key_of(target) and door := the door, so an invoker of
//       door_open need not know about keys.
//   holding_key(target) <- pick_up_key (motion pick_up at target, a key)
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/segmentable_actions/library_component.hpp"

namespace {

namespace sa = selfsim::segmentable_actions;
using sa::Binding;

sa::PredicateCondition::Predicate flag_of_target(const char* flag, bool wanted) {
  return [flag, wanted](const selfsim::Context& c, const sa::WorldView& w) {
    auto ref = c.try_get<selfsim::ObjectRef>("target");
    const sa::WorldObject* o = ref ? w.find(ref->id) : nullptr;
    return o != nullptr && o->flag(flag) == wanted;
  };
}

sa::ActionLibrary door_library(double radius) {
  auto door_open = std::make_shared<sa::PredicateCondition>(sa::Condition::Spec{"door_open", {"target"}, {}, {}},
                                                            flag_of_target("open", true));
  auto door_unlocked = std::make_shared<sa::PredicateCondition>(
      sa::Condition::Spec{"door_unlocked",
                          {"target"},
                          {},
                          {Binding::copy("door", "target"), Binding::related("target", "target", "key_of")}},
      flag_of_target("locked", false));
  auto holding_key = std::make_shared<sa::PredicateCondition>(sa::Condition::Spec{"holding_key", {"target"}, {}, {}},
                                                              flag_of_target("held", true));
  auto open_door = std::make_shared<sa::MotionSegment>(
      sa::ActionSegment::Spec{
          "open_door", "door_open", {"door_unlocked"}, {}, std::make_shared<sa::NearestToHand>("door", radius)},
      sa::MotionSpec{.motion = "open", .target_key = "target", .target_class = "door"});
  auto unlock_door = std::make_shared<sa::MotionSegment>(
      sa::ActionSegment::Spec{
          "unlock_door", "door_unlocked", {"holding_key"}, {}, std::make_shared<sa::NearestToHand>("door", radius)},
      sa::MotionSpec{
          .motion = "unlock", .target_key = "door", .target_class = "door", .parameter_keys = {{"key", "target"}}});
  auto pick_up_key = std::make_shared<sa::MotionSegment>(
      sa::ActionSegment::Spec{"pick_up_key", "holding_key", {}, {}, std::make_shared<sa::NearestToHand>("key", radius)},
      sa::MotionSpec{.motion = "pick_up", .target_key = "target", .target_class = "key"});
  return sa::ActionLibrary{"door", {door_open, door_unlocked, holding_key}, {open_door, unlock_door, pick_up_key}};
}

class DoorLibrary final : public sa::ActionLibraryComponent {
 public:
  static std::vector<selfsim::ParamSpec> params() {
    auto list = sa::ActionLibraryComponent::common_params();
    list.push_back(
        selfsim::ParamSpec::Double("hand_radius", 0.3, "Context generators: how near the hand (m)").range(0.0, 3.0));
    return list;
  }

  explicit DoorLibrary(const selfsim::ComponentArgs& args)
      : ActionLibraryComponent(args, door_library(args.params.get_double("hand_radius"))) {}
};

}  // namespace

SELFSIM_PLUGIN(actions_door, "1.0.0") {
  registrar.add<DoorLibrary>("actions.door", "The Door Open hierarchy: door_open, door_unlocked, holding_key");
}
