#include "selfsim/segmentable_actions/repertoire.hpp"

#include <algorithm>
#include <mutex>
#include <set>

#include "selfsim/segmentable_actions/error.hpp"

namespace selfsim::segmentable_actions {

void Repertoire::add(ActionLibrary library) {
  std::unique_lock lock(mutex_);
  const std::string where = "action library '" + library.name + "'";
  if (library.name.empty()) throw SegmentableActionsError("an action library needs a name");
  if (std::find(libraries_.begin(), libraries_.end(), library.name) != libraries_.end()) {
    throw SegmentableActionsError(where + " is already loaded");
  }
  std::set<std::string> conditions, segments;
  for (const auto& c : library.conditions) {
    if (!c) throw SegmentableActionsError(where + " has a null condition");
    if (auto it = conditions_.find(c->name()); it != conditions_.end()) {
      throw SegmentableActionsError(where + " defines condition '" + c->name() + "', which action library '" +
                                    it->second.second.library + "' already defines");
    }
    if (!conditions.insert(c->name()).second) {
      throw SegmentableActionsError(where + " defines condition '" + c->name() + "' twice");
    }
  }
  for (const auto& s : library.segments) {
    if (!s) throw SegmentableActionsError(where + " has a null action segment");
    if (auto it = segments_.find(s->name()); it != segments_.end()) {
      throw SegmentableActionsError(where + " defines action segment '" + s->name() + "', which action library '" +
                                    it->second.second.library + "' already defines");
    }
    if (!segments.insert(s->name()).second) {
      throw SegmentableActionsError(where + " defines action segment '" + s->name() + "' twice");
    }
  }
  // Checked; nothing below throws except allocation.
  libraries_.push_back(library.name);
  for (auto& c : library.conditions) {
    const std::string name = c->name();
    conditions_.emplace(name, std::make_pair(std::move(c), Entry{library.name, next_order_++}));
  }
  for (auto& s : library.segments) {
    by_goal_[s->goal()].push_back(s);
    motions_.add(s);
    const std::string name = s->name();
    segments_.emplace(name, std::make_pair(std::move(s), Entry{library.name, next_order_++}));
  }
  ++version_;
}

bool Repertoire::remove(const std::string& library) {
  std::unique_lock lock(mutex_);
  auto lib = std::find(libraries_.begin(), libraries_.end(), library);
  if (lib == libraries_.end()) return false;
  libraries_.erase(lib);
  std::erase_if(conditions_, [&](const auto& kv) { return kv.second.second.library == library; });
  for (auto it = segments_.begin(); it != segments_.end();) {
    if (it->second.second.library != library) {
      ++it;
      continue;
    }
    motions_.remove(it->first);
    auto goal = by_goal_.find(it->second.first->goal());
    if (goal != by_goal_.end()) {
      std::erase(goal->second, it->second.first);
      if (goal->second.empty()) by_goal_.erase(goal);
    }
    it = segments_.erase(it);
  }
  ++version_;
  return true;
}

std::shared_ptr<const Condition> Repertoire::condition(const std::string& name) const {
  std::shared_lock lock(mutex_);
  auto it = conditions_.find(name);
  return it == conditions_.end() ? nullptr : it->second.first;
}

std::shared_ptr<const ActionSegment> Repertoire::segment(const std::string& name) const {
  std::shared_lock lock(mutex_);
  auto it = segments_.find(name);
  return it == segments_.end() ? nullptr : it->second.first;
}

std::vector<std::shared_ptr<const ActionSegment>> Repertoire::segments_for(const Condition& condition) const {
  std::shared_lock lock(mutex_);
  std::vector<std::shared_ptr<const ActionSegment>> out;
  for (const std::string& name : condition.segments()) {
    auto it = segments_.find(name);
    if (it != segments_.end()) out.push_back(it->second.first);
  }
  auto goal = by_goal_.find(condition.name());
  if (goal != by_goal_.end()) {
    for (const auto& s : goal->second) {
      if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
    }
  }
  return out;
}

std::vector<std::shared_ptr<const ActionSegment>> Repertoire::segments_performing(const std::string& motion) const {
  std::shared_lock lock(mutex_);
  return motions_.performing(motion);
}

std::vector<std::string> Repertoire::motions() const {
  std::shared_lock lock(mutex_);
  return motions_.motions();
}

std::vector<std::string> Repertoire::library_names() const {
  std::shared_lock lock(mutex_);
  return libraries_;
}

std::vector<std::string> Repertoire::condition_names() const {
  std::shared_lock lock(mutex_);
  std::vector<std::string> names;
  for (const auto& [name, entry] : conditions_) names.push_back(name);
  return names;
}

std::vector<std::string> Repertoire::segment_names() const {
  std::shared_lock lock(mutex_);
  std::vector<std::string> names;
  for (const auto& [name, entry] : segments_) names.push_back(name);
  return names;
}

std::uint64_t Repertoire::version() const {
  std::shared_lock lock(mutex_);
  return version_;
}

std::vector<std::string> Repertoire::dangling_names() const {
  std::shared_lock lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [name, entry] : segments_) {
    const ActionSegment& s = *entry.first;
    if (!s.goal().empty() && !conditions_.count(s.goal())) {
      out.push_back("action segment '" + name + "' has goal '" + s.goal() + "', which no loaded library defines");
    }
    for (const Precondition& p : s.preconditions()) {
      if (!conditions_.count(p.condition)) {
        out.push_back("action segment '" + name + "' has precondition '" + p.condition +
                      "', which no loaded library defines");
      }
    }
    if (const Precondition* inner = s.compound(); inner && !conditions_.count(inner->condition)) {
      out.push_back("compound segment '" + name + "' runs condition '" + inner->condition +
                    "', which no loaded library defines");
    }
  }
  for (const auto& [name, entry] : conditions_) {
    for (const std::string& seg : entry.first->segments()) {
      if (!segments_.count(seg)) {
        out.push_back("condition '" + name + "' lists action segment '" + seg + "', which no loaded library defines");
      }
    }
  }
  return out;
}

}  // namespace selfsim::segmentable_actions
