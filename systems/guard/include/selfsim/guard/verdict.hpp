// The collision guard's answer for one target or one motion: ok, or the reason it was
// refused, naming the joint and its bound, or the two bodies in contact.
//
//   ok                          nothing is wrong
//   nan JOINT                   the target (or dt) is not a finite number
//   limit JOINT                 a position outside [lower, upper] (value, bound)
//   velocity JOINT              |target - previous| / dt above the joint's velocity limit
//   self_collision LINK LINK    two links closer than the margin (distance < 0: depth)
//   world_collision LINK OBJECT a link closer to a world object than the object's margin
//   query_failed                Bullet's distance query (GJK, then EPA) gave no answer for a
//                               pair: "distance query failed between A and B"; the guard
//                               cannot tell that they are apart, so it refuses
//   motion_unconverged          the motion check took more than GuardOptions::max_motion_samples
//                               samples: "motion check did not converge between A and B ..."
//
// str() gives the one-line form above (what `selfsim guard check` prints; the sentences
// for query_failed and motion_unconverged); to_json() the
// form carried by a `guard_rejected` event.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace selfsim::guard {

enum class VerdictKind { Ok, Nan, Limit, Velocity, SelfCollision, WorldCollision, QueryFailed, MotionUnconverged };

// "ok", "nan", "limit", "velocity", "self_collision", "world_collision", "query_failed",
// "motion_unconverged".
[[nodiscard]] const char* to_string(VerdictKind kind);

struct Verdict {
  VerdictKind kind = VerdictKind::Ok;
  // nan / limit / velocity: the joint (or "dt" for a bad tick length).
  std::string joint;
  // limit: the position; velocity: the peak speed the actuator's time law would reach
  // (GuardOptions::velocity_peak_factor times |target - previous| / dt);
  // motion_unconverged: the samples taken.
  double value = 0.0;
  double bound = 0.0;  // limit: the bound it crossed; velocity: the joint's limit
  // self_collision: the two links; world_collision: the link and the object;
  // query_failed, motion_unconverged: the pair (two links, or a link and an object).
  std::string body_a;
  std::string body_b;
  bool with_object = false;  // query_failed, motion_unconverged: body_b is a world object
  double distance = 0.0;     // signed distance between them (negative: penetration depth)
  double margin = 0.0;       // the margin it fell below
  // Where along the checked motion (0 = previous target, 1 = the new target).
  double fraction = 1.0;

  [[nodiscard]] bool ok() const { return kind == VerdictKind::Ok; }
  explicit operator bool() const { return ok(); }
  // "ok", "limit right_elbow", "self_collision right_hand torso", ...
  [[nodiscard]] std::string str() const;
  // {"reason": "limit", "joint": ..., "value": ..., "bound": ...}, etc.
  [[nodiscard]] nlohmann::json to_json() const;

  [[nodiscard]] static Verdict make_ok() { return {}; }
  [[nodiscard]] static Verdict make_nan(std::string joint);
  [[nodiscard]] static Verdict make_limit(std::string joint, double value, double bound);
  [[nodiscard]] static Verdict make_velocity(std::string joint, double speed, double limit);
  [[nodiscard]] static Verdict make_collision(VerdictKind kind, std::string a, std::string b, double distance,
                                              double margin, double fraction);
  [[nodiscard]] static Verdict make_query_failed(std::string a, std::string b, bool with_object, double fraction);
  [[nodiscard]] static Verdict make_motion_unconverged(std::string a, std::string b, bool with_object, double samples,
                                                       double fraction);
};

// The event type the guard's users publish on a rejection.
inline constexpr const char* kGuardRejectedEvent = "guard_rejected";

// The payload of a `guard_rejected` event: the verdict's JSON plus the tick's sequence
// number of the refused command.
[[nodiscard]] nlohmann::json guard_rejected_payload(const Verdict& verdict, unsigned long long sequence);

}  // namespace selfsim::guard
