// Bad input: whether a datum may enter the percept tree. NaN/Inf anywhere, or a value
// outside its range, refuses the datum with a short reason ("position not finite",
// "confidence out of range"); the caller drops it and counts it, it is never passed on.
#pragma once

#include <optional>
#include <string>

#include "selfsim/perception_system/percept_datum.hpp"

namespace selfsim::perception_system {

struct DatumLimits {
  double max_abs_position = 100.0;  // metres from the origin, per axis
  double max_abs_value = 1e9;       // for the free named values
};

// The reason the datum is refused, or nullopt when it is acceptable.
[[nodiscard]] std::optional<std::string> check_datum(const PerceptDatum& datum, const DatumLimits& limits = {});

}  // namespace selfsim::perception_system
