#include "selfsim/guard/verdict.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace selfsim::guard {

const char* to_string(VerdictKind kind) {
  switch (kind) {
    case VerdictKind::Ok:
      return "ok";
    case VerdictKind::Nan:
      return "nan";
    case VerdictKind::Limit:
      return "limit";
    case VerdictKind::Velocity:
      return "velocity";
    case VerdictKind::SelfCollision:
      return "self_collision";
    case VerdictKind::WorldCollision:
      return "world_collision";
    case VerdictKind::QueryFailed:
      return "query_failed";
    case VerdictKind::MotionUnconverged:
      return "motion_unconverged";
  }
  return "unknown";
}

namespace {
std::string percent(double fraction) {
  const double p = std::round(std::clamp(fraction, 0.0, 1.0) * 1000.0) / 10.0;
  std::ostringstream out;
  out << p << "%";
  return out.str();
}
}  // namespace

std::string Verdict::str() const {
  switch (kind) {
    case VerdictKind::Ok:
      return "ok";
    case VerdictKind::Nan:
    case VerdictKind::Limit:
    case VerdictKind::Velocity:
      return std::string(to_string(kind)) + " " + joint;
    case VerdictKind::SelfCollision:
    case VerdictKind::WorldCollision:
      return std::string(to_string(kind)) + " " + body_a + " " + body_b;
    case VerdictKind::QueryFailed:
      return "distance query failed between " + body_a + " and " + body_b + " (at " + percent(fraction) +
             " of the motion)";
    case VerdictKind::MotionUnconverged:
      return "motion check did not converge between " + body_a + " and " + body_b + " (" +
             std::to_string(static_cast<long long>(value)) + " samples, up to " + percent(fraction) + " of the motion)";
  }
  return "unknown";
}

nlohmann::json Verdict::to_json() const {
  nlohmann::json j;
  j["reason"] = to_string(kind);
  switch (kind) {
    case VerdictKind::Ok:
      break;
    case VerdictKind::Nan:
      j["joint"] = joint;
      break;
    case VerdictKind::Limit:
    case VerdictKind::Velocity:
      j["joint"] = joint;
      j["value"] = value;
      j["bound"] = bound;
      break;
    case VerdictKind::SelfCollision:
      j["link_a"] = body_a;
      j["link_b"] = body_b;
      j["distance"] = distance;
      j["margin"] = margin;
      j["fraction"] = fraction;
      break;
    case VerdictKind::WorldCollision:
      j["link"] = body_a;
      j["object"] = body_b;
      j["distance"] = distance;
      j["margin"] = margin;
      j["fraction"] = fraction;
      break;
    case VerdictKind::QueryFailed:
    case VerdictKind::MotionUnconverged:
      if (with_object) {
        j["link"] = body_a;
        j["object"] = body_b;
      } else {
        j["link_a"] = body_a;
        j["link_b"] = body_b;
      }
      if (kind == VerdictKind::MotionUnconverged) j["samples"] = value;
      j["fraction"] = fraction;
      break;
  }
  j["text"] = str();
  return j;
}

Verdict Verdict::make_nan(std::string joint) {
  Verdict v;
  v.kind = VerdictKind::Nan;
  v.joint = std::move(joint);
  return v;
}

Verdict Verdict::make_limit(std::string joint, double value, double bound) {
  Verdict v;
  v.kind = VerdictKind::Limit;
  v.joint = std::move(joint);
  v.value = value;
  v.bound = bound;
  return v;
}

Verdict Verdict::make_velocity(std::string joint, double speed, double limit) {
  Verdict v;
  v.kind = VerdictKind::Velocity;
  v.joint = std::move(joint);
  v.value = speed;
  v.bound = limit;
  return v;
}

Verdict Verdict::make_collision(VerdictKind kind, std::string a, std::string b, double distance, double margin,
                                double fraction) {
  Verdict v;
  v.kind = kind;
  v.body_a = std::move(a);
  v.body_b = std::move(b);
  v.distance = distance;
  v.margin = margin;
  v.fraction = fraction;
  return v;
}

Verdict Verdict::make_query_failed(std::string a, std::string b, bool with_object, double fraction) {
  Verdict v;
  v.kind = VerdictKind::QueryFailed;
  v.body_a = std::move(a);
  v.body_b = std::move(b);
  v.with_object = with_object;
  v.fraction = fraction;
  return v;
}

Verdict Verdict::make_motion_unconverged(std::string a, std::string b, bool with_object, double samples,
                                         double fraction) {
  Verdict v;
  v.kind = VerdictKind::MotionUnconverged;
  v.body_a = std::move(a);
  v.body_b = std::move(b);
  v.with_object = with_object;
  v.value = samples;
  v.fraction = fraction;
  return v;
}

nlohmann::json guard_rejected_payload(const Verdict& verdict, unsigned long long sequence) {
  nlohmann::json j = verdict.to_json();
  j["sequence"] = sequence;
  return j;
}

}  // namespace selfsim::guard
