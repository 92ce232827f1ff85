#include "selfsim/mapping/face_babbling.hpp"

#include <algorithm>
#include <cmath>

#include "selfsim/mapping/face_network.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim::mapping {

namespace sa = segmentable_actions;

namespace {

std::vector<double> as_list(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// Why a frame gives no features for `points`: a point (or a reference point) it lacks or
// that is not finite.
std::string refusal(const mocap::FaceFrame& frame, const std::vector<std::string>& points) {
  std::vector<std::string> all = {"nose_tip", "left_eye_inner", "right_eye_inner"};
  all.insert(all.end(), points.begin(), points.end());
  for (const auto& p : all) {
    const auto i = frame.index_of(p);
    if (!i || *i >= frame.points.size()) return "the face frame lacks point '" + p + "'";
    if (!frame.points[*i].allFinite()) return "point '" + p + "' of the face frame is not finite";
  }
  return "the face frame's inner eye corners coincide";
}

}  // namespace

FaceBabbling::FaceBabbling(const robot::RobotModel& model, std::vector<FaceRegionPlan> regions,
                           FaceBabblingOptions options)
    : plan_(std::move(regions)), options_(options) {
  if (plan_.empty()) throw Error("face babbling needs at least one region");
  if (!(options_.hold_s > 0.0) || !(options_.window_s > 0.0) || options_.window_s > options_.hold_s) {
    throw Error("face babbling's sampling window (" + std::to_string(options_.window_s) +
                " s) must be positive and no longer than its hold (" + std::to_string(options_.hold_s) + " s)");
  }
  (void)ContingencyDetector(options_.detector);  // refuses bad detector options now
  for (const auto& r : plan_) {
    if (r.points.empty()) throw Error("face babbling region '" + r.region + "' has no feature points");
    if (r.joints.empty()) throw Error("face babbling region '" + r.region + "' has no joints");
    if (r.poses.empty()) throw Error("face babbling region '" + r.region + "' has no basis poses to babble");
    std::vector<Eigen::Index> dofs;
    for (const auto& joint : r.joints) {
      const auto dof = model.find_dof(joint);
      if (!dof) {
        throw Error("face babbling region '" + r.region + "' names joint '" + joint +
                    "', which is not a degree of freedom of " + model.name());
      }
      dofs.push_back(static_cast<Eigen::Index>(*dof));
    }
    dofs_.push_back(std::move(dofs));
    steps_planned_ += (r.wiggle.empty() ? 0 : 1) + r.poses.size();
  }
}

void FaceBabbling::observe_robot(double t, const Eigen::Ref<const Eigen::VectorXd>& positions) {
  now_ = std::max(now_, t);
  robot_.push_back({t, positions});
  while (!robot_.empty() && robot_.front().t < t - options_.hold_s) robot_.pop_front();
}

std::optional<Eigen::VectorXd> FaceBabbling::robot_holding(double from, double to) const {
  const auto& dofs = dofs_[region_];
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dofs.size()));
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(sum.size(), INFINITY), hi = -lo;
  std::size_t count = 0;
  for (const auto& r : robot_) {
    if (r.t < from || r.t > to) continue;
    for (std::size_t j = 0; j < dofs.size(); ++j) {
      const double v = r.values[dofs[j]];
      const auto k = static_cast<Eigen::Index>(j);
      sum[k] += v;
      lo[k] = std::min(lo[k], v);
      hi[k] = std::max(hi[k], v);
    }
    ++count;
  }
  if (count == 0 || ((hi - lo).array() > options_.robot_still).any()) return std::nullopt;
  return sum / static_cast<double>(count);
}

nlohmann::json FaceBabbling::sample_event(const FaceSample& s, const char* kind) const {
  return {{"region", plan_[region_].region}, {"kind", kind}, {"pose", s.pose}, {"features", as_list(s.features)},
          {"joints", as_list(s.joints)},     {"t", s.t}};
}

void FaceBabbling::observe_face(double t, const mocap::FaceFrame& frame) {
  now_ = std::max(now_, t);
  if (finished_ || !started_ || region_ >= plan_.size()) return;
  FaceRegionBabbling& result = results_.back();
  const auto features = normalised_face_points(frame, plan_[region_].points);
  if (!features) {
    ++result.frames_refused;
    result.last_refusal = refusal(frame, plan_[region_].points);
    if (result.frames_refused == 1 || result.frames_refused % 100 == 0) {
      events_.push_back(
          {"face_babbling_frame_refused",
           {{"region", plan_[region_].region}, {"problem", result.last_refusal}, {"refused", result.frames_refused}}});
    }
    return;
  }
  face_.push_back({t, *features});
  while (!face_.empty() && face_.front().t < t - options_.hold_s) face_.pop_front();
  const std::size_t before_nc = detector_->not_contingent(), before_ns = detector_->not_still();
  const auto response = detector_->observe(t, *features);
  result.not_contingent += detector_->not_contingent() - before_nc;
  result.not_still += detector_->not_still() - before_ns;
  if (!response) return;
  // The answer pairs with the pose it answers, so only while the robot still holds it.
  const auto joints = robot_holding(t - 0.3, t);
  if (!joints || response->robot_start != last_request_t_ || !current_) {
    ++result.robot_moving;
    return;
  }
  FaceSample s{t, current_ ? current_->motion : "", response->pose, *joints};
  events_.push_back({"face_babbling_sample", sample_event(s, "contingent")});
  result.contingent.push_back(std::move(s));
}

void FaceBabbling::begin(const action_system::ActionTick& /*tick*/) {
  if (started_) return;
  started_ = true;
  start_region();
}

void FaceBabbling::start_region() {
  const FaceRegionPlan& r = plan_[region_];
  results_.push_back({});
  results_.back().plan = r;
  detector_.emplace(options_.detector);
  queue_.clear();
  if (!r.wiggle.empty()) queue_.push_back({r.wiggle, true});
  for (const auto& p : r.poses) queue_.push_back({p, false});
  face_.clear();
  events_.push_back({"face_babbling_region_started", {{"region", r.region}, {"poses", r.poses.size()}}});
}

void FaceBabbling::update(const action_system::ActionTick& tick) {
  if (!started_) begin(tick);
  if (finished_ || port_ == nullptr) return;
  if (current_) {
    const sa::MotionStatus status = port_->status(motion_);
    if (status.state == sa::MotionState::Running) return;
    finish_step(status);
  }
  request_next();
}

void FaceBabbling::request_next() {
  while (!current_) {
    if (!queue_.empty()) {
      current_ = queue_.front();
      queue_.pop_front();
      sa::MotionRequest request;
      request.motion = current_->motion;
      request.requester = "face_babbling";
      if (!current_->wiggle) request.parameters["hold"] = options_.hold_s;
      motion_ = port_->request(request);
      if (!current_->wiggle) {
        detector_->robot_moved(now_);  // the robot starts moving the region now
        last_request_t_ = now_;
      }
      events_.push_back({"babbling_pose",
                         {{"zone", plan_[region_].region},
                          {"motion", current_->motion},
                          {"kind", current_->wiggle ? "wiggle" : "basis"},
                          {"step", steps_done_ + 1},
                          {"of", steps_planned_}}});
      return;
    }
    const FaceRegionBabbling& r = results_.back();
    events_.push_back({"face_babbling_region_finished",
                       {{"region", r.plan.region},
                        {"contingent", r.contingent.size()},
                        {"held", r.held.size()},
                        {"not_contingent", r.not_contingent},
                        {"not_still", r.not_still},
                        {"robot_moving", r.robot_moving},
                        {"frames_refused", r.frames_refused},
                        {"failed", r.failed_motions}}});
    if (++region_ >= plan_.size()) {
      finished_ = true;
      events_.push_back({"face_babbling_finished", {{"regions", plan_.size()}}});
      return;
    }
    start_region();
  }
}

void FaceBabbling::finish_step(const sa::MotionStatus& status) {
  const Step step = *current_;
  current_.reset();
  ++steps_done_;
  if (status.state == sa::MotionState::Failed) {
    if (!step.wiggle) ++results_.back().failed_motions;
    events_.push_back({"babbling_motion_failed",
                       {{"zone", plan_[region_].region}, {"motion", step.motion}, {"reason", status.reason}}});
    return;
  }
  if (!step.wiggle) sample_hold(step);
}

// The end of the hold: each feature's median over the window (a blink in it does not
// move the median), paired with the joints the robot held.
void FaceBabbling::sample_hold(const Step& step) {
  const double to = now_, from = now_ - options_.window_s;
  std::vector<const Eigen::VectorXd*> window;
  for (const auto& f : face_) {
    if (f.t >= from && f.t <= to) window.push_back(&f.values);
  }
  const auto joints = robot_holding(from, to);
  if (window.empty() || !joints) return;
  Eigen::VectorXd median(window.front()->size());
  std::vector<double> column(window.size());
  for (Eigen::Index i = 0; i < median.size(); ++i) {
    for (std::size_t k = 0; k < window.size(); ++k) column[k] = (*window[k])[i];
    std::nth_element(column.begin(), column.begin() + static_cast<long>(column.size() / 2), column.end());
    median[i] = column[column.size() / 2];
  }
  FaceSample s{to, step.motion, median, *joints};
  events_.push_back({"face_babbling_sample", sample_event(s, "held")});
  results_.back().held.push_back(std::move(s));
}

void FaceBabbling::end(const action_system::ActionTick& /*tick*/) {
  if (current_ && port_ != nullptr) port_->cancel(motion_);
  current_.reset();
}

}  // namespace selfsim::mapping
