// Inference and help over time: the trials of one run. A trial is one recognised motion of
// the person. When its chunk ends, the candidates are judged in the world as it was then
// (WorldView::at); the best fitting segment fills a simulation context; after the motion
// ends and `settle_s` passes with the person still, its goal is evaluated in that context
// and the help decided and carried out through the Executive (so every motion passes the
// guard) or the MotionPort (the nod and the point, also guarded).
//
// The rules a person relies on:
//   - never while the person is still trying: a motion that starts during the settle time
//     postpones the evaluation until it ends and settles; a chunk that begins right where a
//     trial's motion ended and fits the same action on the same objects continues that
//     trial; a newer trial with candidates supersedes an older one not yet evaluated (the
//     person tried again);
//   - never twice for one failure: one decision per trial, and a goal the robot is helping
//     with (or holding off on) is not helped again until that help is over;
//   - never through a refused motion: a help whose activation fails (the guard refused it)
//     is retried after `retry_s`, at most `retries` times, then given up with an event;
//   - one help at a time: a trial waits while another is helped.
// Deterministic: driven by the times it is given, no clock, no random numbers.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "selfsim/inference/help.hpp"
#include "selfsim/segmentable_actions/executive.hpp"

namespace selfsim::inference {

struct InferenceOptions {
  double settle_s = 1.5;  // after the motion ends, before its goal is evaluated (s)
  // A chunk starting within this of a trial's end and fitting the same action on the same
  // objects continues that trial: one attempt the segmenter cut in two (s).
  double same_attempt_s = 0.3;
  double hold_off_s = 4.0;                 // after achieving preconditions, the robot leaves the rest to the person (s)
  double retry_s = 1.0;                    // after a failed help, before it is tried again (s)
  int retries = 1;                         // tries after the first
  std::size_t listed_candidates = 10;      // candidates and rejections an action_candidates event lists
  std::string acknowledge_motion = "nod";  // "": the robot acknowledges with no gesture
  std::string point_motion = "point";      // "": the robot has no gesture to point with
  segmentable_actions::Agent agent = segmentable_actions::Agent::Human;
  RobotReach robot;
};

// What happened, for the event log and the transcript.
struct InferenceEvent {
  std::string type;  // action_candidates, action_inferred, goal_evaluated, help_decided, help_finished
  nlohmann::json payload;
  std::string sentence;  // the same for people ("" when another event's sentence says it)
};

class Inference {
 public:
  Inference(std::shared_ptr<const segmentable_actions::Repertoire> repertoire, ContextTree& tree,
            InferenceOptions options = {});
  Inference(const Inference&) = delete;
  Inference& operator=(const Inference&) = delete;
  ~Inference();

  // What the person did, as the segmenter and the matcher saw it.
  void motion_started(std::uint64_t chunk, double t);
  void motion_recognized(std::uint64_t chunk, const std::string& motion, double t);
  void motion_ended(std::uint64_t chunk, double t);

  // Advances every trial at time `t`. `world` is the robot's belief of the world now.
  [[nodiscard]] std::vector<InferenceEvent> tick(double t, const segmentable_actions::WorldView& world,
                                                 segmentable_actions::Executive& executive,
                                                 segmentable_actions::MotionPort& motions);

  [[nodiscard]] std::size_t open_trials() const noexcept { return trials_.size(); }
  // Trials are the recognised motions some action fitted; the others are ignored at once.
  [[nodiscard]] std::uint64_t trials_started() const noexcept { return next_trial_ - 1; }
  // True while the robot is carrying out a help (its motion or activation runs).
  [[nodiscard]] bool helping() const;

 private:
  enum class Phase { Recognized, Settling, Helping, Waiting, HoldingOff };
  struct Trial {
    std::uint64_t key = 0;  // internal, one per recognised motion
    std::uint64_t id = 0;   // the trial's number, once an action fits it
    std::uint64_t chunk = 0;
    std::string motion;
    std::optional<double> started_at;
    std::optional<double> ended_at;
    Phase phase = Phase::Recognized;
    double due = 0.0;  // Settling: evaluation; Waiting: retry; HoldingOff: end
    std::unique_ptr<SimulationContext> simulation;
    HelpDecision decision;
    std::string goal_label;
    std::size_t next_activation = 0;
    std::optional<segmentable_actions::ActivationId> activation;
    std::optional<segmentable_actions::MotionId> motion_id;
    int tries = 0;
  };

  void judge_candidates(Trial& trial, const segmentable_actions::WorldView& world, std::vector<InferenceEvent>& out);
  void evaluate(Trial& trial, double t, const segmentable_actions::WorldView& world,
                segmentable_actions::Executive& executive, segmentable_actions::MotionPort& motions,
                std::vector<InferenceEvent>& out);
  void start_help(Trial& trial, segmentable_actions::Executive& executive, segmentable_actions::MotionPort& motions);
  // Follows a running help; true when the trial is over.
  bool follow_help(Trial& trial, double t, segmentable_actions::Executive& executive,
                   segmentable_actions::MotionPort& motions, std::vector<InferenceEvent>& out);
  void finish(Trial& trial, bool ok, const std::string& reason, std::vector<InferenceEvent>& out);
  [[nodiscard]] bool person_moving() const noexcept { return moving_chunk_.has_value(); }

  std::shared_ptr<const segmentable_actions::Repertoire> repertoire_;
  ContextTree& tree_;
  InferenceOptions options_;
  std::deque<Trial> trials_;
  std::uint64_t next_trial_ = 1;
  std::uint64_t next_key_ = 1;
  std::optional<std::uint64_t> moving_chunk_;
  std::optional<std::pair<std::uint64_t, double>> last_start_;  // chunk, time
  std::optional<double> last_motion_end_;
  std::set<std::string> goals_in_help_;  // labels of goals helped now or held off
};

}  // namespace selfsim::inference
