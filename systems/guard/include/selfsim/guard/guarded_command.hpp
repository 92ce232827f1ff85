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

// The upsampling drivers' time-law peak factor. A driver that plays a command over its dt
// along the checked segment may shape the speed along it (motor_system::SegmentUpsampler's
// cubic Hermite time law: rest to rest it peaks at 1.5 times the segment's mean speed, and
// never higher); this is that peak over the mean. The guard bounds each command's mean
// speed by the joint's velocity limit divided by the peak factor it is configured for
// (GuardOptions::velocity_peak_factor; 1 for a driver that moves at constant speed within a
// tick, as actuator.virtual_robot does), and every command says which factor it was checked
// for (peak_factor()): a driver whose time law peaks higher refuses it (actuator.udp_motor
// refuses commands checked for less than this).
inline constexpr double kTimeLawPeakFactor = 1.5;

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
  // The time-law peak factor its velocity was checked for: a driver may play it with a speed
  // peaking at this many times the mean and keep the velocity limits.
  [[nodiscard]] double peak_factor() const { return peak_factor_; }

  GuardedCommand(const GuardedCommand&) = default;
  GuardedCommand(GuardedCommand&&) noexcept = default;
  GuardedCommand& operator=(const GuardedCommand&) = default;
  GuardedCommand& operator=(GuardedCommand&&) noexcept = default;

 private:
  friend class CollisionGuard;
  GuardedCommand(Eigen::VectorXd positions, Eigen::VectorXd previous, double dt, std::uint64_t sequence, bool hold,
                 double peak_factor)
      : positions_(std::move(positions)),
        previous_(std::move(previous)),
        dt_(dt),
        sequence_(sequence),
        hold_(hold),
        peak_factor_(peak_factor) {}

  Eigen::VectorXd positions_;
  Eigen::VectorXd previous_;
  double dt_ = 0.0;
  std::uint64_t sequence_ = 0;
  bool hold_ = false;
  double peak_factor_ = 1.0;
};

}  // namespace selfsim::guard
