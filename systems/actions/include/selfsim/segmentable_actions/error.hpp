// The error the Segmentable Actions throw on misuse: a library whose names clash, an
// activation of an unknown condition, a bad parameter binding.
#pragma once

#include "selfsim/util/error.hpp"

namespace selfsim::segmentable_actions {

class SegmentableActionsError : public Error {
 public:
  using Error::Error;
};

}  // namespace selfsim::segmentable_actions
