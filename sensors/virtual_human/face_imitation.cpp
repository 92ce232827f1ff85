#include "face_imitation.hpp"

#include <algorithm>
#include <cmath>

#include "selfsim/config/yaml_reader.hpp"
#include "selfsim/util/error.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim::virtual_human {
namespace {

std::string unknown(const std::string& what, const std::string& name, const std::vector<std::string>& known) {
  std::string sentence = "the virtual human's face imitation names the " + what + " '" + name + "', which " +
                         (what == "robot joint" ? "the robot model does not have" : "its face does not know");
  if (auto near = nearest_name(name, known)) sentence += " (did you mean '" + *near + "'?)";
  if (what == "robot joint") sentence += "; give a robot with another face its own 'face_imitation' links";
  return sentence;
}

bool within(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

}  // namespace

FaceImitation::FaceImitation(FaceImitationOptions options, const std::vector<std::string>& robot_joints,
                             const std::vector<std::string>& expressions, std::uint64_t seed)
    : options_(std::move(options)), random_(seed) {
  const std::string who = "the virtual human's face imitation";
  if (!within(options_.default_probability, 0.0, 1.0) || !within(options_.mouth_only, 0.0, 1.0)) {
    throw Error(who + ": the probabilities (default_probability, mouth_only) must be in [0, 1]");
  }
  if (!within(options_.delay_min, 0.0, 10.0) || !within(options_.delay_max, options_.delay_min, 10.0)) {
    throw Error(who + ": the delay range must be [min, max] with 0 <= min <= max <= 10 s, not [" +
                format_number(options_.delay_min) + ", " + format_number(options_.delay_max) + "]");
  }
  if (!within(options_.gain_spread, 0.0, 0.9)) throw Error(who + ": gain_spread must be in [0, 0.9]");
  if (!within(options_.distraction_rate, 0.0, 100.0)) throw Error(who + ": distraction_rate must be 0 or more");
  if (!(options_.show_threshold > 0.0) || !within(options_.follow_hz, 0.01, 100.0)) {
    throw Error(who + ": show_threshold must be more than 0 and follow_hz in [0.01, 100] Hz");
  }
  // A robot with none of the joints the links name has no face of this kind to imitate
  // (Panda, Baxter): the face then imitates nothing. Some but not all is a mistake.
  const bool any_joint = std::any_of(options_.links.begin(), options_.links.end(), [&](const FaceImitationLink& l) {
    return std::find(robot_joints.begin(), robot_joints.end(), l.robot_joint) != robot_joints.end();
  });
  if (!any_joint) options_.links.clear();
  std::uniform_real_distribution<double> symmetric(-1.0, 1.0);
  for (std::size_t l = 0; l < options_.links.size(); ++l) {
    const FaceImitationLink& link = options_.links[l];
    const auto joint = std::find(robot_joints.begin(), robot_joints.end(), link.robot_joint);
    if (joint == robot_joints.end()) throw Error(unknown("robot joint", link.robot_joint, robot_joints));
    if (link.raises.empty() && link.lowers.empty()) {
      throw Error(who + ": the link of robot joint '" + link.robot_joint + "' names no expression (raises, lowers)");
    }
    for (const std::string* e : {&link.raises, &link.lowers}) {
      if (!e->empty() && std::find(expressions.begin(), expressions.end(), *e) == expressions.end()) {
        throw Error(unknown("expression", *e, expressions));
      }
    }
    if (link.region.empty()) throw Error(who + ": the link of robot joint '" + link.robot_joint + "' has no region");
    if (!(link.gain > 0.0) || !std::isfinite(link.gain) || !(link.lower_gain >= 0.0) ||
        !std::isfinite(link.lower_gain)) {
      throw Error(who + ": the gain of robot joint '" + link.robot_joint +
                  "' must be more than 0 (and its lower_gain 0 or more)");
    }
    gains_.push_back(1.0 + options_.gain_spread * symmetric(random_));  // this person's, times the link's
    auto region =
        std::find_if(regions_.begin(), regions_.end(), [&](const Region& r) { return r.name == link.region; });
    if (region == regions_.end()) {
      regions_.push_back({});
      region = std::prev(regions_.end());
      region->name = link.region;
    }
    region->links.push_back(l);
    region->joints.push_back(static_cast<Eigen::Index>(joint - robot_joints.begin()));
    for (const std::string* e : {&link.raises, &link.lowers}) {
      if (!e->empty() &&
          std::find(region->expressions.begin(), region->expressions.end(), *e) == region->expressions.end()) {
        region->expressions.push_back(*e);
      }
    }
  }
  const std::vector<std::string> names = regions();
  for (const auto& [name, p] : options_.probability) {
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string sentence = who + " gives a probability for region '" + name + "', which none of its links has";
      if (auto near = nearest_name(name, names)) sentence += " (did you mean '" + *near + "'?)";
      throw Error(sentence);
    }
    if (!within(p, 0.0, 1.0)) throw Error(who + ": the probability of region '" + name + "' must be in [0, 1]");
  }
  std::uniform_real_distribution<double> delay(options_.delay_min, options_.delay_max);
  for (Region& r : regions_) {
    const auto p = options_.probability.find(r.name);
    r.probability = p == options_.probability.end() ? options_.default_probability : p->second;
    r.delay = delay(random_);
  }
  reset(0.0);
}

std::vector<std::string> FaceImitation::regions() const {
  std::vector<std::string> out;
  for (const Region& r : regions_) out.push_back(r.name);
  return out;
}

double FaceImitation::delay(const std::string& region) const {
  for (const Region& r : regions_) {
    if (r.name == region) return r.delay;
  }
  return 0.0;
}

void FaceImitation::reset(double t) {
  for (Region& r : regions_) {
    r.seen.clear();
    r.anchor.resize(0);
    r.robot_moving = false;
    r.decide_at = -1.0;
    r.will_imitate = r.following = false;
    r.target = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(r.expressions.size()));
  }
  distraction_region_.clear();
  distraction_weights_.clear();
  distraction_end_ = -1.0;
  target_.clear();
  shown_.clear();
  changed_ = true;  // the face starts the step at rest
  imitated_.clear();
  last_t_ = t;
  started_ = true;
}

Eigen::VectorXd FaceImitation::region_weights(const Region& region, const Eigen::VectorXd& robot) const {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(region.expressions.size()));
  const auto index_of = [&](const std::string& e) {
    return static_cast<Eigen::Index>(std::find(region.expressions.begin(), region.expressions.end(), e) -
                                     region.expressions.begin());
  };
  for (std::size_t k = 0; k < region.links.size(); ++k) {
    const FaceImitationLink& link = options_.links[region.links[k]];
    const double q = gains_[region.links[k]] * robot[region.joints[k]];
    if (q > 0.0 && !link.raises.empty()) {
      w[index_of(link.raises)] += link.gain * q;
    } else if (q < 0.0 && !link.lowers.empty()) {
      w[index_of(link.lowers)] -= (link.lower_gain > 0.0 ? link.lower_gain : link.gain) * q;
    }
  }
  return w.cwiseMax(0.0).cwiseMin(1.0);
}

// The robot's region starts moving when it leaves where it last rested by more than
// show_threshold; the person decides then whether to imitate that movement, and acts on
// it one reaction delay later.
void FaceImitation::watch_robot(Region& region, double t, const Eigen::VectorXd& weights) {
  region.seen.emplace_back(t, weights);
  while (region.seen.size() > 2 && region.seen.front().first < t - region.delay - 1.0) region.seen.pop_front();
  if (region.anchor.size() == 0) region.anchor = weights;
  if (!region.robot_moving) {
    if ((weights - region.anchor).cwiseAbs().maxCoeff() <= options_.show_threshold) return;
    region.robot_moving = true;
    region.robot_still_since = t;
    if (t - mouth_only_decided_at_ > 1.0) {  // one decision per movement of the whole face
      mouth_only_decided_at_ = t;
      mouth_only_now_ = std::uniform_real_distribution<double>(0.0, 1.0)(random_) < options_.mouth_only;
    }
    const bool drawn = std::uniform_real_distribution<double>(0.0, 1.0)(random_) < region.probability;
    region.will_imitate = drawn && !(mouth_only_now_ && region.name != "mouth");
    // The person reacts one delay after the robot began to move, which was before it
    // moved far enough to be seen: the last moment it was still where it rested.
    double began = t;
    for (auto it = region.seen.rbegin(); it != region.seen.rend(); ++it) {
      if ((it->second - region.anchor).cwiseAbs().maxCoeff() <= 0.01) {
        began = it->first;
        break;
      }
    }
    region.decide_at = began + region.delay;
    return;
  }
  const Eigen::VectorXd& before = region.seen.size() >= 2 ? region.seen[region.seen.size() - 2].second : weights;
  if ((weights - before).cwiseAbs().maxCoeff() > 1e-3) {
    region.robot_still_since = t;
  } else if (t - region.robot_still_since > 0.3) {
    region.robot_moving = false;
    region.anchor = weights;
  }
}

void FaceImitation::maybe_distract(double t, double dt) {
  if (!distraction_region_.empty() && t >= distraction_end_) {
    distraction_region_.clear();
    distraction_weights_.clear();
  }
  if (!distraction_region_.empty() || regions_.empty()) return;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  if (unit(random_) >= options_.distraction_rate * dt) return;
  const Region& r = regions_[std::uniform_int_distribution<std::size_t>(0, regions_.size() - 1)(random_)];
  if (r.expressions.empty()) return;
  const std::string& e =
      r.expressions[std::uniform_int_distribution<std::size_t>(0, r.expressions.size() - 1)(random_)];
  distraction_region_ = r.name;
  distraction_weights_ = {{e, 0.4 + 0.5 * unit(random_)}};
  distraction_end_ = t + 1.0 + 1.5 * unit(random_);
  events_.push_back({"human_face_distraction", {{"region", r.name}, {"expression", e}, {"until", distraction_end_}}});
}

void FaceImitation::compose_target(double dt) {
  std::map<std::string, double> meant;  // what the person means to show now
  for (const Region& r : regions_) {
    for (std::size_t i = 0; i < r.expressions.size(); ++i) {
      double& w = meant[r.expressions[i]];
      w = std::min(1.0, w + r.target[static_cast<Eigen::Index>(i)]);
    }
  }
  for (const auto& [e, w] : distraction_weights_) meant[e] = std::min(1.0, meant[e] + w);
  const double omega = 2.0 * M_PI * options_.follow_hz;
  bool moved = false;
  for (const auto& [e, w] : meant) {
    auto& [shown, rate] = shown_[e];
    const double before = shown;
    rate += (omega * omega * (w - shown) - 2.0 * omega * rate) * dt;
    shown = std::clamp(shown + rate * dt, 0.0, 1.0);
    moved = moved || std::abs(shown - before) > 1e-6;
  }
  if (!moved) return;
  target_.clear();
  for (const auto& [e, state] : shown_) {
    if (state.first > 1e-6) target_.emplace_back(e, state.first);
  }
  changed_ = true;
}

void FaceImitation::step(double t, const Eigen::VectorXd& robot) {
  const double dt = started_ ? std::max(0.0, t - last_t_) : 0.0;
  started_ = true;
  last_t_ = t;
  changed_ = false;
  if (robot.size() == 0) return;
  std::vector<std::string> imitated;
  for (Region& r : regions_) {
    watch_robot(r, t, region_weights(r, robot));
    if (r.decide_at >= 0.0 && t >= r.decide_at) {
      r.following = r.will_imitate;  // not imitating: the region stays where it is
      r.decide_at = -1.0;
    }
    if (r.following) {
      const Eigen::VectorXd* delayed = nullptr;
      for (const auto& [when, w] : r.seen) {
        if (when <= t - r.delay) delayed = &w;
      }
      if (delayed != nullptr) r.target = *delayed;
      imitated.push_back(r.name);
    }
  }
  maybe_distract(t, dt);
  compose_target(dt);
  std::sort(imitated.begin(), imitated.end());
  if (imitated != imitated_) {
    imitated_ = std::move(imitated);
    events_.push_back({"human_face_imitation_changed", {{"regions", imitated_}}});
  }
}

}  // namespace selfsim::virtual_human
