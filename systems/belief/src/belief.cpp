#include "selfsim/belief_system/belief.hpp"

#include <algorithm>
#include <cmath>

#include "selfsim/util/error.hpp"

namespace selfsim::belief_system {

Belief::Belief(std::string id, const PerceptCollection& first, std::size_t history_capacity, double state_history_s)
    : id_(std::move(id)),
      created_t_(first.t),
      updated_t_(first.t),
      history_(history_capacity),
      state_history_s_(state_history_s) {
  if (!(state_history_s >= 0.0) || !std::isfinite(state_history_s)) {
    throw Error("a belief's state history must be a finite number of seconds, at least 0");
  }
  update(first);
}

bool Belief::update(const PerceptCollection& c) {
  if (!history_.empty() && c.t < history_.newest().t) return false;
  history_.push_slot() = c;
  if (!c.object_class.empty()) object_class_ = c.object_class;
  if (c.position) position_ = c.position;
  if (!c.colour_name.empty()) colour_name_ = c.colour_name;
  if (c.lit) lit_ = c.lit;
  if (!c.agent.empty()) agent_ = c.agent;
  if (!c.id_hint.empty()) id_hint_ = c.id_hint;
  confidence_ = c.confidence;
  updated_t_ = c.t;
  ++updates_;
  auto it = std::lower_bound(sensors_.begin(), sensors_.end(), c.sensor);
  if (it == sensors_.end() || *it != c.sensor) sensors_.insert(it, c.sensor);
  if (!states_.empty() && states_.back().t == c.t) states_.pop_back();  // the last word at one time
  states_.push_back({c.t, position_, lit_});
  // Keep the state in effect state_history_s ago, and everything after it.
  while (states_.size() > 1 && states_[1].t <= c.t - state_history_s_) states_.pop_front();
  return true;
}

const Belief::State* Belief::state_at(double t) const {
  for (auto it = states_.rbegin(); it != states_.rend(); ++it) {
    if (it->t <= t) return &*it;
  }
  return nullptr;
}

namespace {
// Index of the newest collection with t <= time, or -1.
long newest_at(const RingBuffer<PerceptCollection>& h, double time) {
  for (long i = static_cast<long>(h.size()) - 1; i >= 0; --i) {
    if (h[static_cast<std::size_t>(i)].t <= time) return i;
  }
  return -1;
}
}  // namespace

const PerceptCollection* Belief::at(double t) const {
  const long i = newest_at(history_, t);
  return i < 0 ? nullptr : &history_[static_cast<std::size_t>(i)];
}

std::vector<const PerceptCollection*> Belief::between(double t0, double t1) const {
  std::vector<const PerceptCollection*> out;
  for (std::size_t i = 0; i < history_.size(); ++i) {
    const auto& c = history_[i];
    if (c.t >= t0 && c.t <= t1) out.push_back(&c);
  }
  return out;
}

std::optional<bool> Belief::lit_at(double t) const {
  const State* s = state_at(t);
  return s ? s->lit : std::nullopt;
}

std::optional<Eigen::Vector3d> Belief::position_at(double t) const {
  const State* s = state_at(t);
  return s ? s->position : std::nullopt;
}

}  // namespace selfsim::belief_system
