// Segmentable actions inside the c5m Action System (thesis 4.5): a Condition placed in
// any Action Group as an Action Tuple. Its Trigger is "the condition is not met", its
// action activates the condition (in the group's context, with these parameters) and its
// Do Until is "met, or the activation has finished". The group's tick must carry a
// context (ActionTick::context).
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "selfsim/action_system/action_tuple.hpp"
#include "selfsim/segmentable_actions/executive.hpp"

namespace selfsim::segmentable_actions {

[[nodiscard]] std::unique_ptr<action_system::ActionTuple> make_condition_tuple(
    Executive& executive, std::string condition, std::vector<std::pair<std::string, Value>> parameters = {});

}  // namespace selfsim::segmentable_actions
