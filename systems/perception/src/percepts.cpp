#include "selfsim/perception_system/percepts.hpp"

#include <algorithm>
#include <cmath>

namespace selfsim::perception_system {

double ModalityPercept::evaluate(const PerceptDatum& datum, PerceptCollection& /*out*/) const {
  return datum.modality == modality_ ? 1.0 : 0.0;
}

double ObjectClassPercept::evaluate(const PerceptDatum& datum, PerceptCollection& out) const {
  if (datum.object_class != class_) return 0.0;
  out.object_class = class_;
  return datum.confidence;
}

namespace {

// How far x lies outside [lo, hi] (0 inside).
double outside(double x, double lo, double hi) { return x < lo ? lo - x : (x > hi ? x - hi : 0.0); }

// How far a hue lies outside a range that may wrap through 0, in degrees (0 inside).
double hue_outside(double h, double lo, double hi) {
  auto gap = [](double a, double b) {  // shortest angular distance
    const double d = std::fmod(std::abs(a - b), 360.0);
    return std::min(d, 360.0 - d);
  };
  const bool inside = lo <= hi ? (h >= lo && h <= hi) : (h >= lo || h <= hi);
  return inside ? 0.0 : std::min(gap(h, lo), gap(h, hi));
}

double falloff(double distance, double softness) {
  if (distance <= 0.0) return 1.0;
  if (softness <= 0.0) return 0.0;
  return std::max(0.0, 1.0 - distance / softness);
}

}  // namespace

double ColourPercept::match(const Hsv& c) const noexcept {
  const double soft_sv = range_.softness / 360.0;
  return falloff(hue_outside(c.h, range_.h.first, range_.h.second), range_.softness) *
         falloff(outside(c.s, range_.s.first, range_.s.second), soft_sv) *
         falloff(outside(c.v, range_.v.first, range_.v.second), soft_sv);
}

double ColourPercept::evaluate(const PerceptDatum& datum, PerceptCollection& out) const {
  if (!datum.colour) return 0.0;
  const double m = match(*datum.colour);
  out.colour = datum.colour;
  if (m > 0.0 && m > out.colour_match) {
    out.colour_match = m;
    out.colour_name = name();
  }
  return m;
}

double LitPercept::evaluate(const PerceptDatum& datum, PerceptCollection& out) const {
  if (!datum.lit) return 0.0;
  out.lit = datum.lit;
  return *datum.lit == lit_ ? 1.0 : 0.0;
}

double PositionPercept::evaluate(const PerceptDatum& datum, PerceptCollection& out) const {
  if (!datum.position) return 0.0;
  if (region_ && !region_->contains(*datum.position)) return 0.0;
  out.position = datum.position;
  return 1.0;
}

double HandPercept::evaluate(const PerceptDatum& datum, PerceptCollection& out) const {
  if (datum.object_class != "hand") return 0.0;
  out.object_class = "hand";
  out.agent = agent_;
  if (datum.position) out.position = datum.position;
  return datum.confidence;
}

}  // namespace selfsim::perception_system
