#include "selfsim/inference/inference.hpp"

#include <algorithm>
#include <cstdio>

#include "selfsim/segmentable_actions/binding.hpp"

namespace selfsim::inference {

namespace sa = segmentable_actions;

namespace {

std::string seconds(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f s", s);
  return buffer;
}

nlohmann::json parameters_json(const std::vector<std::pair<std::string, Value>>& parameters) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [key, value] : parameters) j[key] = sa::label_value(value);
  return j;
}

std::string trial_prefix(std::uint64_t id) { return "trial " + std::to_string(id) + ": "; }

}  // namespace

Inference::Inference(std::shared_ptr<const sa::Repertoire> repertoire, ContextTree& tree, InferenceOptions options)
    : repertoire_(std::move(repertoire)), tree_(tree), options_(std::move(options)) {}

Inference::~Inference() = default;

void Inference::motion_started(std::uint64_t chunk, double t) {
  moving_chunk_ = chunk;
  last_start_ = {chunk, t};
}

void Inference::motion_recognized(std::uint64_t chunk, const std::string& motion, double t) {
  for (const auto& trial : trials_) {
    if (trial.chunk == chunk) return;  // one trial per chunk (an early decision, then the end)
  }
  Trial trial;
  trial.key = next_key_++;
  trial.chunk = chunk;
  trial.motion = motion;
  if (last_start_ && last_start_->first == chunk) trial.started_at = last_start_->second;
  if (!moving_chunk_ || *moving_chunk_ != chunk) trial.ended_at = last_motion_end_.value_or(t);
  trials_.push_back(std::move(trial));
}

void Inference::motion_ended(std::uint64_t chunk, double t) {
  if (moving_chunk_ && *moving_chunk_ == chunk) moving_chunk_.reset();
  last_motion_end_ = t;
  for (auto& trial : trials_) {
    if (trial.chunk == chunk) trial.ended_at = t;
    // The person moved again while a goal waited to be judged: they were still trying.
    if (trial.phase == Phase::Settling) trial.due = std::max(trial.due, t + options_.settle_s);
  }
}

bool Inference::helping() const {
  return std::any_of(trials_.begin(), trials_.end(),
                     [](const Trial& t) { return t.phase == Phase::Helping || t.phase == Phase::Waiting; });
}

std::vector<InferenceEvent> Inference::tick(double t, const sa::WorldView& world, sa::Executive& executive,
                                            sa::MotionPort& motions) {
  std::vector<InferenceEvent> out;
  std::vector<std::uint64_t> over;  // keys of the trials that are over
  for (std::size_t i = 0; i < trials_.size(); ++i) {
    Trial& trial = trials_[i];
    switch (trial.phase) {
      case Phase::Recognized:
        if (!trial.ended_at) break;
        judge_candidates(trial, world, out);
        if (!trial.simulation) {
          over.push_back(trial.key);
          break;
        }
        // A newer attempt supersedes older ones still waiting for their verdict.
        for (std::size_t j = 0; j < i; ++j) {
          Trial& older = trials_[j];
          if (older.phase != Phase::Settling) continue;
          out.push_back({"help_decided",
                         {{"trial", older.id},
                          {"strategy", to_string(HelpStrategy::Ignore)},
                          {"reason", "superseded by trial " + std::to_string(trial.id)}},
                         trial_prefix(older.id) + "ignored: the person tried again (trial " + std::to_string(trial.id) +
                             ") before it was judged"});
          over.push_back(older.key);
        }
        break;
      case Phase::Settling:
        if (t + 1e-9 < trial.due || person_moving() || helping()) break;
        evaluate(trial, t, world, executive, motions, out);
        if (trial.phase == Phase::Settling) over.push_back(trial.key);  // decided: nothing to do
        break;
      case Phase::Helping:
        if (follow_help(trial, t, executive, motions, out)) over.push_back(trial.key);
        break;
      case Phase::Waiting:
        if (t + 1e-9 < trial.due) break;
        trial.phase = Phase::Helping;
        start_help(trial, executive, motions);
        break;
      case Phase::HoldingOff:
        if (t + 1e-9 < trial.due) break;
        goals_in_help_.erase(trial.goal_label);
        over.push_back(trial.key);
        break;
    }
  }
  std::erase_if(trials_,
                [&](const Trial& trial) { return std::find(over.begin(), over.end(), trial.key) != over.end(); });
  return out;
}

void Inference::judge_candidates(Trial& trial, const sa::WorldView& world, std::vector<InferenceEvent>& out) {
  // The world when the hand arrived: the end of the motion.
  std::unique_ptr<const sa::WorldView> then = world.at(*trial.ended_at);
  const sa::WorldView& judged = then ? *then : world;
  CandidateSearch search = find_candidates(*repertoire_, trial.motion, judged, options_.agent);
  // A chunk that begins right where a trial's motion ended, fitting the same action on the
  // same objects, is the same attempt cut in two (a pause the person barely made).
  Trial* continued = nullptr;
  if (!search.empty() && trial.started_at) {
    const Candidate& best = search.candidates.front();
    for (auto& prior : trials_) {
      if (prior.key == trial.key || prior.phase != Phase::Settling || !prior.simulation) continue;
      const Candidate& had = prior.simulation->candidate();
      if (had.segment->name() == best.segment->name() &&
          describe_parameters(had.context.parameters) == describe_parameters(best.context.parameters) &&
          *trial.started_at - *prior.ended_at <= options_.same_attempt_s) {
        continued = &prior;
      }
    }
  }
  if (continued != nullptr) {
    trial.id = continued->id;
  } else if (!search.empty()) {
    trial.id = next_trial_++;
  }
  const nlohmann::json trial_json = trial.id != 0 ? nlohmann::json(trial.id) : nlohmann::json(nullptr);
  nlohmann::json candidates = nlohmann::json::array();
  std::string fits;
  // The event lists the best few; with a thousand segments for one motion, the rest would
  // cost more than the judging itself.
  const std::size_t listed = options_.listed_candidates;
  for (std::size_t i = 0; i < search.candidates.size() && i < listed; ++i) {
    const Candidate& c = search.candidates[i];
    candidates.push_back({{"segment", c.segment->name()},
                          {"parameters", parameters_json(c.context.parameters)},
                          {"fit", c.context.distance},
                          {"summary", c.context.summary}});
    fits += (fits.empty() ? "" : "; ") + c.segment->name() + " (" + c.context.summary + ")";
  }
  if (search.candidates.size() > listed) fits += "; and " + std::to_string(search.candidates.size() - listed) + " more";
  nlohmann::json rejected = nlohmann::json::array();
  std::string misses, names;
  for (std::size_t i = 0; i < search.rejected.size() && i < listed; ++i) {
    const Rejected& r = search.rejected[i];
    rejected.push_back({{"segment", r.segment}, {"reason", r.reason}});
    misses += (misses.empty() ? "" : "; ") + r.segment + ": " + r.reason;
    names += (names.empty() ? "" : ", ") + r.segment;
  }
  if (search.rejected.size() > listed) {
    const std::string more = "; and " + std::to_string(search.rejected.size() - listed) + " more";
    misses += more;
    names += more;
  }
  const std::string seen = "the person's " + trial.motion + " (chunk " + std::to_string(trial.chunk) + ", " +
                           seconds(trial.started_at.value_or(*trial.ended_at)) + " to " + seconds(*trial.ended_at) +
                           ")";
  nlohmann::json payload{{"trial", trial_json},
                         {"chunk", trial.chunk},
                         {"motion", trial.motion},
                         {"at", *trial.ended_at},
                         {"history", world.keeps_history()},
                         {"candidates", candidates},
                         {"candidates_total", search.candidates.size()},
                         {"rejected", rejected},
                         {"rejected_total", search.rejected.size()}};
  if (search.empty()) {
    // Not a trial: one line says what was seen and why it is ignored.
    out.push_back({"action_candidates", std::move(payload), ""});
    const std::string reason = search.rejected.empty() ? "no action of the robot performs " + trial.motion
                                                       : "no action performing " + trial.motion + " fits the context";
    out.push_back({"help_decided",
                   {{"trial", nullptr},
                    {"chunk", trial.chunk},
                    {"strategy", to_string(HelpStrategy::Ignore)},
                    {"reason", reason}},
                   "ignored " + seen + ": " + (search.rejected.empty() ? reason : "it fits none of " + names)});
    return;
  }
  std::string sentence = trial_prefix(trial.id) + seen + " fits " + fits;
  if (!misses.empty()) sentence += "; not " + misses;
  if (continued != nullptr) {
    payload["continues"] = true;
    out.push_back(
        {"action_candidates", std::move(payload), trial_prefix(trial.id) + seen + " continues the same attempt"});
    continued->ended_at = *trial.ended_at;
    continued->due = std::max(continued->due, *trial.ended_at + options_.settle_s);
    return;
  }
  out.push_back({"action_candidates", std::move(payload), sentence});
  Candidate chosen = search.candidates.front();
  const std::string name = "sim_h" + std::to_string(trial.id);
  trial.simulation = std::make_unique<SimulationContext>(tree_, name, chosen);
  trial.phase = Phase::Settling;
  trial.due = *trial.ended_at + options_.settle_s;
  out.push_back({"action_inferred",
                 {{"trial", trial.id},
                  {"segment", chosen.segment->name()},
                  {"goal", chosen.segment->goal()},
                  {"parameters", parameters_json(chosen.context.parameters)},
                  {"context", name}},
                 trial_prefix(trial.id) + "the person is doing " + chosen.segment->name() + " with " +
                     describe_parameters(chosen.context.parameters) + " (goal " + chosen.segment->goal() +
                     ", simulation context " + name + ")"});
}

void Inference::evaluate(Trial& trial, double t, const sa::WorldView& world, sa::Executive& executive,
                         sa::MotionPort& motions, std::vector<InferenceEvent>& out) {
  const GoalVerdict verdict = trial.simulation->evaluate(*repertoire_, world);
  trial.goal_label = verdict.label;
  nlohmann::json unmet = nlohmann::json::array();
  std::string unmet_text;
  for (const auto& u : verdict.unmet) {
    unmet.push_back(u.label);
    unmet_text += (unmet_text.empty() ? "" : ", ") + u.label;
  }
  std::string sentence = trial_prefix(trial.id) + verdict.label + (verdict.met ? " is met" : " is not met") +
                         " for the person, " + seconds(t - *trial.ended_at) + " after the motion ended";
  if (!unmet_text.empty()) sentence += "; unmet: " + unmet_text;
  if (!verdict.problem.empty()) sentence += "; " + verdict.problem;
  out.push_back({"goal_evaluated",
                 {{"trial", trial.id},
                  {"segment", trial.simulation->candidate().segment->name()},
                  {"goal", verdict.label},
                  {"met", verdict.met},
                  {"unmet", unmet},
                  {"problem", verdict.problem},
                  {"since_motion_end_s", t - *trial.ended_at}},
                 sentence});

  trial.decision = decide_help(verdict, *trial.simulation, *repertoire_, world, options_.robot);
  const HelpStrategy strategy = trial.decision.strategy;
  const bool hands_on = strategy != HelpStrategy::Acknowledge && strategy != HelpStrategy::Ignore;
  if (hands_on && goals_in_help_.count(verdict.label) != 0) {
    trial.decision = {HelpStrategy::Ignore, "the robot is already helping with " + verdict.label, {}, std::nullopt};
  }
  if (strategy == HelpStrategy::Acknowledge) {
    // The person finished what the robot held off for.
    // The person finished what the robot held off for: that hold-off ends now.
    goals_in_help_.erase(verdict.label);
    for (auto& other : trials_) {
      if (other.phase == Phase::HoldingOff && other.goal_label == verdict.label) other.due = t;
    }
  }
  nlohmann::json activations = nlohmann::json::array();
  for (const auto& a : trial.decision.activations) activations.push_back(a.label);
  nlohmann::json payload{{"trial", trial.id},
                         {"strategy", to_string(trial.decision.strategy)},
                         {"reason", trial.decision.reason},
                         {"segment", trial.simulation->candidate().segment->name()},
                         {"goal", verdict.label},
                         {"activations", activations},
                         {"since_motion_end_s", t - *trial.ended_at}};
  if (trial.decision.object) payload["object"] = trial.decision.object->id;
  out.push_back({"help_decided", payload,
                 trial_prefix(trial.id) + to_string(trial.decision.strategy) + ": " + trial.decision.reason});
  if (trial.decision.strategy == HelpStrategy::Ignore) return;  // stays Settling: the caller ends it
  if (trial.decision.strategy != HelpStrategy::Acknowledge) goals_in_help_.insert(verdict.label);
  trial.phase = Phase::Helping;
  start_help(trial, executive, motions);
}

void Inference::start_help(Trial& trial, sa::Executive& executive, sa::MotionPort& motions) {
  ++trial.tries;
  trial.activation.reset();
  trial.motion_id.reset();
  const HelpDecision& d = trial.decision;
  switch (d.strategy) {
    case HelpStrategy::Acknowledge: {
      sa::MotionRequest request;
      request.motion = options_.acknowledge_motion;
      request.requester = "inference";
      if (!request.motion.empty()) trial.motion_id = motions.request(request);  // "": a robot with no nod
      break;
    }
    case HelpStrategy::Point: {
      sa::MotionRequest request;
      request.motion = options_.point_motion;
      request.target = d.object;
      request.requester = "inference";
      if (!request.motion.empty()) trial.motion_id = motions.request(request);
      break;
    }
    case HelpStrategy::Redo:
    case HelpStrategy::AchievePreconditions: {
      const HelpActivation& a = d.activations.at(trial.next_activation);
      trial.activation = executive.activate(a.condition, trial.simulation->context(), a.parameters);
      break;
    }
    case HelpStrategy::Ignore:
      break;
  }
}

bool Inference::follow_help(Trial& trial, double t, sa::Executive& executive, sa::MotionPort& motions,
                            std::vector<InferenceEvent>& out) {
  std::optional<std::string> failure;
  if (trial.motion_id) {
    const sa::MotionStatus status = motions.status(*trial.motion_id);
    if (status.state == sa::MotionState::Running) return false;
    if (status.state == sa::MotionState::Failed) failure = status.reason;
  } else if (trial.activation) {
    if (executive.running(*trial.activation)) return false;
    const sa::ActivationReport& report = executive.report(*trial.activation);
    if (report.state == sa::ActivationState::Failed) {
      failure = report.message;
    } else if (trial.next_activation + 1 < trial.decision.activations.size()) {
      ++trial.next_activation;
      start_help(trial, executive, motions);
      return false;
    }
  }
  if (failure) {
    if (trial.tries <= options_.retries) {
      trial.phase = Phase::Waiting;
      trial.due = t + options_.retry_s;
      out.push_back({"help_retry",
                     {{"trial", trial.id},
                      {"strategy", to_string(trial.decision.strategy)},
                      {"reason", *failure},
                      {"retry_in_s", options_.retry_s}},
                     trial_prefix(trial.id) + "the help failed (" + *failure + "); trying again in " +
                         seconds(options_.retry_s)});
      return false;
    }
    finish(trial, false, *failure, out);
    goals_in_help_.erase(trial.goal_label);
    return true;
  }
  finish(trial, true, "", out);
  if (trial.decision.strategy == HelpStrategy::AchievePreconditions) {
    trial.phase = Phase::HoldingOff;
    trial.due = t + options_.hold_off_s;
    return false;
  }
  goals_in_help_.erase(trial.goal_label);
  return true;
}

void Inference::finish(Trial& trial, bool ok, const std::string& reason, std::vector<InferenceEvent>& out) {
  nlohmann::json payload{{"trial", trial.id},
                         {"strategy", to_string(trial.decision.strategy)},
                         {"ok", ok},
                         {"tries", trial.tries},
                         {"goal", trial.goal_label}};
  std::string sentence = trial_prefix(trial.id) + to_string(trial.decision.strategy);
  if (ok) {
    sentence += " done";
    if (trial.decision.strategy == HelpStrategy::AchievePreconditions) {
      payload["holding_off_s"] = options_.hold_off_s;
      sentence += "; the robot holds off " + seconds(options_.hold_off_s) + " so the person can finish";
    }
  } else {
    payload["reason"] = reason;
    sentence += " given up after " + std::to_string(trial.tries) + " tries: " + reason;
  }
  out.push_back({"help_finished", payload, sentence});
}

}  // namespace selfsim::inference
