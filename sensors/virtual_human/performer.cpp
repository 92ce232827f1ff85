#include "performer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "selfsim/config/yaml_reader.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim::virtual_human {
namespace {

double minimum_jerk(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
}

HandPose blend(const HandPose& a, const HandPose& b, double s) {
  HandPose h;
  h.palm = a.palm + (b.palm - a.palm) * s;
  const Eigen::Quaterniond qa(a.axes), qb(b.axes);
  h.axes = qa.slerp(s, qb).toRotationMatrix();
  return h;
}

const Eigen::Vector3d kUp(0, 0, 1);
const Eigen::Vector3d kTowardRobot(-1, 0, 0);

}  // namespace

Performer::Performer(const Body& body, Scenario scenario, PerformerOptions options,
                     std::map<std::string, ObjectTarget> objects, std::vector<std::string> robot_joints,
                     std::uint64_t seed)
    : body_(body),
      scenario_(std::move(scenario)),
      options_(std::move(options)),
      objects_(std::move(objects)),
      robot_joints_(std::move(robot_joints)),
      random_(seed),
      face_(options_.face, seed ^ 0x9e3779b97f4a7c15ULL) {
  if (!(options_.pause_min >= 0 && options_.pause_max >= options_.pause_min)) {
    throw Error("the virtual human's pauses: pause_min must be at least 0 and pause_max at least pause_min");
  }
  rest_ = HandPose::facing(options_.rest_palm, kTowardRobot, kUp);
  auto rest = body_.reach(rest_, body_.neutral());
  if (!rest) {
    throw Error("the virtual human's rest_palm is out of its reach (" +
                format_number(body_.distance_from_shoulder(options_.rest_palm)) + " m from its shoulder, arm " +
                format_number(body_.arm_length()) + " m): move it closer to stand_at");
  }
  rest_values_ = *rest;
  values_ = rest_values_;
  velocity_.assign(values_.size(), 0.0);
  segments_ = body_.segments(values_);
  truth_.hand = segments_.right_hand.palm;

  if (scenario_.needs_robot() && !robot_joints_.empty()) {
    for (const auto& link : options_.imitation) {
      const auto joint = std::find(robot_joints_.begin(), robot_joints_.end(), link.robot_joint);
      if (joint == robot_joints_.end()) {
        std::string sentence = "the virtual human's imitation names the robot joint '" + link.robot_joint +
                               "', which the robot model does not have";
        if (auto near = nearest_name(link.robot_joint, robot_joints_)) sentence += " (did you mean '" + *near + "'?)";
        throw Error(sentence);
      }
      const auto channel = body_.channel(link.channel);
      if (!channel) {
        std::string sentence = "the virtual human's imitation names the body channel '" + link.channel +
                               "', which its skeleton does not have";
        if (auto near = nearest_name(link.channel, body_.channel_names()))
          sentence += " (did you mean '" + *near + "'?)";
        throw Error(sentence);
      }
      links_.emplace_back(static_cast<std::size_t>(joint - robot_joints_.begin()), *channel);
    }
    if (!options_.face_imitation.links.empty()) {
      face_imitation_.emplace(options_.face_imitation, robot_joints_, FaceModel::expressions(),
                              seed ^ 0x3c6ef372fe94f82bULL);
    }
  }
  std::vector<std::string> object_ids;
  for (const auto& [id, object] : objects_) object_ids.push_back(id);
  scenario_.check_names(object_ids, FaceModel::expressions());
  check_reach();
}

double Performer::vary(double seconds) {
  return seconds * std::clamp(1.0 + options_.timing_spread * normal_(random_), 0.75, 1.3);
}

double Performer::fitts(double distance) { return vary(0.20 + 0.11 * std::log2(1.0 + distance / 0.015)); }

double Performer::pause() {
  return std::uniform_real_distribution<double>(options_.pause_min, options_.pause_max)(random_);
}

HandPose Performer::press_pose(const Eigen::Vector3d& contact, double depth) const {
  const BodyProportions& p = body_.proportions();
  Eigen::Vector3d heading = contact - body_.upright_shoulder();
  heading.z() = 0.0;
  heading = heading.norm() > 1e-6 ? heading.normalized() : kTowardRobot;
  // The fingers' pads, 4 cm behind the fingertips, push on the contact point.
  Eigen::Vector3d palm = contact - heading * (p.hand / 2 - 0.04);
  palm.z() = contact.z() - depth + p.hand_thickness / 2;
  return HandPose::facing(palm, heading, kUp);
}

double Performer::add_move(double t, const HandPose& to, double duration) {
  const HandPose from = keys_.empty() ? segments_.right_hand : keys_.back().to;
  keys_.push_back(Key{t, t + duration, from, to});
  return t + duration;
}

double Performer::add_hold(double t, double duration) {
  const HandPose here = keys_.empty() ? segments_.right_hand : keys_.back().to;
  return add_move(t, here, duration);
}

HandPose Performer::hand_at(double t) const {
  if (keys_.empty()) return segments_.right_hand;
  if (t <= keys_.front().t0) return keys_.front().from;
  for (const auto& k : keys_) {
    if (t < k.t1) return blend(k.from, k.to, minimum_jerk((t - k.t0) / (k.t1 - k.t0)));
  }
  return keys_.back().to;
}

void Performer::plan_press(double t, const ScenarioStep& step, const Eigen::Vector3d& top, bool on_object) {
  Eigen::Vector3d contact = top;
  if (on_object) {
    contact.x() += options_.aim_spread * normal_(random_);
    contact.y() += options_.aim_spread * normal_(random_);
  }
  const bool slip = step.slip > 0.0;
  const double depth = !on_object ? 0.0 : slip ? options_.slip_depth : options_.press_depth;
  const HandPose pressed = press_pose(contact, depth);
  HandPose hover = pressed;
  hover.palm.z() += options_.hover * std::clamp(1.0 + 0.1 * normal_(random_), 0.8, 1.2);

  const double t0 = t + pause();
  double at = add_hold(t, t0 - t);
  at = add_move(at, hover, fitts((hover.palm - segments_.right_hand.palm).norm()));
  at = add_move(at, pressed, vary(0.35));
  if (on_object) contact_start_ = at;
  hold_start_ = at;
  at = add_hold(at, step.hold > 0 ? step.hold : vary(0.2));
  hold_end_ = at;
  HandPose lifted = pressed;
  if (slip) {
    HandPose slid = pressed;
    slid.palm += pressed.axes.col(0) * step.slip;  // slides off the cap's far edge
    at = add_move(at, slid, vary(0.2 + 2.0 * step.slip));
    lifted = slid;
  }
  if (on_object) contact_end_ = at;
  lifted.palm.z() = hover.palm.z();
  at = add_move(at, lifted, vary(0.3));
  at = add_move(at, rest_, fitts((rest_.palm - lifted.palm).norm()));
  truth_.motion_start = t0;
  truth_.motion_end = at;
  truth_.slipped = slip;
  step_end_ = at + pause();
}

HandPose Performer::slide_pose(const ObjectTarget& door) const {
  // Fingers toward the robot, the side of the hand against the panel's back face, its
  // underside just below the panel's top: the hand passes over the buttons' caps.
  const BodyProportions& p = body_.proportions();
  const Eigen::Vector3d d = door.slide_direction;
  const double half_along = 0.5 * std::abs(door.size.dot(d));
  const Eigen::Vector3d back = door.top - d * half_along;
  const double gap = 0.008;
  const double z = door.top.z() - options_.slide_contact + p.hand_thickness / 2;
  if (std::abs(d.x()) > 0.5) {
    // A panel that slides along x: the fingertips push its back face.
    Eigen::Vector3d palm = back - d * (p.hand / 2 + gap);
    palm.z() = z;
    return HandPose::facing(palm, d, kUp);
  }
  Eigen::Vector3d palm = back - d * (p.hand_width / 2 + gap);
  // The fingertips 1 cm past the panel's near edge (toward the robot).
  palm.x() = door.top.x() - door.size.x() / 2 + 0.01 + p.hand / 2;
  palm.z() = z;
  return HandPose::facing(palm, kTowardRobot, kUp);
}

void Performer::plan_slide(double t, const ScenarioStep& step, const ObjectTarget& door) {
  const HandPose beside = slide_pose(door);
  HandPose above = beside;
  above.palm.z() += options_.hover * std::clamp(1.0 + 0.1 * normal_(random_), 0.8, 1.2);
  // The hand starts the gap (8 mm) from the panel: it pushes it by `distance`.
  HandPose pushed = beside;
  pushed.palm += door.slide_direction * (step.distance + 0.008);
  pushed.palm.y() += options_.aim_spread * normal_(random_);

  const double t0 = t + pause();
  double at = add_hold(t, t0 - t);
  at = add_move(at, above, fitts((above.palm - segments_.right_hand.palm).norm()));
  at = add_move(at, beside, vary(0.35));
  contact_start_ = at;
  hold_start_ = at;
  const double push_time = vary(0.3 + 3.0 * step.distance);
  const bool slip = step.slip > 0.0 && step.slip < step.distance;
  if (slip) {
    // Pushes the panel `slip` far, then rides up over its top edge for the rest of the way.
    // (It lifts clear of the top within 5 mm more of the way, so the panel stays where the
    // push left it.)
    const double f = step.slip / step.distance;
    HandPose slipped = beside;
    slipped.palm += door.slide_direction * (step.slip + 0.008);
    at = add_move(at, slipped, push_time * f);
    HandPose over = slipped;
    over.palm += door.slide_direction * 0.005;
    over.palm.z() = door.top.z() + body_.proportions().hand_thickness / 2 + 0.01;
    at = add_move(at, over, vary(0.12));
    pushed.palm.z() = over.palm.z();
    at = add_move(at, pushed, push_time * (1.0 - f));
  } else {
    at = add_move(at, pushed, push_time);
  }
  truth_.slipped = slip;
  at = add_hold(at, step.hold > 0 ? step.hold : vary(0.2));
  hold_end_ = at;
  contact_end_ = at;
  HandPose lifted = pushed;
  lifted.palm.z() = above.palm.z();
  at = add_move(at, lifted, vary(0.3));
  at = add_move(at, rest_, fitts((rest_.palm - lifted.palm).norm()));
  truth_.motion_start = t0;
  truth_.motion_end = at;
  step_end_ = at + pause();
}

void Performer::plan_wave(double t, const ScenarioStep& step) {
  const Eigen::Vector3d shoulder = body_.upright_shoulder();
  const Eigen::Vector3d centre = shoulder + Eigen::Vector3d(-0.20, 0.12, 0.20);
  const Eigen::Vector3d toward_person(1, 0, 0);
  const auto wave_pose = [&](double side) {
    return HandPose::facing(centre + Eigen::Vector3d(0, 0.07 * side, 0), Eigen::Vector3d(0, 0.25 * side, 1),
                            toward_person);
  };
  const double t0 = t + pause();
  double at = add_hold(t, t0 - t);
  at = add_move(at, wave_pose(0), fitts((centre - segments_.right_hand.palm).norm()));
  for (int c = 0; c < step.cycles; ++c) {
    at = add_move(at, wave_pose(1), vary(0.3));
    at = add_move(at, wave_pose(-1), vary(0.3));
  }
  at = add_move(at, wave_pose(0), vary(0.2));
  at = add_move(at, rest_, fitts((centre - rest_.palm).norm()));
  truth_.motion_start = t0;
  truth_.motion_end = at;
  step_end_ = at + pause();
}

void Performer::plan_point(double t, const ScenarioStep& step) {
  const BodyProportions& p = body_.proportions();
  const Eigen::Vector3d shoulder = body_.upright_shoulder();
  const Eigen::Vector3d top = objects_.at(step.object).top;
  const Eigen::Vector3d direction = (top - shoulder).normalized();
  const HandPose aim = HandPose::facing(shoulder + direction * (0.8 * body_.arm_length() + p.hand / 2), direction, kUp);
  const double t0 = t + pause();
  double at = add_hold(t, t0 - t);
  at = add_move(at, aim, fitts((aim.palm - segments_.right_hand.palm).norm()));
  at = add_hold(at, step.hold > 0 ? step.hold : vary(1.0));
  at = add_move(at, rest_, fitts((aim.palm - rest_.palm).norm()));
  truth_.motion_start = t0;
  truth_.motion_end = at;
  step_end_ = at + pause();
}

void Performer::check_reach() const {
  std::vector<std::string> problems;
  const BodyProportions& p = body_.proportions();
  for (const auto& step : scenario_.steps) {
    std::optional<HandPose> target;
    std::string what;
    if (step.kind == StepKind::Press && objects_.count(step.object)) {
      target = press_pose(objects_.at(step.object).top, options_.press_depth);
      what = "press on '" + step.object + "'";
    } else if (step.kind == StepKind::Slide && objects_.count(step.object)) {
      if (!objects_.at(step.object).is_door()) {
        problems.push_back(step.where.str() + ": slide names '" + step.object +
                           "', which is not a door (a slide pushes a sliding door's panel; press a button)");
        continue;
      }
      target = slide_pose(objects_.at(step.object));
      what = "slide on '" + step.object + "'";
    } else if (step.kind == StepKind::PressAir) {
      target = press_pose(step.point, 0.0);
      what = "press_air at [" + format_number(step.point.x()) + ", " + format_number(step.point.y()) + ", " +
             format_number(step.point.z()) + "]";
    }
    if (!target || body_.reach(*target, rest_values_)) continue;
    problems.push_back(step.where.str() + ": " + what + " is out of the virtual human's reach: its hand would be " +
                       format_number(body_.distance_from_shoulder(target->palm)) + " m from the upright shoulder, " +
                       "with an arm of " + format_number(body_.arm_length()) + " m and the torso bent at most " +
                       format_number(p.max_lean_deg) + " degrees (move the person closer with stand_at)");
  }
  if (!problems.empty()) {
    std::string all;
    for (const auto& s : problems) all += (all.empty() ? "" : "\n") + s;
    throw InputError(SourceLocation{scenario_.file, 0, 0}, "the scenario has " + std::to_string(problems.size()) +
                                                               (problems.size() == 1 ? " problem:\n" : " problems:\n") +
                                                               all);
  }
}

void Performer::begin_step(double t) {
  if (motion_open_) {
    events_.push_back(
        {"human_motion_ended",
         {{"step", truth_.step}, {"motion", truth_.motion}, {"object", truth_.object}, {"slipped", truth_.slipped}}});
    motion_open_ = false;
  }
  if (face_shown_) {
    face_.set_expression("neutral", 1.0, t, 0.4);
    face_shown_ = false;
  }
  segments_ = body_.segments(values_);
  keys_.clear();
  imitating_ = false;
  contact_start_ = contact_end_ = -1;
  hold_start_ = hold_end_ = -1;
  truth_.slipped = false;
  truth_.expression.clear();
  truth_.imitated_zones.clear();
  truth_.distraction = false;
  truth_.imitated_face_regions.clear();
  truth_.face_distraction.clear();
  truth_.object.clear();
  if (next_step_ == scenario_.steps.size()) {
    ++repetition_;
    next_step_ = 0;
    if (repetition_ >= scenario_.repeat) {
      truth_.finished = true;
      truth_.motion = "rest";
      truth_.step = -1;
      truth_.moving = false;
      step_end_ = std::numeric_limits<double>::infinity();
      events_.push_back({"human_scenario_finished", {{"repetitions", repetition_}}});
      return;
    }
  }
  const ScenarioStep& step = scenario_.steps[next_step_];
  truth_.step = static_cast<int>(next_step_);
  truth_.repetition = repetition_;
  truth_.motion = to_string(step.kind);
  truth_.object = step.object;
  ++next_step_;
  truth_.motion_start = t;
  switch (step.kind) {
    case StepKind::Press:
      plan_press(t, step, objects_.at(step.object).top, true);
      break;
    case StepKind::PressAir:
      plan_press(t, step, step.point, false);
      break;
    case StepKind::Slide:
      plan_slide(t, step, objects_.at(step.object));
      break;
    case StepKind::Wave:
      plan_wave(t, step);
      break;
    case StepKind::Point:
      plan_point(t, step);
      break;
    case StepKind::Pause:
      step_end_ = add_hold(t, step.seconds);
      truth_.motion_end = step_end_;
      break;
    case StepKind::Face:
      face_.set_expression(step.expression, step.intensity, t, 0.4);
      face_shown_ = true;
      truth_.expression = step.expression;
      step_end_ = add_hold(t, step.seconds);
      truth_.motion_end = step_end_;
      break;
    case StepKind::Imitate:
      imitating_ = true;
      last_shown_.clear();
      imitate_delay_ = step.delay;
      distraction_rate_ = step.distraction_rate;
      distraction_start_ = distraction_end_ = -1;
      std::fill(velocity_.begin(), velocity_.end(), 0.0);
      if (face_imitation_) face_imitation_->reset(t);
      step_end_ = t + step.seconds;
      truth_.motion_end = step_end_;
      break;
  }
  motion_open_ = true;
  nlohmann::json holds = nlohmann::json::array();
  if (hold_start_ >= 0) holds.push_back({hold_start_, hold_end_});
  events_.push_back({"human_motion_started",
                     {{"step", truth_.step},
                      {"motion", truth_.motion},
                      {"object", truth_.object},
                      {"start", truth_.motion_start},
                      {"planned_end", truth_.motion_end},
                      {"holds", std::move(holds)}}});
}

void Performer::imitate(double t) {
  const double dt = std::max(0.0, t - last_t_);
  std::vector<double> target = rest_values_;
  const std::vector<std::string> before = std::exchange(truth_.imitated_zones, {});
  const double seen_at = t - imitate_delay_;
  const Eigen::VectorXd* delayed = nullptr;
  for (const auto& [when, q] : robot_history_) {
    if (when <= seen_at) delayed = &q;
  }
  if (delayed != nullptr && !links_.empty()) {
    std::vector<std::string> moving;  // zones seen moving in the window, each checked once
    for (std::size_t l = 0; l < links_.size(); ++l) {
      const std::string& zone = options_.imitation[l].zone;
      if (std::find(moving.begin(), moving.end(), zone) != moving.end()) continue;
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const auto& [when, q] : robot_history_) {
        if (when < seen_at - options_.show_window || when > seen_at) continue;
        lo = std::min(lo, q[static_cast<Eigen::Index>(links_[l].first)]);
        hi = std::max(hi, q[static_cast<Eigen::Index>(links_[l].first)]);
      }
      if (hi - lo > options_.show_threshold) {
        moving.push_back(zone);
        last_shown_[zone] = seen_at;
      }
    }
    // The person follows the zones of the robot's latest movement: those seen moving within
    // show_window of the last time anything moved. So a zone that stops a little before
    // the others is still followed, and while the robot holds a pose (a babbled pose is
    // held for seconds) its zones stay followed; a zone is dropped once the robot has gone
    // on moving others for show_window.
    double latest = -std::numeric_limits<double>::infinity();
    for (const auto& [zone, when] : last_shown_) latest = std::max(latest, when);
    std::vector<std::string> shown;
    for (const auto& [zone, when] : last_shown_) {
      if (when >= latest - options_.show_window) shown.push_back(zone);
    }
    for (std::size_t l = 0; l < links_.size(); ++l) {
      const ImitationLink& link = options_.imitation[l];
      if (std::find(shown.begin(), shown.end(), link.zone) == shown.end()) continue;
      target[links_[l].second] = link.offset + link.gain * (*delayed)[static_cast<Eigen::Index>(links_[l].first)];
    }
    std::sort(shown.begin(), shown.end());
    truth_.imitated_zones = shown;
  }
  if (truth_.imitated_zones != before) {
    events_.push_back({"human_imitation_changed", {{"step", truth_.step}, {"zones", truth_.imitated_zones}}});
  }
  // Now and then, while the robot is seen, a movement of a random zone that imitates nothing.
  if (distraction_end_ < t && !links_.empty() && !robot_history_.empty() &&
      std::uniform_real_distribution<double>(0.0, 1.0)(random_) < distraction_rate_ * dt) {
    std::vector<std::string> zones;  // each zone as likely as another, however many joints it has
    for (const auto& link : options_.imitation) {
      if (std::find(zones.begin(), zones.end(), link.zone) == zones.end()) zones.push_back(link.zone);
    }
    const std::string zone = zones[std::uniform_int_distribution<std::size_t>(0, zones.size() - 1)(random_)];
    distraction_start_ = t;
    distraction_end_ = t + std::uniform_real_distribution<double>(1.0, 1.6)(random_);
    distraction_offsets_.assign(values_.size(), 0.0);
    for (std::size_t l = 0; l < links_.size(); ++l) {
      if (options_.imitation[l].zone == zone) distraction_offsets_[links_[l].second] = 20.0 * normal_(random_);
    }
    events_.push_back({"human_distraction", {{"step", truth_.step}, {"zone", zone}, {"until", distraction_end_}}});
  }
  truth_.distraction = t >= distraction_start_ && t < distraction_end_;
  if (truth_.distraction) {
    const double bump =
        std::pow(std::sin(M_PI * (t - distraction_start_) / (distraction_end_ - distraction_start_)), 2);
    for (std::size_t i = 0; i < target.size(); ++i) target[i] += distraction_offsets_[i] * bump;
  }
  imitate_face(t);
  // A person's tracking: a critically damped follow of the target (about a second to settle).
  constexpr double kOmega = 2.0 * M_PI * 0.8;
  for (std::size_t i = 0; i < values_.size(); ++i) {
    const double a = kOmega * kOmega * (target[i] - values_[i]) - 2.0 * kOmega * velocity_[i];
    velocity_[i] += a * dt;
    values_[i] += velocity_[i] * dt;
  }
}

void Performer::imitate_face(double t) {
  if (!face_imitation_ || robot_history_.empty()) return;
  face_imitation_->step(t, robot_history_.back().second);
  for (auto& e : face_imitation_->take_events()) {
    e.payload["step"] = truth_.step;
    events_.push_back({e.type, std::move(e.payload)});
  }
  if (face_imitation_->changed()) {
    face_.set_weights(face_imitation_->target(), t, 0.0);
    face_shown_ = true;
  }
  truth_.imitated_face_regions = face_imitation_->imitated_regions();
  truth_.face_distraction = face_imitation_->distraction();
}

void Performer::step(double t, const Eigen::VectorXd& robot) {
  if (robot.size() > 0) {
    robot_history_.emplace_back(t, robot);
    const double keep = imitate_delay_ + options_.show_window + 1.0;
    while (!robot_history_.empty() && robot_history_.front().first < t - keep) robot_history_.pop_front();
  }
  if (!started_) {
    started_ = true;
    last_t_ = t;
    begin_step(t);
  }
  while (!truth_.finished && t >= step_end_) begin_step(t);
  if (imitating_) {
    imitate(t);
  } else if (auto v = body_.reach(hand_at(t), values_)) {
    values_ = std::move(*v);
  }
  last_t_ = t;
  segments_ = body_.segments(values_);
  truth_.t = t;
  truth_.moving = truth_.motion != "pause" && truth_.motion != "face" && !truth_.finished && t >= truth_.motion_start &&
                  t < truth_.motion_end;
  truth_.contact = contact_start_ >= 0 && t >= contact_start_ && t < contact_end_;
  truth_.hand = segments_.right_hand.palm;
}

mocap::FaceFrame Performer::face(double t, const std::string& source) {
  const Eigen::Vector3d rel = segments_.head - options_.eye;
  const double depth = std::max(0.1, rel.x());
  HeadInImage head;
  head.translation = Eigen::Vector2d(options_.image_width / 2 - options_.focal_px * rel.y() / depth,
                                     options_.image_height / 2 - options_.focal_px * rel.z() / depth);
  head.scale = 1.0 / depth;
  const Eigen::Vector3d up = segments_.head_axes.col(1);
  head.roll = std::atan2(up.y(), up.z());
  return face_.frame(t, head, source);
}

}  // namespace selfsim::virtual_human
