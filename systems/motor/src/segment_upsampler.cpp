#include "selfsim/motor_system/segment_upsampler.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "selfsim/util/error.hpp"

namespace selfsim::motor_system {

const char* to_string(PushResult result) {
  switch (result) {
    case PushResult::Queued:
      return "queued";
    case PushResult::Repeated:
      return "repeated";
    case PushResult::Discontinuous:
      return "discontinuous";
    case PushResult::WrongSize:
      return "wrong_size";
    case PushResult::Overflow:
      return "overflow";
  }
  return "unknown";
}

SegmentUpsampler::SegmentUpsampler(Eigen::VectorXd rest, UpsamplerOptions options)
    : options_(options), last_point_(std::move(rest)) {
  if (options_.upsample < 1) {
    throw Error("the upsampling factor must be at least 1, not " + std::to_string(options_.upsample));
  }
  if (!(options_.slack >= 0.0)) throw Error("the upsampler's slack must not be negative");
  tail_delta_ = Eigen::VectorXd::Zero(last_point_.size());
}

double SegmentUpsampler::time_law(double tau, double m0, double m1) {
  tau = std::clamp(tau, 0.0, 1.0);
  m0 = std::max(0.0, m0);
  m1 = std::max(0.0, m1);
  // Fritsch-Carlson: slopes inside the circle of radius 3 keep the cubic monotone.
  const double r2 = m0 * m0 + m1 * m1;
  if (r2 > 9.0) {
    const double scale = 3.0 / std::sqrt(r2);
    m0 *= scale;
    m1 *= scale;
  }
  const double t2 = tau * tau;
  const double t3 = t2 * tau;
  const double s = (-2.0 * t3 + 3.0 * t2) + m0 * (t3 - 2.0 * t2 + tau) + m1 * (t3 - t2);
  return std::clamp(s, 0.0, 1.0);
}

double SegmentUpsampler::junction_speed(const Eigen::VectorXd& delta_a, double duration_a,
                                        const Eigen::VectorXd& delta_b, double duration_b) {
  if (delta_a.size() != delta_b.size() || !(duration_a > 0.0) || !(duration_b > 0.0)) return 0.0;
  const double na = delta_a.norm();
  const double nb = delta_b.norm();
  if (!(na > 0.0) || !(nb > 0.0)) return 0.0;
  const double cosine = delta_a.dot(delta_b) / (na * nb);
  if (!(cosine > 0.0)) return 0.0;
  return std::min(na / duration_a, nb / duration_b) * std::min(cosine, 1.0);
}

const Eigen::VectorXd& SegmentUpsampler::end_of_queue() const {
  if (!queue_.empty()) return queue_.back().to;
  if (playing_) return playing_->segment.to;
  return last_point_;
}

bool SegmentUpsampler::idle() const { return !playing_ && queue_.empty(); }

PushResult SegmentUpsampler::push(const guard::GuardedCommand& command, double now, double tick_dt) {
  const Eigen::Index n = last_point_.size();
  if (command.positions().size() != n || command.previous().size() != n) {
    counters_.wrong_size++;
    return PushResult::WrongSize;
  }
  // The same command handed over again (a bus channel read twice). Sequence numbers alone
  // do not tell: a restarted guard numbers from 1 again.
  if (last_accepted_ && last_accepted_->sequence() == command.sequence() &&
      last_accepted_->positions() == command.positions() && last_accepted_->previous() == command.previous()) {
    counters_.repeated++;
    return PushResult::Repeated;
  }
  const double jump = n == 0 ? 0.0 : (command.previous() - end_of_queue()).cwiseAbs().maxCoeff();
  if (!(jump <= options_.continuity_tolerance)) {
    counters_.discontinuous++;
    return PushResult::Discontinuous;
  }
  if (queue_.size() >= options_.max_queued) {
    counters_.overflow++;
    return PushResult::Overflow;
  }
  const double duration = command.dt() > 0.0 ? command.dt() : tick_dt;
  if (!(duration > 0.0) || !std::isfinite(duration)) {
    throw Error("command " + std::to_string(command.sequence()) + " has no positive duration to play it over (dt " +
                std::to_string(command.dt()) + ", tick " + std::to_string(tick_dt) + ")");
  }
  Segment segment;
  // Start exactly where the queued motion ends (equal within the tolerance), so the
  // played polyline has no gap at all.
  segment.from = end_of_queue();
  segment.to = command.positions();
  segment.delta = segment.to - segment.from;
  segment.duration = duration;
  segment.arrival = now;
  segment.guard_sequence = command.sequence();
  segment.hold = command.is_hold();
  if (tail_started_ && junction_speed(tail_delta_, tail_duration_, segment.delta, segment.duration) > 0.0) {
    counters_.late++;
  }
  tail_started_ = false;
  tail_delta_ = segment.delta;
  tail_duration_ = segment.duration;
  last_accepted_ = command;
  queue_.push_back(std::move(segment));
  counters_.queued++;
  return PushResult::Queued;
}

double SegmentUpsampler::start_time_of(const Segment& segment) const {
  if (speed_in_ > 0.0) return last_end_;  // a continuation must start where the last one ended
  return std::max(last_end_, segment.arrival + segment.duration * (1.0 + options_.slack));
}

void SegmentUpsampler::start_next(double t0) {
  Playing p;
  p.segment = std::move(queue_.front());
  queue_.pop_front();
  p.t0 = t0;
  const double v = p.segment.delta.norm() / p.segment.duration;
  if (!queue_.empty()) {
    p.speed_out = junction_speed(p.segment.delta, p.segment.duration, queue_.front().delta, queue_.front().duration);
  } else {
    tail_started_ = true;
  }
  if (v > 0.0) {
    p.m0 = speed_in_ / v;
    p.m1 = p.speed_out / v;
  }
  speed_in_ = 0.0;
  playing_ = std::move(p);
  counters_.played++;
}

UpsampledPoint SegmentUpsampler::point_at(const Playing& p, int index) const {
  const int n = options_.upsample;
  UpsampledPoint point;
  point.guard_sequence = p.segment.guard_sequence;
  point.hold = p.segment.hold;
  if (index >= n) {
    point.time = p.t0 + p.segment.duration;
    point.s = 1.0;
    point.positions = p.segment.to;
    point.segment_end = true;
    return point;
  }
  const double tau = static_cast<double>(index) / n;
  point.time = p.t0 + p.segment.duration * tau;
  point.s = time_law(tau, p.m0, p.m1);
  point.positions = (1.0 - point.s) * p.segment.from + point.s * p.segment.to;
  return point;
}

double SegmentUpsampler::next_due() const {
  if (playing_) {
    const int n = options_.upsample;
    const int j = playing_->next_index;
    if (j >= n) return playing_->t0 + playing_->segment.duration;
    return playing_->t0 + playing_->segment.duration * static_cast<double>(j) / n;
  }
  if (queue_.empty()) return std::numeric_limits<double>::infinity();
  return start_time_of(queue_.front());
}

std::optional<UpsampledPoint> SegmentUpsampler::next(double now) {
  if (!playing_) {
    if (queue_.empty()) return std::nullopt;
    const double t0 = start_time_of(queue_.front());
    if (now < t0) return std::nullopt;
    start_next(t0);
  }
  Playing& p = *playing_;
  const int n = options_.upsample;
  auto due = [&](int j) {
    return j >= n ? p.t0 + p.segment.duration : p.t0 + p.segment.duration * static_cast<double>(j) / n;
  };
  if (now < due(p.next_index)) return std::nullopt;
  int j = p.next_index;
  while (j < n && now >= due(j + 1)) ++j;
  counters_.skipped_samples += static_cast<std::uint64_t>(j - p.next_index);
  UpsampledPoint point = point_at(p, j);
  p.next_index = j + 1;
  last_point_ = point.positions;
  counters_.samples++;
  if (j >= n) {
    last_end_ = p.t0 + p.segment.duration;
    speed_in_ = p.speed_out;
    playing_.reset();
  }
  return point;
}

void SegmentUpsampler::hold() {
  queue_.clear();
  playing_.reset();
  speed_in_ = 0.0;
  tail_started_ = true;
  tail_delta_ = Eigen::VectorXd::Zero(last_point_.size());
  tail_duration_ = 0.0;
}

}  // namespace selfsim::motor_system
