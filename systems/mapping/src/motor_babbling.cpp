#include "selfsim/mapping/motor_babbling.hpp"

#include <algorithm>
#include <cmath>

#include "selfsim/util/error.hpp"

namespace selfsim::mapping {

namespace sa = segmentable_actions;

namespace {

// The readings within [from, to]: their mean, and each value's range (max - min).
struct WindowStats {
  std::size_t count = 0;
  Eigen::VectorXd mean, range;
};

template <typename Deque>
WindowStats stats_of(const Deque& readings, double from, double to) {
  WindowStats s;
  Eigen::VectorXd lo, hi;
  for (const auto& r : readings) {
    if (r.t < from || r.t > to) continue;
    if (s.count++ == 0) {
      s.mean = r.values;
      lo = hi = r.values;
    } else {
      s.mean += r.values;
      lo = lo.cwiseMin(r.values);
      hi = hi.cwiseMax(r.values);
    }
  }
  if (s.count > 0) {
    s.mean /= static_cast<double>(s.count);
    s.range = hi - lo;
  }
  return s;
}

}  // namespace

MotorBabbling::MotorBabbling(const robot::RobotModel& model, std::vector<BabblingZone> zones, BabblingOptions options)
    : plan_(std::move(zones)), options_(options) {
  if (plan_.empty()) throw Error("motor babbling needs at least one zone");
  if (!(options_.hold_s > 0.0) || !(options_.window_s > 0.0) || options_.window_s > options_.hold_s) {
    throw Error("motor babbling's sampling window (" + std::to_string(options_.window_s) +
                " s) must be positive and no longer than its hold (" + std::to_string(options_.hold_s) + " s)");
  }
  for (const auto& z : plan_) {
    z.zone.layout.validate();
    const std::string& name = z.zone.layout.zone;
    if (z.poses.empty()) throw Error("motor babbling zone '" + name + "' has no basis poses to babble");
    std::vector<Eigen::Index> dofs;
    for (const auto& joint : z.zone.layout.joints) {
      const auto dof = model.find_dof(joint);
      if (!dof) {
        throw Error("motor babbling zone '" + name + "' names joint '" + joint +
                    "', which is not a degree of freedom of " + model.name());
      }
      dofs.push_back(static_cast<Eigen::Index>(*dof));
    }
    dofs_.push_back(std::move(dofs));
    assemblers_.emplace_back(z.zone.layout.channels);
    steps_planned_ += (z.wiggle.empty() ? 0 : 1) + z.poses.size() + z.held_out.size();
  }
}

void MotorBabbling::observe_suit(double t, const mocap::MocapFrame& frame) {
  now_ = std::max(now_, t);
  if (finished_ || zone_ >= plan_.size()) return;
  ReadingAssembler& assembler = assemblers_[zone_];
  scratch_.resize(static_cast<Eigen::Index>(assembler.channels().size()));
  if (!assembler.assemble(frame, scratch_)) return;  // counted by the assembler
  suit_.push_back({t, scratch_});
  while (!suit_.empty() && suit_.front().t < t - options_.hold_s) suit_.pop_front();
}

void MotorBabbling::observe_robot(double t, const Eigen::Ref<const Eigen::VectorXd>& positions) {
  now_ = std::max(now_, t);
  robot_.push_back({t, positions});
  while (!robot_.empty() && robot_.front().t < t - options_.hold_s) robot_.pop_front();
}

void MotorBabbling::begin(const action_system::ActionTick& /*tick*/) {
  if (started_) return;
  started_ = true;
  start_zone();
}

void MotorBabbling::start_zone() {
  const BabblingZone& z = plan_[zone_];
  results_.push_back({});
  results_.back().zone = z.zone;
  queue_.clear();
  if (!z.wiggle.empty()) queue_.push_back({z.wiggle, true, false, 0});
  for (const auto& p : z.poses) queue_.push_back({p, false, false, 0});
  for (const auto& p : z.held_out) queue_.push_back({p, false, true, 0});
  suit_.clear();
  events_.push_back({"babbling_zone_started",
                     {{"zone", z.zone.layout.zone}, {"poses", z.poses.size()}, {"held_out", z.held_out.size()}}});
}

void MotorBabbling::update(const action_system::ActionTick& tick) {
  if (!started_) begin(tick);
  if (finished_ || port_ == nullptr) return;
  if (current_) {
    const sa::MotionStatus status = port_->status(motion_);
    if (status.state == sa::MotionState::Running) return;
    finish_step(status);
  }
  request_next();
}

void MotorBabbling::request_next() {
  while (!current_) {
    if (!queue_.empty()) {
      current_ = queue_.front();
      queue_.pop_front();
      sa::MotionRequest request;
      request.motion = current_->motion;
      request.requester = "motor_babbling";
      if (!current_->wiggle) request.parameters["hold"] = options_.hold_s;
      motion_ = port_->request(request);
      const BabblingZone& z = plan_[zone_];
      events_.push_back({"babbling_pose",
                         {{"zone", z.zone.layout.zone},
                          {"motion", current_->motion},
                          {"kind", current_->wiggle ? "wiggle" : (current_->held_out ? "held_out" : "basis")},
                          {"step", steps_done_ + 1},
                          {"of", steps_planned_}}});
      return;
    }
    const ZoneBabbling& r = results_.back();
    events_.push_back(
        {"babbling_zone_finished",
         {{"zone", r.zone.layout.zone},
          {"samples", r.basis.size()},
          {"held_out", r.held_out.size()},
          {"dropped", r.dropped_samples},
          {"failed", r.failed_motions},
          {"suit_frames_refused", assemblers_[zone_].dropped_missing() + assemblers_[zone_].dropped_non_finite()}}});
    if (++zone_ >= plan_.size()) {
      finished_ = true;
      events_.push_back({"babbling_finished", {{"zones", plan_.size()}}});
      return;
    }
    start_zone();
  }
}

void MotorBabbling::finish_step(const sa::MotionStatus& status) {
  const Step step = *current_;
  current_.reset();
  if (status.state == sa::MotionState::Failed) {
    ++steps_done_;
    if (!step.wiggle) ++results_.back().failed_motions;
    events_.push_back({"babbling_motion_failed",
                       {{"zone", plan_[zone_].zone.layout.zone}, {"motion", step.motion}, {"reason", status.reason}}});
    return;
  }
  if (step.wiggle) {
    ++steps_done_;
    return;
  }
  sample(step);
}

void MotorBabbling::sample(const Step& step) {
  const double to = now_, from = now_ - options_.window_s;
  const WindowStats suit = stats_of(suit_, from, to);
  const WindowStats robot = stats_of(robot_, from, to);
  // At least a reading every 0.1 s of the window (a suit at 10 Hz or faster).
  const auto needed = static_cast<std::size_t>(std::ceil(options_.window_s * 10.0));
  if (suit.count < needed) {
    return drop(step, "only " + std::to_string(suit.count) + " whole suit readings of the zone in the last " +
                          std::to_string(options_.window_s) + " s of the hold (" + std::to_string(needed) +
                          " needed): " +
                          (assemblers_[zone_].last_problem().empty() ? "the suit is not publishing"
                                                                     : assemblers_[zone_].last_problem()));
  }
  if (robot.count == 0) return drop(step, "no joint state of the robot during the hold");
  const auto& dofs = dofs_[zone_];
  const ZoneLayout& layout = plan_[zone_].zone.layout;
  for (std::size_t j = 0; j < dofs.size(); ++j) {
    if (robot.range[dofs[j]] > options_.robot_still) {
      return drop(step, "the robot's " + layout.joints[j] + " moved " + std::to_string(robot.range[dofs[j]]) +
                            " rad during the sampled end of the hold");
    }
  }
  for (Eigen::Index c = 0; c < suit.range.size(); ++c) {
    // Degree channels by the threshold; position channels (metres) by a hundredth of it.
    const bool position = layout.channels[static_cast<std::size_t>(c)].find("position") != std::string::npos;
    const double limit = position ? options_.still_deg / 100.0 : options_.still_deg;
    if (suit.range[c] > limit) {
      return drop(step, "the person was not still: " + layout.channels[static_cast<std::size_t>(c)] + " ranged " +
                            std::to_string(suit.range[c]) + " over the sampled end of the hold");
    }
  }
  ++steps_done_;
  TrainingSample s;
  s.reading = suit.mean;
  s.joints.resize(static_cast<Eigen::Index>(dofs.size()));
  for (std::size_t j = 0; j < dofs.size(); ++j) s.joints[static_cast<Eigen::Index>(j)] = robot.mean[dofs[j]];
  events_.push_back({"babbling_sample",
                     {{"zone", layout.zone},
                      {"motion", step.motion},
                      {"held_out", step.held_out},
                      {"reading", std::vector<double>(s.reading.data(), s.reading.data() + s.reading.size())},
                      {"joints", std::vector<double>(s.joints.data(), s.joints.data() + s.joints.size())}}});
  if (step.held_out) {  // the whole robot, to score a map's effector on this pose
    events_.back().payload["robot"] = std::vector<double>(robot.mean.data(), robot.mean.data() + robot.mean.size());
  }
  ZoneBabbling& r = results_.back();
  if (step.held_out) {
    r.held_out.push_back(std::move(s));
    r.held_out_robot.push_back(robot.mean);
  } else {
    r.basis.push_back(std::move(s));
    r.basis_poses.push_back(step.motion);
  }
}

void MotorBabbling::drop(const Step& step, const std::string& why) {
  ++results_.back().dropped_samples;
  const bool retry = step.tries < options_.retries;
  events_.push_back(
      {"babbling_sample_dropped",
       {{"zone", plan_[zone_].zone.layout.zone}, {"motion", step.motion}, {"reason", why}, {"retry", retry}}});
  if (retry) {
    Step again = step;
    ++again.tries;
    queue_.push_back(again);
  } else {
    ++steps_done_;
  }
}

void MotorBabbling::end(const action_system::ActionTick& /*tick*/) {
  if (current_ && port_ != nullptr) port_->cancel(motion_);
  current_.reset();
}

}  // namespace selfsim::mapping
