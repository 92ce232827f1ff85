#include "selfsim/segmentation/pause_segmenter.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "selfsim/util/error.hpp"

namespace selfsim::segmentation {

namespace {

bool finite(const EffectorSample& s) {
  if (!std::isfinite(s.time)) return false;
  return std::all_of(s.points.begin(), s.points.end(), [](const Eigen::Vector3d& p) { return p.allFinite(); });
}

using Points = std::array<Eigen::Vector3d, kEffectorCount>;

double farthest(const Points& from, const Points& to) {
  double d = 0.0;
  for (std::size_t e = 0; e < kEffectorCount; ++e) d = std::max(d, (to[e] - from[e]).norm());
  return d;
}

}  // namespace

const char* to_string(SegmentStep step) noexcept {
  switch (step) {
    case SegmentStep::Rejected:
      return "rejected";
    case SegmentStep::Still:
      return "still";
    case SegmentStep::Started:
      return "started";
    case SegmentStep::Moving:
      return "moving";
    case SegmentStep::Paused:
      return "paused";
  }
  return "?";
}

std::string PauseOptions::check() const {
  std::ostringstream out;
  if (!(noise_sigmas >= 0.0) || !std::isfinite(noise_sigmas))
    out << "noise_sigmas = " << noise_sigmas << " is not a finite number >= 0";
  else if (!(min_speed > 0.0) || !std::isfinite(min_speed))
    out << "min_speed = " << min_speed << " m/s is not a finite number > 0";
  else if (!(start_s >= 0.0) || !std::isfinite(start_s))
    out << "start_s = " << start_s << " s is not a finite number >= 0";
  else if (!(min_extent >= 0.0) || !std::isfinite(min_extent))
    out << "min_extent = " << min_extent << " m is not a finite number >= 0";
  else if (!(window_s >= 0.0) || !std::isfinite(window_s))
    out << "window_s = " << window_s << " s is not a finite number >= 0";
  else if (!(warmup_s >= 0.0) || !std::isfinite(warmup_s))
    out << "warmup_s = " << warmup_s << " s is not a finite number >= 0";
  else if (!(pause_s > 0.0) || !std::isfinite(pause_s))
    out << "pause_s = " << pause_s << " s is not a finite number > 0";
  else if (!(noise_time_s > 0.0) || !std::isfinite(noise_time_s))
    out << "noise_time_s = " << noise_time_s << " s is not a finite number > 0";
  else if (!(max_gap_s > 0.0))
    out << "max_gap_s = " << max_gap_s << " s is not > 0";
  else if (!(max_chunk_s > pause_s))
    out << "max_chunk_s = " << max_chunk_s << " s is not longer than pause_s = " << pause_s << " s";
  return out.str();
}

PauseSegmenter::PauseSegmenter(PauseOptions options) : options_(options) {
  if (auto problem = options_.check(); !problem.empty()) throw Error("pause segmenter: " + problem);
  pending_.reserve(64);
}

void PauseSegmenter::reset() {
  have_previous_ = moving_ = noise_known_ = false;
  noise_mean_ = noise_square_ = above_s_ = below_s_ = 0.0;
  pending_.clear();
  pending_speeds_.clear();
  samples_.reset();
  chunk_ = MotionChunk{};
  next_id_ = 1;
  rejected_ = 0;
  problem_.clear();
}

double PauseSegmenter::noise_deviation() const noexcept {
  return std::sqrt(std::max(0.0, noise_square_ - noise_mean_ * noise_mean_));
}

double PauseSegmenter::threshold() const noexcept {
  if (!noise_known_) return options_.min_speed;
  return std::max(options_.min_speed, noise_mean_ + options_.noise_sigmas * noise_deviation());
}

SegmentStep PauseSegmenter::reject(std::string problem) {
  ++rejected_;
  problem_ = std::move(problem);
  return SegmentStep::Rejected;
}

void PauseSegmenter::learn_still(double speed, double dt) {
  if (!noise_known_) {
    noise_known_ = true;
    noise_mean_ = speed;
    noise_square_ = speed * speed;
    return;
  }
  const double a = 1.0 - std::exp(-dt / options_.noise_time_s);
  noise_mean_ += a * (speed - noise_mean_);
  noise_square_ += a * (speed * speed - noise_square_);
}

double PauseSegmenter::windowed_speed(const EffectorSample& sample) {
  // Keep one sample at least window_s old (or the oldest there is), and the ones since.
  window_.push_back(sample);
  std::size_t drop = 0;
  while (drop + 2 < window_.size() && sample.time - window_[drop + 1].time >= options_.window_s) ++drop;
  window_.erase(window_.begin(), window_.begin() + static_cast<std::ptrdiff_t>(drop));
  const auto& oldest = window_.front();
  return farthest(oldest.points, sample.points) / (sample.time - oldest.time);
}

void PauseSegmenter::begin_chunk() {
  samples_ = std::make_shared<std::vector<EffectorSample>>();
  samples_->reserve(std::max<std::size_t>(256, pending_.size()));
  samples_->assign(pending_.begin(), pending_.end());
  pending_.clear();
  pending_speeds_.clear();
  moving_ = true;
  below_s_ = 0.0;
  first_still_ = 0;
  chunk_ = MotionChunk{next_id_++, samples_->front().time, samples_->back().time, false, samples_, samples_->size()};
}

SegmentStep PauseSegmenter::close_chunk(std::size_t count) {
  moving_ = false;
  above_s_ = below_s_ = 0.0;
  chunk_.count = std::max<std::size_t>(1, std::min(count, samples_->size()));
  chunk_.end = (*samples_)[chunk_.count - 1].time;
  chunk_.complete = true;
  return SegmentStep::Paused;
}

SegmentStep PauseSegmenter::add(const EffectorSample& sample) {
  if (!finite(sample)) {
    std::ostringstream out;
    out << "the sample at t = " << sample.time << " s holds a non-finite time or position";
    return reject(out.str());
  }
  if (have_previous_ && !(sample.time > previous_.time)) {
    std::ostringstream out;
    out << "the sample at t = " << sample.time << " s does not come after the previous one (t = " << previous_.time
        << " s)";
    return reject(out.str());
  }
  if (!have_previous_ || sample.time - previous_.time > options_.max_gap_s) {
    const auto step = moving_ ? close_chunk(samples_->size()) : SegmentStep::Still;
    pending_.clear();
    pending_speeds_.clear();
    above_s_ = 0.0;
    have_previous_ = true;
    previous_ = sample;
    window_.assign(1, sample);
    warm_until_ = sample.time + options_.warmup_s;
    return step;
  }
  const double dt = sample.time - previous_.time;
  const double speed = windowed_speed(sample);
  const double limit = threshold();
  SegmentStep step = SegmentStep::Still;
  if (sample.time <= warm_until_) {
    // A window not yet full measures noise over too short a time to learn from.
    if (sample.time - window_.front().time >= 0.999 * options_.window_s) learn_still(speed, dt);
  } else if (!moving_) {
    if (speed > limit) {
      if (pending_.empty()) {
        // The motion began within the window: start the chunk half a window back.
        const double from = sample.time - 0.5 * options_.window_s;
        std::size_t i = 0;
        while (i + 2 < window_.size() && window_[i + 1].time <= from) ++i;
        pending_.assign(window_.begin() + static_cast<std::ptrdiff_t>(i), window_.end() - 1);
        if (pending_.empty()) pending_.push_back(previous_);
      }
      pending_.push_back(sample);
      pending_speeds_.emplace_back(speed, dt);
      above_s_ += dt;
      if (above_s_ >= options_.start_s && farthest(pending_.front().points, sample.points) >= options_.min_extent) {
        begin_chunk();
        step = SegmentStep::Started;
      } else if (above_s_ >= std::max(0.25, 5.0 * options_.start_s)) {
        // Fast for a while but going nowhere: noise the model has not learned yet.
        for (const auto& [s, d] : pending_speeds_) learn_still(s, d);
        pending_.clear();
        pending_speeds_.clear();
        above_s_ = 0.0;
      }
    } else {
      // A run above the threshold too short to be a motion is forgotten, not learned.
      pending_.clear();
      pending_speeds_.clear();
      above_s_ = 0.0;
      learn_still(speed, dt);
    }
  } else {
    if (sample.time - chunk_.start > options_.max_chunk_s) {
      step = close_chunk(samples_->size());
    } else {
      samples_->push_back(sample);
      chunk_.count = samples_->size();
      chunk_.end = sample.time;
      step = SegmentStep::Moving;
      if (speed <= limit) {
        if (below_s_ == 0.0) first_still_ = samples_->size();
        below_s_ += dt;
        if (below_s_ >= options_.pause_s) step = close_chunk(first_still_);
      } else {
        below_s_ = 0.0;
      }
    }
  }
  previous_ = sample;
  return step;
}

SegmentStep PauseSegmenter::flush() {
  pending_.clear();
  pending_speeds_.clear();
  above_s_ = 0.0;
  if (!moving_) return SegmentStep::Still;
  return close_chunk(below_s_ > 0.0 ? first_still_ : samples_->size());
}

}  // namespace selfsim::segmentation
