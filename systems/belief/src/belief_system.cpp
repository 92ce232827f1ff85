#include "selfsim/belief_system/belief_system.hpp"

#include <algorithm>
#include <cmath>

namespace selfsim::belief_system {

const char* to_string(BeliefEvent::Kind kind) noexcept {
  switch (kind) {
    case BeliefEvent::Kind::Created:
      return "created";
    case BeliefEvent::Kind::Changed:
      return "changed";
    case BeliefEvent::Kind::Culled:
      return "culled";
  }
  return "changed";
}

const BeliefState* BeliefSnapshot::find(std::string_view id) const {
  auto it = std::lower_bound(beliefs.begin(), beliefs.end(), id,
                             [](const BeliefState& b, std::string_view key) { return b.id < key; });
  return it != beliefs.end() && it->id == id ? &*it : nullptr;
}

BeliefState state_of(const Belief& b) {
  return BeliefState{b.id(),    b.object_class(), b.position(),  b.colour_name(), b.lit(),
                     b.agent(), b.confidence(),   b.created_t(), b.updated_t(),   b.updates()};
}

namespace {
std::vector<std::unique_ptr<MergeMetric>> default_metrics() {
  std::vector<std::unique_ptr<MergeMetric>> m;
  m.push_back(std::make_unique<DistanceMetric>(0.15));
  m.push_back(std::make_unique<TypeCompatibilityMetric>());
  m.push_back(std::make_unique<IdHintMetric>());
  return m;
}

bool finite(const PerceptCollection& c) {
  return std::isfinite(c.t) && (!c.position || c.position->allFinite()) && std::isfinite(c.confidence);
}
}  // namespace

BeliefSystem::BeliefSystem(BeliefSystemOptions options) : BeliefSystem(options, default_metrics()) {}

BeliefSystem::BeliefSystem(BeliefSystemOptions options, std::vector<std::unique_ptr<MergeMetric>> metrics)
    : options_(options), metrics_(std::move(metrics)) {
  if (!(options_.cull_after_s > 0.0)) throw Error("the belief system's cull_after_s must be positive");
  if (options_.history == 0) throw Error("the belief system's history must keep at least one collection");
  if (!(options_.state_history_s >= 0.0) || !std::isfinite(options_.state_history_s)) {
    throw Error("the belief system's state_history_s must be a finite number of seconds, at least 0");
  }
  if (!(options_.occlusion_radius >= 0.0) || !std::isfinite(options_.occlusion_radius)) {
    throw Error("the belief system's occlusion_radius must be a finite number of metres, at least 0");
  }
  if (metrics_.empty()) throw Error("the belief system needs at least one merge metric");
  for (const auto& m : metrics_) {
    if (!m) throw Error("the belief system was given an empty merge metric");
    gate_radius_ = std::min(gate_radius_, m->gate_radius());
  }
}

double BeliefSystem::total_cost(const Belief& belief, const PerceptCollection& collection) const {
  double sum = 0.0;
  for (const auto& m : metrics_) {
    const double c = m->cost(belief, collection);
    if (!(c >= 0.0) || c == kNoMerge) return kNoMerge;
    sum += c;
  }
  return sum;
}

std::string BeliefSystem::new_id(const PerceptCollection& c) {
  if (!c.id_hint.empty() && !beliefs_.count(c.id_hint)) return c.id_hint;
  const std::string stem = c.object_class.empty() ? (c.id_hint.empty() ? "object" : c.id_hint) : c.object_class;
  std::uint64_t& n = next_number_[stem];
  std::string id;
  do {
    id = stem + "_" + std::to_string(++n);
  } while (beliefs_.count(id));
  return id;
}

void BeliefSystem::update(std::span<const PerceptCollection> collections, double now,
                          std::vector<BeliefEvent>& events) {
  order_.clear();
  for (auto& [id, e] : beliefs_) order_.push_back(e.belief.get());
  const std::size_t existing = order_.size();

  // Candidate pairs, cheapest first.
  candidates_.clear();
  const double r2 = gate_radius_ * gate_radius_;
  const bool gated = std::isfinite(gate_radius_);
  by_x_.clear();
  unplaced_.clear();
  if (gated) {
    for (std::size_t bi = 0; bi < existing; ++bi) {
      if (const auto& p = order_[bi]->position())
        by_x_.emplace_back(p->x(), bi);
      else
        unplaced_.push_back(bi);
    }
    std::sort(by_x_.begin(), by_x_.end());
  }
  std::vector<char> usable(collections.size(), 0);
  for (std::size_t ci = 0; ci < collections.size(); ++ci) {
    const PerceptCollection& c = collections[ci];
    if (!finite(c) || c.best_match() < options_.min_match) {
      ++ignored_;
      continue;
    }
    usable[ci] = 1;
    auto consider = [&](std::size_t bi) {
      const Belief& b = *order_[bi];
      if (c.position && b.position() && (*c.position - *b.position()).squaredNorm() > r2) return;
      const double cost = total_cost(b, c);
      if (cost != kNoMerge) candidates_.push_back({cost, ci, bi});
    };
    if (c.position && gated) {
      // Only the placed beliefs within the gate radius along x, and the unplaced ones.
      const double x = c.position->x();
      auto it = std::lower_bound(by_x_.begin(), by_x_.end(), x - gate_radius_,
                                 [](const std::pair<double, std::size_t>& e, double v) { return e.first < v; });
      for (; it != by_x_.end() && it->first <= x + gate_radius_; ++it) consider(it->second);
      for (std::size_t bi : unplaced_) consider(bi);
    } else {
      for (std::size_t bi = 0; bi < existing; ++bi) consider(bi);
    }
  }
  std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
    if (a.cost != b.cost) return a.cost < b.cost;
    if (a.collection != b.collection) return a.collection < b.collection;
    return a.belief < b.belief;
  });

  // Which sensors have already updated each belief in this update.
  std::vector<std::vector<const std::string*>> claimed(existing);
  auto claimed_by = [&](std::size_t bi, const std::string& sensor) {
    for (const std::string* s : claimed[bi]) {
      if (*s == sensor) return true;
    }
    return false;
  };
  std::vector<char> assigned(collections.size(), 0);
  std::vector<char> touched(existing, 0);
  std::vector<BeliefState> before(existing);

  auto remember = [&](std::size_t bi) {
    const Belief& b = *order_[bi];
    before[bi] = BeliefState{b.id(), b.object_class(), b.position(), b.colour_name(), b.lit(), b.agent(), 0, 0, 0, 0};
    touched[bi] = 1;
  };

  for (const Candidate& cand : candidates_) {
    if (assigned[cand.collection]) continue;
    const PerceptCollection& c = collections[cand.collection];
    if (claimed_by(cand.belief, c.sensor)) continue;
    if (!touched[cand.belief]) remember(cand.belief);
    if (!order_[cand.belief]->update(c)) continue;  // older than its history: refused
    assigned[cand.collection] = 1;
    claimed[cand.belief].push_back(&c.sensor);
  }

  // Unmatched collections: merge into a belief created in this update, or create one.
  std::vector<std::pair<Belief*, std::vector<const std::string*>>> fresh;
  for (std::size_t ci = 0; ci < collections.size(); ++ci) {
    if (!usable[ci] || assigned[ci]) continue;
    const PerceptCollection& c = collections[ci];
    double best = kNoMerge;
    std::size_t best_i = fresh.size();
    for (std::size_t fi = 0; fi < fresh.size(); ++fi) {
      const auto& sensors = fresh[fi].second;
      if (std::any_of(sensors.begin(), sensors.end(), [&](const std::string* s) { return *s == c.sensor; })) continue;
      const double cost = total_cost(*fresh[fi].first, c);
      if (cost < best) {
        best = cost;
        best_i = fi;
      }
    }
    if (best_i < fresh.size() && fresh[best_i].first->update(c)) {
      fresh[best_i].second.push_back(&c.sensor);
      continue;
    }
    std::string id = new_id(c);
    auto belief = std::make_unique<Belief>(id, c, options_.history, options_.state_history_s);
    Belief* raw = belief.get();
    beliefs_.emplace(id, Entry{std::move(belief), c.position});
    ++created_;
    fresh.push_back({raw, {&c.sensor}});
    events.push_back({BeliefEvent::Kind::Created, std::move(id), {}, state_of(*raw)});
  }

  // State changes of existing beliefs.
  for (std::size_t bi = 0; bi < existing; ++bi) {
    if (!touched[bi]) continue;
    const Belief& b = *order_[bi];
    const BeliefState& old = before[bi];
    std::vector<std::string> changed;
    if (b.object_class() != old.object_class) changed.emplace_back("class");
    if (b.colour_name() != old.colour_name) changed.emplace_back("colour");
    if (b.lit() != old.lit) changed.emplace_back("lit");
    if (b.agent() != old.agent) changed.emplace_back("agent");
    Entry& entry = beliefs_.find(b.id())->second;
    if (b.position() &&
        (!entry.reported_position || (*b.position() - *entry.reported_position).norm() > options_.move_threshold)) {
      changed.emplace_back("position");
      entry.reported_position = b.position();
    }
    if (!changed.empty()) events.push_back({BeliefEvent::Kind::Changed, b.id(), std::move(changed), state_of(b)});
  }

  cull(now, events);
}

void BeliefSystem::mark_covered(double now) {
  hands_.assign(occluders_.begin(), occluders_.end());
  for (const auto& [id, e] : beliefs_) {
    if (e.belief->object_class() == "hand" && e.belief->position()) hands_.push_back(*e.belief->position());
  }
  const double r2 = options_.occlusion_radius * options_.occlusion_radius;
  for (auto& [id, e] : beliefs_) {
    e.covered = false;
    const auto& p = e.belief->position();
    if (options_.occlusion_radius <= 0.0 || !p || e.belief->object_class() == "hand") continue;
    for (const Eigen::Vector3d& h : hands_) {
      if (h.allFinite() && (h.head<2>() - p->head<2>()).squaredNorm() <= r2) {
        e.covered = true;
        e.covered_t = now;
        break;
      }
    }
  }
}

bool BeliefSystem::covered(std::string_view id) const {
  auto it = beliefs_.find(id);
  return it != beliefs_.end() && it->second.covered;
}

void BeliefSystem::cull(double now, std::vector<BeliefEvent>& events) {
  mark_covered(now);
  for (auto it = beliefs_.begin(); it != beliefs_.end();) {
    const double last = std::max(it->second.belief->updated_t(), it->second.covered_t);
    if (now - last > options_.cull_after_s) {
      events.push_back({BeliefEvent::Kind::Culled, it->first, {}, state_of(*it->second.belief)});
      ++culled_;
      it = beliefs_.erase(it);
    } else {
      ++it;
    }
  }
}

const Belief* BeliefSystem::find(std::string_view id) const {
  auto it = beliefs_.find(id);
  return it == beliefs_.end() ? nullptr : it->second.belief.get();
}

std::vector<const Belief*> BeliefSystem::beliefs() const {
  std::vector<const Belief*> out;
  out.reserve(beliefs_.size());
  for (const auto& [id, e] : beliefs_) out.push_back(e.belief.get());
  return out;
}

void BeliefSystem::snapshot(double now, BeliefSnapshot& out) const {
  out.t = now;
  out.beliefs.resize(beliefs_.size());
  std::size_t i = 0;
  for (const auto& [id, e] : beliefs_) {
    const Belief& b = *e.belief;
    BeliefState& s = out.beliefs[i++];
    s.id = b.id();
    s.object_class = b.object_class();
    s.position = b.position();
    s.colour_name = b.colour_name();
    s.lit = b.lit();
    s.agent = b.agent();
    s.confidence = b.confidence();
    s.created_t = b.created_t();
    s.updated_t = b.updated_t();
    s.updates = b.updates();
  }
  out.created = created_;
  out.culled = culled_;
  out.ignored = ignored_;
}

BeliefSnapshot BeliefSystem::snapshot(double now) const {
  BeliefSnapshot out;
  snapshot(now, out);
  return out;
}

}  // namespace selfsim::belief_system
