#include "selfsim/segmentable_actions/library_component.hpp"

#include "selfsim/segmentable_actions/error.hpp"
#include "selfsim/segmentable_actions/json_value.hpp"

namespace selfsim::segmentable_actions {

ActionLibraryComponent::ActionLibraryComponent(const ComponentArgs& args, ActionLibrary library)
    : component_(args.name), library_name_(library.name), pending_(std::move(library)) {
  if (args.params.contains("goal")) goal_ = args.params.get_string("goal");
  if (args.params.contains("goal_parameters")) goal_parameters_ = args.params.get_json("goal_parameters");
  if (!goal_parameters_.is_null() && !goal_parameters_.is_object()) {
    throw SegmentableActionsError("component '" + component_ + "': goal_parameters must be a mapping");
  }
}

ActionLibraryComponent::~ActionLibraryComponent() {
  if (system_ && added_) {
    if (goal_activation_) {
      if (Executive* executive = system_->executive()) executive->cancel(*goal_activation_);
    }
    system_->repertoire().remove(library_name_);
  }
}

std::vector<ParamSpec> ActionLibraryComponent::common_params() {
  return {ParamSpec::String("goal", "", "A condition to activate when the run starts (empty: none)"),
          ParamSpec::Json("goal_parameters", nlohmann::json::object(),
                          "The goal's parameters, e.g. {target: \"@blue\"} (\"@id\" names a world object)")};
}

void ActionLibraryComponent::configure(Setup& setup) {
  system_ = setup.services().get<ActionSystemService>();
  world_ = setup.require<WorldView>();
  motions_ = setup.require<MotionPort>();
  if (!added_ && pending_) {
    try {
      system_->repertoire().add(std::move(*pending_));
    } catch (const Error& e) {
      throw SegmentableActionsError("component '" + component_ + "': " + e.what());
    }
    pending_.reset();
    added_ = true;
  }
}

// The run checked that both services have providers, so they are there now; the first
// library component to start binds them (a hot-added one finds the executive bound).
void ActionLibraryComponent::start() {
  if (!system_->executive()) system_->bind(world_.get(), motions_.get());
}

void ActionLibraryComponent::tick(TickContext& tick) {
  if (!goal_.empty() && !goal_activation_ && system_->executive() != nullptr) {
    std::vector<std::pair<std::string, Value>> parameters;
    if (goal_parameters_.is_object()) {
      for (const auto& [key, value] : goal_parameters_.items()) {
        parameters.emplace_back(key, value_from_json(value, "component '" + component_ + "': goal_parameters." + key));
      }
    }
    goal_activation_ = system_->executive()->activate(goal_, system_->robot_context(), std::move(parameters));
    tick.emit("activation_started",
              {{"id", *goal_activation_}, {"label", system_->executive()->report(*goal_activation_).label}});
  }
  // Every library component gets the tick's reports; the one that ticked announces them.
  bool ticked = false;
  const std::vector<ActivationReport> finished = system_->tick(tick.index(), &ticked);
  if (!ticked) return;
  for (const ActivationReport& report : finished) {
    tick.emit("activation_finished", {{"id", report.id},
                                      {"label", report.label},
                                      {"state", to_string(report.state)},
                                      {"failure", to_string(report.failure)},
                                      {"message", report.message},
                                      {"motions", report.motions_requested}});
  }
}

}  // namespace selfsim::segmentable_actions
