// MotorSystem: the Motor System (thesis 1.4.4). Plays movements (and single
// poses) of a PoseGraph one after another as joint targets at the tick rate, for the
// guard to check. Requests queue in order; each has an id whose status reads Running,
// Succeeded or Failed(reason). A target the guard refuses fails the movement playing
// ("guard rejected: world_collision right_forearm table") and the Motor System holds the
// pose the guard last approved; the next request starts from there. It keeps the queued
// and running requests and the last `keep_finished` finished ones; the status of an
// older id reads Failed("... is forgotten ...").
//
// Not thread-safe: the motor component calls it on the tick thread.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "selfsim/motor_system/joint_targets.hpp"
#include "selfsim/motor_system/movement_player.hpp"
#include "selfsim/motor_system/pose_graph.hpp"

namespace selfsim::motor_system {

struct PlayRequest {
  std::string name;           // a movement, or a pose to go to and hold
  PoseParameters parameters;  // blend parameters (x, y of a push)
  std::string target;         // the world object it acts on ("" for none): the movement's contacts touch it
  double hold = 0.0;          // s to hold a pose request's pose
  std::string requester;      // for events
};

enum class PlayState { Queued, Running, Succeeded, Failed };
[[nodiscard]] const char* to_string(PlayState state) noexcept;

struct PlayStatus {
  PlayState state = PlayState::Queued;
  std::string reason;  // why it failed
};

// Something that happened to a request, for the component's events.
struct PlayEvent {
  enum class Kind { Started, Finished, Failed } kind = Kind::Started;
  std::uint64_t id = 0;
  std::string name;
  std::string reason;
  std::string requester;
};

struct MotorOptions {
  double speed = 0.8;  // fraction of each joint's velocity limit a movement may use, (0, 1]
  // Finished (succeeded or failed) requests whose status is kept, newest first; older ones
  // are forgotten, so that a long run's requests do not grow without bound. At least 1.
  std::size_t keep_finished = 1024;
};

class MotorSystem {
 public:
  MotorSystem(std::shared_ptr<const PoseGraph> graph, std::shared_ptr<const robot::RobotModel> model,
              MotorOptions options = {});

  [[nodiscard]] const PoseGraph& graph() const noexcept { return *graph_; }

  // Where the robot is (its measured joint state, before the first step); until then the
  // rest pose is assumed.
  void set_current(const Eigen::Ref<const Eigen::VectorXd>& q);
  [[nodiscard]] const Eigen::VectorXd& current() const noexcept { return current_; }

  // Queues a request. An unknown name fails at once (the status says why).
  [[nodiscard]] std::uint64_t request(PlayRequest request);
  // Records a request that cannot be played (its target is unknown...): Failed(reason).
  [[nodiscard]] std::uint64_t reject(PlayRequest request, std::string reason);
  // Failed("unknown motion id N") for an id never given, Failed("motion id N is forgotten
  // ...") for one that finished before the last keep_finished finished requests.
  [[nodiscard]] PlayStatus status(std::uint64_t id) const;
  // Stops a running request (the robot holds where it is) or drops a queued one; it then
  // reads Failed("cancelled"). Unknown or ended ids are ignored.
  void cancel(std::uint64_t id);
  [[nodiscard]] bool idle() const noexcept { return !player_ && queue_.empty(); }

  // Advances by dt: starts the next request when none runs, and returns the targets for
  // this tick (sequence increases by one per call).
  const JointTargets& step(double dt);
  // The guard refused the targets with this sequence: fails the request that produced them
  // and holds `last_safe`.
  void refused(std::uint64_t sequence, const std::string& reason, const Eigen::Ref<const Eigen::VectorXd>& last_safe);
  // Stops everything (a failure on the motor path): fails the running and queued requests
  // with `reason` and holds `q`.
  void halt(const std::string& reason, const Eigen::Ref<const Eigen::VectorXd>& q);

  [[nodiscard]] GraphPosition position() const;
  // The events since the last call.
  [[nodiscard]] std::vector<PlayEvent> take_events();

 private:
  struct Entry {
    PlayRequest request;
    PlayStatus status;
    std::uint64_t first_sequence = 0;  // the targets it produced (0: none yet)
    std::uint64_t last_sequence = 0;
  };
  void start_next();
  void finish(std::uint64_t id, PlayState state, std::string reason);

  std::shared_ptr<const PoseGraph> graph_;
  std::shared_ptr<const robot::RobotModel> model_;
  MotorOptions options_;
  Eigen::VectorXd current_;
  std::map<std::uint64_t, Entry> entries_;  // queued, running and the last keep_finished finished
  std::deque<std::uint64_t> finished_;      // the finished ones of entries_, oldest first
  std::deque<std::uint64_t> queue_;
  std::optional<MovementPlayer> player_;
  std::uint64_t playing_ = 0;
  std::uint64_t next_id_ = 1;
  JointTargets targets_;
  std::vector<PlayEvent> events_;
};

}  // namespace selfsim::motor_system
