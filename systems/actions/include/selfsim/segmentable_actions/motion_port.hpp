// How an Action Segment asks for a motion and learns how it went. The Motor System
// implements it (every motion it plays passes the collision guard); a guard rejection or
// any other failure comes back as Failed with its reason, which the segment reports as
// Cannot Finish. testing/test_world.hpp implements it for tests.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "selfsim/component/services.hpp"
#include "selfsim/context/value.hpp"

namespace selfsim::segmentable_actions {

struct MotionRequest {
  std::string motion;                                    // the motion's name in the motor system: "push", "pick_up"
  std::optional<ObjectRef> target;                       // the object it acts on
  std::optional<Eigen::Vector3d> position;               // a place it acts at (a destination)
  std::map<std::string, Value, std::less<>> parameters;  // anything else (a key, a style)
  std::string requester;                                 // the Action Segment that asked, for logs

  // "push on red_lock", "move_block on a to [0.3, 0.0, 0.0]", "wave".
  [[nodiscard]] std::string describe() const;
};

using MotionId = std::uint64_t;

enum class MotionState { Running, Succeeded, Failed };
[[nodiscard]] const char* to_string(MotionState state) noexcept;

struct MotionStatus {
  MotionState state = MotionState::Running;
  std::string reason;  // why it failed ("guard rejected: elbow collides with the table")
};

class MotionPort {
 public:
  MotionPort() = default;
  MotionPort(const MotionPort&) = delete;
  MotionPort& operator=(const MotionPort&) = delete;
  virtual ~MotionPort();

  // Starts (or queues) a motion; the id stays valid until the port is destroyed.
  [[nodiscard]] virtual MotionId request(const MotionRequest& request) = 0;
  // Running, Succeeded or Failed(reason). An unknown id is Failed.
  [[nodiscard]] virtual MotionStatus status(MotionId id) const = 0;
  // Stops a motion that is no longer wanted; it then reads as Failed("cancelled").
  virtual void cancel(MotionId id) = 0;
};

}  // namespace selfsim::segmentable_actions

// The run's MotionPort is an unnamed declared service (Setup::provide / Setup::require).
namespace selfsim {
template <>
struct ServiceProvidedBy<segmentable_actions::MotionPort> {
  static constexpr const char* text = "motor.pose_graph provides it";
};
}  // namespace selfsim
