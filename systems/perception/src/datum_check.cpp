#include "selfsim/perception_system/datum_check.hpp"

#include <cmath>

namespace selfsim::perception_system {

std::optional<std::string> check_datum(const PerceptDatum& datum, const DatumLimits& limits) {
  if (!std::isfinite(datum.t)) return "time not finite";
  if (datum.position) {
    if (!datum.position->allFinite()) return "position not finite";
    if (datum.position->cwiseAbs().maxCoeff() > limits.max_abs_position) return "position out of range";
  }
  if (datum.colour) {
    const Hsv& c = *datum.colour;
    if (!std::isfinite(c.h) || !std::isfinite(c.s) || !std::isfinite(c.v)) return "colour not finite";
    if (c.h < 0.0 || c.h > 360.0 || c.s < 0.0 || c.s > 1.0 || c.v < 0.0 || c.v > 1.0) return "colour out of range";
  }
  if (!std::isfinite(datum.confidence)) return "confidence not finite";
  if (datum.confidence < 0.0 || datum.confidence > 1.0) return "confidence out of range";
  for (const auto& [name, value] : datum.values) {
    if (!std::isfinite(value)) return "value not finite";
    if (std::abs(value) > limits.max_abs_value) return "value out of range";
  }
  return std::nullopt;
}

}  // namespace selfsim::perception_system
