// SegmentUpsampler: turns the guard's commands (one per tick) into a denser stream of
// joint positions for a motor controller, without ever leaving what the guard checked.
//
// The guard checks, for each command, the whole straight joint-space segment from
// previous() to positions(). Every point this class produces is
//     q = (1 - s) * previous + s * positions,   s in [0, 1],
// of one approved command, with s non-decreasing in time: the path is the guard's polyline,
// only the speed along it is shaped. Each segment is sampled `upsample` times at equal
// steps of its duration, the last sample exactly at its endpoint, so two consecutive
// samples always lie on one segment (a controller that interpolates linearly between set
// points stays on it too) and every vertex of the polyline is sent exactly.
//
// Time law. s(tau), tau in [0, 1] over the segment's duration (the command's dt, or the
// tick length for a hold), is a cubic Hermite curve from 0 to 1 whose end slopes come
// from the joint-space speed at the two junctions: at a junction of segments a and b,
//     w = min(|da| / Ta, |db| / Tb) * max(0, cos angle(da, db)),
// so a straight run keeps its speed across the junction, a reversal (or a hold, or a
// zero-length segment) stops there, and a bend slows down by its cosine. The slopes
// w / v (v the segment's own mean speed) are at most 1, inside the Fritsch-Carlson region
// (clamped to it in any case), so s is monotone and never leaves [0, 1]. Peak speed along
// a segment is at most 1.5 times its mean speed (the rest-to-rest case); the mean speed is
// what the guard's velocity check bounded.
//
// Latency. The end slope of a segment needs the next command, so a segment starts playing
// one segment duration (plus `slack` of it) after it arrived: one tick of latency. If the
// next command is still missing when a segment starts, that segment ends at rest (slope 0)
// and the motion holds at its endpoint until the next one comes; a command that arrives
// after its predecessor started that way is counted as late and re-establishes the lead.
//
// Continuity. A command is accepted only if its previous() is where the queued motion
// ends (the start pose, or the last accepted command's positions): a jump between the two
// would be a motion no guard checked. Such a command is refused (Discontinuous), and so
// are the ones that follow it until one starts where the driver is.
//
// Times are seconds on one monotone clock chosen by the caller; next() expects them
// non-decreasing. Not thread-safe: the driver guards it with a mutex.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <limits>
#include <optional>

#include "selfsim/guard/guarded_command.hpp"

namespace selfsim::motor_system {

struct UpsamplerOptions {
  int upsample = 4;                    // samples per segment (>= 1)
  double slack = 0.25;                 // lead beyond one segment, as a fraction of its duration
  std::size_t max_queued = 256;        // commands waiting to be played; more are refused (Overflow)
  double continuity_tolerance = 1e-9;  // rad or m: |previous() - end of the queued motion|
};

enum class PushResult {
  Queued,         // will be played
  Repeated,       // the last accepted command again (same sequence and segment): ignored
  Discontinuous,  // previous() is not where the queued motion ends: refused
  WrongSize,      // another number of joints: refused
  Overflow,       // max_queued commands already wait: refused
};

// "queued", "repeated", "discontinuous", "wrong_size", "overflow".
[[nodiscard]] const char* to_string(PushResult result);

// One point to send.
struct UpsampledPoint {
  Eigen::VectorXd positions;
  double time = 0.0;                 // when it is due
  double s = 1.0;                    // where along its segment, in [0, 1]
  std::uint64_t guard_sequence = 0;  // the command whose segment it lies on (0: the start pose)
  bool hold = false;                 // that command is a hold
  bool segment_end = false;          // the segment's endpoint (s == 1)
};

struct UpsamplerCounters {
  std::uint64_t queued = 0;           // commands accepted
  std::uint64_t played = 0;           // segments started
  std::uint64_t samples = 0;          // points produced
  std::uint64_t skipped_samples = 0;  // due points passed over because next() was called late
  std::uint64_t late = 0;             // commands that came after their predecessor started without them
  std::uint64_t repeated = 0;
  std::uint64_t discontinuous = 0;
  std::uint64_t wrong_size = 0;
  std::uint64_t overflow = 0;
};

class SegmentUpsampler {
 public:
  // `rest` is where the robot is now (the measured pose the guard's stream starts from).
  // Throws selfsim::Error if options.upsample < 1 or slack is negative.
  explicit SegmentUpsampler(Eigen::VectorXd rest, UpsamplerOptions options = {});

  // Queues a command that arrived at `now`; `tick_dt` is the duration of a hold (whose
  // dt() is 0). Throws selfsim::Error if the segment's duration is not positive.
  [[nodiscard]] PushResult push(const guard::GuardedCommand& command, double now, double tick_dt);

  // The next point if one is due at `now`, else nothing. Call repeatedly until it returns
  // nothing. Late calls skip due points within a segment, never a segment's endpoint.
  [[nodiscard]] std::optional<UpsampledPoint> next(double now);

  // When the next point will be due (infinity when idle). A segment waiting for its lead
  // is due when its lead ends.
  [[nodiscard]] double next_due() const;

  // Stops advancing: drops the queued commands and stays at the last point produced. Only
  // a command that starts there is accepted afterwards.
  void hold();

  // Nothing playing and nothing queued.
  [[nodiscard]] bool idle() const;
  // The last point produced (the rest pose before any).
  [[nodiscard]] const Eigen::VectorXd& last_point() const { return last_point_; }
  // Where the next command must start: the end of the queued motion.
  [[nodiscard]] const Eigen::VectorXd& end_of_queue() const;
  [[nodiscard]] std::size_t queued() const { return queue_.size(); }
  [[nodiscard]] const UpsamplerCounters& counters() const { return counters_; }
  [[nodiscard]] const UpsamplerOptions& options() const { return options_; }

  // The time law on one segment: s(tau) for end slopes m0, m1 (ds/dtau), clamped into the
  // Fritsch-Carlson region; exposed for tests.
  [[nodiscard]] static double time_law(double tau, double m0, double m1);
  // The junction speed w of two segments (deltas and durations), as above.
  [[nodiscard]] static double junction_speed(const Eigen::VectorXd& delta_a, double duration_a,
                                             const Eigen::VectorXd& delta_b, double duration_b);

 private:
  struct Segment {
    Eigen::VectorXd from, to, delta;
    double duration = 0.0;
    double arrival = 0.0;
    std::uint64_t guard_sequence = 0;
    bool hold = false;
  };
  struct Playing {
    Segment segment;
    double t0 = 0.0;
    double m0 = 0.0, m1 = 0.0;
    double speed_out = 0.0;  // joint-space speed at its end (0: it ends at rest)
    int next_index = 1;      // the next sample, 1..upsample
  };

  [[nodiscard]] double start_time_of(const Segment& segment) const;
  void start_next(double t0);
  [[nodiscard]] UpsampledPoint point_at(const Playing& p, int index) const;

  UpsamplerOptions options_;
  Eigen::VectorXd last_point_;
  std::deque<Segment> queue_;
  std::optional<Playing> playing_;
  // After a segment ends: when, and the speed the next one must start with.
  double last_end_ = -std::numeric_limits<double>::infinity();
  double speed_in_ = 0.0;
  // The last accepted command, for Repeated; and what counting late ones needs.
  std::optional<guard::GuardedCommand> last_accepted_;
  bool tail_started_ = false;   // the last accepted command has begun playing
  Eigen::VectorXd tail_delta_;  // its delta and duration
  double tail_duration_ = 0.0;
  UpsamplerCounters counters_;
};

}  // namespace selfsim::motor_system
