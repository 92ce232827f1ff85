// GuardedCommand: the only joint command actuator drivers accept.
//
// Its constructor is private and only CollisionGuard is its friend, so no other code can
// fabricate one: every GuardedCommand in the process was produced by
// CollisionGuard::submit() (or hold()), which checked it for NaN, joint position and
// velocity limits, self-collision, collision with the world's objects, and the motion from
// the previous approved command to this one. An actuator driver's interface takes
// `const GuardedCommand&`; the compiler refuses a driver call with anything else.
//
// A GuardedCommand may be copied (a driver may keep the last one to upsample toward it);
// copying an approved command does not make a new one. It cannot be default-constructed
// or built from a vector.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace selfsim::guard {

class CollisionGuard;

class GuardedCommand {
 public:
  // The approved joint targets (one per degree of freedom of the guard's robot model).
  [[nodiscard]] const Eigen::VectorXd& positions() const { return positions_; }
  // The approved command this one moves from: the guard checked the whole straight-line
  // joint-space motion from previous() to positions().
  [[nodiscard]] const Eigen::VectorXd& previous() const { return previous_; }
  // The tick length the velocity limits were checked over (0 for a hold).
  [[nodiscard]] double dt() const { return dt_; }
  // The guard's count of submitted commands when this one was made.
  [[nodiscard]] std::uint64_t sequence() const { return sequence_; }
  // True when this command holds the last safe pose because the submitted one was refused.
  [[nodiscard]] bool is_hold() const { return hold_; }

  GuardedCommand(const GuardedCommand&) = default;
  GuardedCommand(GuardedCommand&&) noexcept = default;
  GuardedCommand& operator=(const GuardedCommand&) = default;
  GuardedCommand& operator=(GuardedCommand&&) noexcept = default;

 private:
  friend class CollisionGuard;
  GuardedCommand(Eigen::VectorXd positions, Eigen::VectorXd previous, double dt, std::uint64_t sequence, bool hold)
      : positions_(std::move(positions)), previous_(std::move(previous)), dt_(dt), sequence_(sequence), hold_(hold) {}

  Eigen::VectorXd positions_;
  Eigen::VectorXd previous_;
  double dt_ = 0.0;
  std::uint64_t sequence_ = 0;
  bool hold_ = false;
};

}  // namespace selfsim::guard
