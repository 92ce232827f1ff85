// The component an action library plugin registers (actions.buttons, actions.door...):
// on configure it adds its library to the run's ActionSystemService (so it is at once in
// the repertoire and the motion registry, also when hot-added). It requires the run's
// WorldView and MotionPort (declared services, so a config without their providers is
// refused up front); the first library component to start binds them, and each tick the
// executive runs, once per tick whichever library component runs first, which emits the
// tick's activation_finished events (once per report, however many library components
// there are). Optionally it activates a goal when the run starts
// (parameters `goal` and `goal_parameters`). Its destructor removes its library.
//
// Defined in the core so every plugin shares one vtable; a plugin derives from it and
// hands over the library it built.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "selfsim/component/component.hpp"
#include "selfsim/params/param_spec.hpp"
#include "selfsim/segmentable_actions/service.hpp"

namespace selfsim::segmentable_actions {

class ActionLibraryComponent : public Component {
 public:
  ActionLibraryComponent(const ComponentArgs& args, ActionLibrary library);
  ~ActionLibraryComponent() override;

  void configure(Setup& setup) override;
  void start() override;
  void tick(TickContext& tick) override;

  // The parameters every library component takes: goal (a condition to activate at
  // start, "" for none) and goal_parameters (its context values, e.g. {target: "@blue"}).
  [[nodiscard]] static std::vector<ParamSpec> common_params();

  [[nodiscard]] const std::string& library_name() const noexcept { return library_name_; }
  [[nodiscard]] const std::shared_ptr<ActionSystemService>& system() const noexcept { return system_; }

 private:
  std::string component_;
  std::string library_name_;
  std::optional<ActionLibrary> pending_;  // until configure() adds it
  std::string goal_;
  nlohmann::json goal_parameters_;
  Required<WorldView> world_;
  Required<MotionPort> motions_;
  std::shared_ptr<ActionSystemService> system_;
  bool added_ = false;
  std::optional<ActivationId> goal_activation_;
};

}  // namespace selfsim::segmentable_actions
