// actions.buttons: the button domain of the thesis's demonstration (chapter 6).
//   button_on(target)        the button is lit
//   button_unlocked(target)  the button has no lock, or its lock is off; its segments run
//                            in a sub-context where target is the button's lock
//                            (button := the button)
//   push_button              push at target (a button); precondition button_unlocked;
//                            goal button_on; context: the button nearest the hand
//   unlock_button            push at target (in its sub-context: the lock); goal
//                            button_unlocked; context: the lock nearest the hand,
//                            answered as the button it locks (target := that lock's
//                            locks), which is what the goal's context takes
#include "selfsim/plugin/plugin.hpp"
#include "selfsim/segmentable_actions/library_component.hpp"

namespace {

namespace sa = selfsim::segmentable_actions;

const sa::WorldObject* object_at(const selfsim::Context& context, const sa::WorldView& world, const char* key) {
  auto ref = context.try_get<selfsim::ObjectRef>(key);
  return ref ? world.find(ref->id) : nullptr;
}

sa::ActionLibrary buttons_library(double radius) {
  using selfsim::segmentable_actions::Binding;
  auto button_on = std::make_shared<sa::PredicateCondition>(sa::Condition::Spec{"button_on", {"target"}, {}, {}},
                                                            [](const selfsim::Context& c, const sa::WorldView& w) {
                                                              const sa::WorldObject* b = object_at(c, w, "target");
                                                              return b != nullptr && b->flag("lit");
                                                            });
  auto button_unlocked = std::make_shared<sa::PredicateCondition>(
      sa::Condition::Spec{"button_unlocked",
                          {"target"},
                          {},
                          {Binding::copy("button", "target"), Binding::related("target", "target", "lock_of")}},
      [](const selfsim::Context& c, const sa::WorldView& w) {
        const sa::WorldObject* b = object_at(c, w, "target");
        return b != nullptr && !b->flag("locked");
      });
  auto push_button = std::make_shared<sa::MotionSegment>(
      sa::ActionSegment::Spec{
          "push_button", "button_on", {"button_unlocked"}, {}, std::make_shared<sa::NearestToHand>("button", radius)},
      sa::MotionSpec{.motion = "push", .target_key = "target", .target_class = "button"});
  auto unlock_button = std::make_shared<sa::MotionSegment>(
      sa::ActionSegment::Spec{
          "unlock_button",
          "button_unlocked",
          {},
          {},
          std::make_shared<sa::Related>(std::make_shared<sa::NearestToHand>("lock", radius), "locks")},
      sa::MotionSpec{.motion = "push", .target_key = "target", .target_class = "lock"});
  return sa::ActionLibrary{"buttons", {button_on, button_unlocked}, {push_button, unlock_button}};
}

class ButtonsLibrary final : public sa::ActionLibraryComponent {
 public:
  static std::vector<selfsim::ParamSpec> params() {
    auto list = sa::ActionLibraryComponent::common_params();
    list.push_back(selfsim::ParamSpec::Double("hand_radius", 0.15,
                                              "Context generators: how near the hand (m) a button or lock must be")
                       .range(0.0, 2.0));
    return list;
  }

  explicit ButtonsLibrary(const selfsim::ComponentArgs& args)
      : ActionLibraryComponent(args, buttons_library(args.params.get_double("hand_radius"))) {}
};

}  // namespace

SELFSIM_PLUGIN(actions_buttons, "1.0.0") {
  registrar.add<ButtonsLibrary>("actions.buttons",
                                "Button actions: button_on, button_unlocked, push_button, unlock_button");
}
