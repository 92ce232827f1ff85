#include "selfsim/motor_system/motor_system.hpp"

#include "selfsim/motor_system/error.hpp"
#include "selfsim/util/nearest.hpp"

namespace selfsim::motor_system {

MotorError::~MotorError() = default;

const char* to_string(PlayState state) noexcept {
  switch (state) {
    case PlayState::Queued:
      return "queued";
    case PlayState::Running:
      return "running";
    case PlayState::Succeeded:
      return "succeeded";
    case PlayState::Failed:
      return "failed";
  }
  return "?";
}

MotorSystem::MotorSystem(std::shared_ptr<const PoseGraph> graph, std::shared_ptr<const robot::RobotModel> model,
                         MotorOptions options)
    : graph_(std::move(graph)), model_(std::move(model)), options_(options) {
  if (!graph_ || !model_) throw MotorError("the Motor System needs a pose graph and a robot model");
  if (graph_->dof() != model_->dof()) {
    throw MotorError("the pose graph was read for " + std::to_string(graph_->dof()) +
                     " degrees of freedom, the robot " + model_->name() + " has " + std::to_string(model_->dof()));
  }
  if (!(options_.speed > 0.0 && options_.speed <= 1.0)) throw MotorError("the Motor System's speed must be in (0, 1]");
  if (options_.keep_finished == 0) throw MotorError("the Motor System must keep at least 1 finished request");
  current_ = graph_->poses()[graph_->rest()].configuration;
  targets_.positions = current_;
}

void MotorSystem::set_current(const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (q.size() != current_.size() || !q.allFinite()) {
    throw MotorError("the Motor System was given a joint state of " + std::to_string(q.size()) +
                     " values that are not all finite numbers; the robot has " + std::to_string(current_.size()));
  }
  current_ = q;
  if (!player_) targets_.positions = current_;
}

std::uint64_t MotorSystem::request(PlayRequest request) {
  const std::uint64_t id = next_id_++;
  const std::string name = request.name;  // a copy: the request moves into entries_
  const bool known = graph_->find_movement(name) || graph_->find_pose(name);
  entries_.emplace(id, Entry{std::move(request), {}});
  if (!known) {
    std::vector<std::string> names = graph_->movement_names();
    for (auto& p : graph_->pose_names()) names.push_back(p);
    std::string reason = "no movement or pose '" + name + "' in the pose graph";
    if (auto near = nearest_name(name, names)) reason += " (did you mean '" + *near + "'?)";
    finish(id, PlayState::Failed, reason);
    return id;
  }
  queue_.push_back(id);
  return id;
}

std::uint64_t MotorSystem::reject(PlayRequest request, std::string reason) {
  const std::uint64_t id = next_id_++;
  entries_.emplace(id, Entry{std::move(request), {}});
  finish(id, PlayState::Failed, std::move(reason));
  return id;
}

PlayStatus MotorSystem::status(std::uint64_t id) const {
  auto it = entries_.find(id);
  if (it != entries_.end()) return it->second.status;
  if (id == 0 || id >= next_id_) return {PlayState::Failed, "unknown motion id " + std::to_string(id)};
  return {PlayState::Failed, "motion id " + std::to_string(id) + " is forgotten: it finished before the last " +
                                 std::to_string(options_.keep_finished) +
                                 " finished requests, which are all the Motor System keeps"};
}

void MotorSystem::cancel(std::uint64_t id) {
  auto it = entries_.find(id);
  if (it == entries_.end()) return;
  const PlayState s = it->second.status.state;
  if (s == PlayState::Succeeded || s == PlayState::Failed) return;
  if (id == playing_ && player_) {
    player_.reset();
    current_ = targets_.positions;
    targets_.contacts.clear();  // the contact ends with the movement that asked for it
  }
  std::erase(queue_, id);
  finish(id, PlayState::Failed, "cancelled");
}

void MotorSystem::finish(std::uint64_t id, PlayState state, std::string reason) {
  auto& entry = entries_.at(id);
  entry.status = {state, reason};
  events_.push_back(PlayEvent{state == PlayState::Succeeded ? PlayEvent::Kind::Finished : PlayEvent::Kind::Failed, id,
                              entry.request.name, std::move(reason), entry.request.requester});
  if (id == playing_) playing_ = 0;
  // Each request finishes once (a refusal that arrives after it succeeded changes its
  // status in place); the oldest finished ones beyond keep_finished are forgotten.
  finished_.push_back(id);
  while (finished_.size() > options_.keep_finished) {
    entries_.erase(finished_.front());
    finished_.pop_front();
  }
}

void MotorSystem::start_next() {
  while (!player_ && !queue_.empty()) {
    const std::uint64_t id = queue_.front();
    queue_.pop_front();
    Entry& entry = entries_.at(id);
    try {
      if (auto m = graph_->find_movement(entry.request.name)) {
        player_.emplace(*graph_, *model_, *m, current_, entry.request.parameters, options_.speed);
      } else {
        player_.emplace(MovementPlayer::to_pose(*graph_, *model_, *graph_->find_pose(entry.request.name), current_,
                                                entry.request.parameters, options_.speed, entry.request.hold));
      }
    } catch (const MotorError& e) {
      finish(id, PlayState::Failed, e.what());
      continue;
    }
    playing_ = id;
    entry.first_sequence = targets_.sequence + 1;
    entry.status = {PlayState::Running, {}};
    events_.push_back(PlayEvent{PlayEvent::Kind::Started, id, entry.request.name, {}, entry.request.requester});
    targets_.contacts.clear();
    if (auto m = graph_->find_movement(entry.request.name); m && !entry.request.target.empty()) {
      for (const auto& link : graph_->movements()[*m].contacts) {
        targets_.contacts.push_back(ContactAllowance{link, entry.request.target});
      }
    }
  }
}

const JointTargets& MotorSystem::step(double dt) {
  start_next();
  ++targets_.sequence;
  if (player_) {
    entries_.at(playing_).last_sequence = targets_.sequence;
    const bool more = player_->advance(dt, targets_.positions);
    const GraphPosition p = player_->position();
    targets_.movement = p.movement;
    targets_.pose = p.to_pose;
    current_ = targets_.positions;
    if (!more) {
      // The last target is published this tick (with the movement's contacts: it may end
      // touching its target); the request ends with it.
      const std::uint64_t id = playing_;
      player_.reset();
      finish(id, PlayState::Succeeded, {});
    }
  } else {
    targets_.positions = current_;
    targets_.movement.clear();
    targets_.pose.clear();
    targets_.contacts.clear();
  }
  return targets_;
}

void MotorSystem::refused(std::uint64_t sequence, const std::string& reason,
                          const Eigen::Ref<const Eigen::VectorXd>& last_safe) {
  if (last_safe.size() == current_.size() && last_safe.allFinite()) current_ = last_safe;
  targets_.positions = current_;
  targets_.contacts.clear();
  // The request whose targets these were fails, whether it still runs or has just ended.
  for (auto& [id, entry] : entries_) {
    if (entry.first_sequence == 0 || sequence < entry.first_sequence || sequence > entry.last_sequence) continue;
    if (id == playing_) player_.reset();
    const std::string why = "guard rejected: " + reason;
    if (entry.status.state == PlayState::Running) {
      finish(id, PlayState::Failed, why);
    } else if (entry.status.state == PlayState::Succeeded) {
      entry.status = {PlayState::Failed, why};
      events_.push_back(PlayEvent{PlayEvent::Kind::Failed, id, entry.request.name, why, entry.request.requester});
    }
    break;
  }
  // A later request already started from a pose the robot never reached: start it again
  // from where the guard holds the robot.
  if (player_) {
    player_.reset();
    entries_.at(playing_).status = {PlayState::Queued, {}};
    entries_.at(playing_).first_sequence = 0;
    queue_.push_front(playing_);
    playing_ = 0;
  }
}

void MotorSystem::halt(const std::string& reason, const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (player_) {
    const std::uint64_t id = playing_;
    player_.reset();
    finish(id, PlayState::Failed, reason);
  }
  while (!queue_.empty()) {
    const std::uint64_t id = queue_.front();
    queue_.pop_front();
    finish(id, PlayState::Failed, reason);
  }
  if (q.size() == current_.size() && q.allFinite()) current_ = q;
  targets_.positions = current_;
  targets_.contacts.clear();
}

GraphPosition MotorSystem::position() const {
  if (player_) return player_->position();
  GraphPosition p;
  for (std::size_t i = 0; i < graph_->poses().size(); ++i) {
    const auto& pose = graph_->poses()[i];
    if (!pose.blended() && pose.configuration.isApprox(current_, 1e-9)) {
      p.to_pose = pose.name;
      break;
    }
  }
  return p;
}

std::vector<PlayEvent> MotorSystem::take_events() {
  std::vector<PlayEvent> out;
  out.swap(events_);
  return out;
}

}  // namespace selfsim::motor_system
