#include "udp_motor_driver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "selfsim/log.hpp"
#include "selfsim/robot/model_cache.hpp"

namespace selfsim::actuators {

namespace udp = motor_system::udp;

namespace {

// "1 s", "0.25 s".
std::string seconds_text(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%g s", s);
  return text;
}

constexpr std::size_t kSentRing = 1024;
// Seconds between the hellos of a handshake.
constexpr double kHelloResendS = 0.1;

}  // namespace

std::vector<ParamSpec> UdpMotorDriver::params() {
  return {
      ParamSpec::String("host", "127.0.0.1", "IPv4 address of the motor controller (`selfsim motor-server`)"),
      ParamSpec::Int("port", 9750, "Its UDP port").range(1, 65535),
      ParamSpec::String("commands", "motor.commands", "Bus channel of the guard's GuardedCommand"),
      ParamSpec::String("state", "robot.joint_state", "Bus channel to publish the measured JointState on"),
      ParamSpec::Int("upsample", 4, "Command packets per tick, along the segment the guard checked").range(1, 100),
      ParamSpec::Double("connect_timeout_s", 1.0, "How long start() waits for the controller's first reply")
          .range(0.01, 60.0),
      ParamSpec::Double("state_timeout_s", 0.5, "No state for this long: motor_link_lost and an error")
          .range(0.01, 60.0),
      ParamSpec::Double("heartbeat_hz", 20.0, "Heartbeats per second while no command is being sent")
          .range(0.5, 1000.0),
      ParamSpec::Double("stats_every_s", 1.0, "Seconds of run time between udp_motor_stats events (0: none)")
          .at_least(0.0),
      ParamSpec::Path("key", "",
                      "The link key file it shares with the controller (`selfsim motor-server --key FILE`; make one "
                      "with `selfsim motor-server --new-key FILE`)")
          .required(),
      ParamSpec::Int("session_commands", 1'000'000'000'000,
                     "Commands per session: it opens a new session before its sequence numbers reach this, so "
                     "they never wrap")
          .range(10, 1e18),
  };
}

UdpMotorDriver::UdpMotorDriver(const ComponentArgs& args)
    : name_(args.name),
      robot_(args.robot),
      host_(args.params.get_string("host")),
      port_(static_cast<std::uint16_t>(args.params.get_int("port"))),
      commands_channel_(args.params.get_string("commands")),
      state_channel_(args.params.get_string("state")),
      upsample_(static_cast<int>(args.params.get_int("upsample"))),
      connect_timeout_s_(args.params.get_double("connect_timeout_s")),
      state_timeout_s_(args.params.get_double("state_timeout_s")),
      heartbeat_hz_(args.params.get_double("heartbeat_hz")),
      stats_every_s_(args.params.get_double("stats_every_s")),
      key_path_(args.params.get_string("key")),
      session_commands_(static_cast<std::uint64_t>(args.params.get_int("session_commands"))),
      epoch_(std::chrono::steady_clock::now()) {
  try {
    link_key_ = udp::Key::load(key_path_);
  } catch (const Error& e) {
    throw Error(where() + ": " + e.what());
  }
  in_addr probe{};
  if (::inet_pton(AF_INET, host_.c_str(), &probe) != 1) {
    throw Error(where() + ": 'host' must be an IPv4 address such as 127.0.0.1, not '" + host_ + "'");
  }
  if (state_timeout_s_ <= 2.0 / heartbeat_hz_) {
    throw Error(where() + ": state_timeout_s (" + seconds_text(state_timeout_s_) +
                ") must be longer than two heartbeat periods (heartbeat_hz " + std::to_string(heartbeat_hz_) +
                "), or an idle link would count as lost");
  }
  for (auto e : udp::all_packet_errors()) counters_.malformed[udp::to_string(e)] = 0;
  for (const char* reason : {"bad_tag", "unknown_session"}) counters_.unauthenticated[reason] = 0;
  sent_ring_.resize(kSentRing);
  receive_buffer_.resize(65536);
}

UdpMotorDriver::~UdpMotorDriver() { stop(); }

std::string UdpMotorDriver::where() const { return "actuator.udp_motor '" + name_ + "'"; }

double UdpMotorDriver::now() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch_).count();
}

void UdpMotorDriver::configure(Setup& setup) {
  model_ = setup.services().get<robot::RobotModelCache>()->load(robot_, name_);
  if (model_->dof() == 0) throw Error(where() + ": robot model '" + model_->name() + "' has no joints to drive");
  commands_ = setup.consume<guard::GuardedCommand>(commands_channel_);
  state_out_ = setup.produce<robot::JointState>(state_channel_);
}

void UdpMotorDriver::start() {
  if (!model_) throw Error(where() + ": start() before configure()");
  const std::string server = host_ + ":" + std::to_string(port_);
  UdpSocket socket(where(), host_, port_);
  const double deadline = now() + connect_timeout_s_;
  const double resend_s = std::min(kHelloResendS, connect_timeout_s_ / 4.0);
  robot::JointState measured;
  bool holding = false;
  std::uint64_t session = 0;
  {
    std::lock_guard lock(mutex_);
    socket_ = std::move(socket);
    session_.reset();
    server_joints_.reset();
    latest_state_.reset();
    begin_handshake("start", now());
    while (!session_ && !server_joints_ && now() < deadline) {
      if (now() >= next_hello_at_) {
        send_hello(now());
        next_hello_at_ = now() + resend_s;
      }
      if (socket_.wait_readable(std::min(next_hello_at_, deadline) - now())) receive_all(now());
    }
    if (server_joints_) {
      socket_ = UdpSocket();
      handshake_.reset();
      throw Error(where() + ": the motor server at " + server + " drives " + std::to_string(*server_joints_) +
                  " joints, but robot model '" + model_->name() + "' has " + std::to_string(model_->dof()));
    }
    if (!session_ || !latest_state_) {
      socket_ = UdpSocket();
      handshake_.reset();
      session_.reset();
      std::string message = where() + ": no reply from a motor server at " + server + " within " +
                            seconds_text(connect_timeout_s_) +
                            " (is `selfsim motor-server` running, with the same key?)";
      if (counters_.refused_by_host > 0) message += "; nothing listens on that port";
      if (counters_.unauthenticated["bad_tag"] > 0) {
        message += "; its welcome does not verify under the key in " + key_path_ + " (the server has another key)";
      }
      if (!last_malformed_.empty()) message += "; its replies are not valid: " + last_malformed_;
      throw Error(message);
    }
    const udp::Packet& reply = latest_state_->packet;
    const Eigen::VectorXd positions =
        Eigen::Map<const Eigen::VectorXd>(reply.positions.data(), static_cast<Eigen::Index>(reply.positions.size()));
    motor_system::UpsamplerOptions options;
    options.upsample = upsample_;
    upsampler_.emplace(positions, options);
    measured.time = 0.0;
    measured.positions = positions;
    measured.velocities =
        Eigen::Map<const Eigen::VectorXd>(reply.velocities.data(), static_cast<Eigen::Index>(reply.velocities.size()));
    measured.command_sequence = reply.status.applied_guard_sequence;
    holding = reply.status.holding();
    session = session_->id;
  }
  state_out_.publish(std::move(measured));
  {
    std::lock_guard lock(mutex_);
    published_state_version_ = state_version_;
  }
  log().info("{}: connected to the motor server at {} ({} joints, session {}){}", where(), server, model_->dof(),
             session, holding ? ", which is holding" : "");

  running_.store(true);
  thread_ = std::thread([this] { link_loop(); });
}

void UdpMotorDriver::stop() {
  running_.store(false);
  if (thread_.joinable()) {
    thread_.join();
    std::lock_guard lock(mutex_);
    log().info("{}: stopped; {}", where(), stats_json().dump());
  }
  std::lock_guard lock(mutex_);
  socket_ = UdpSocket();
}

void UdpMotorDriver::hold_last_safe_pose() {
  std::lock_guard lock(mutex_);
  holding_ = true;
  if (upsampler_) upsampler_->hold();
}

void UdpMotorDriver::begin_handshake(const char* why, double at) {
  handshake_.emplace(link_key_);
  handshake_reason_ = why;
  next_hello_at_ = at;
  if (std::string_view(why) != "start") {
    log().info("{}: opening a new session with the motor server at {}:{} ({})", where(), host_, port_,
               std::string_view(why) == "rekey" ? "the session's command numbers are running out"
                                                : "it has been silent; restarted?");
  }
}

void UdpMotorDriver::send_hello(double at) {
  const std::vector<std::uint8_t> hello =
      handshake_->hello(static_cast<std::uint32_t>(model_->dof()), next_hello_sequence_++, at);
  if (!socket_.send(hello)) {
    counters_.send_failures++;
    return;
  }
  counters_.hellos_sent++;
}

void UdpMotorDriver::send_heartbeat(double at) {
  udp::Packet packet;
  packet.kind = udp::PacketKind::Heartbeat;
  packet.session = session_->id;
  packet.sequence = next_heartbeat_sequence_++;
  packet.sender_time = at;
  packet.joints = static_cast<std::uint32_t>(model_->dof());
  udp::encode_sealed(packet, session_->key, send_buffer_);
  if (!socket_.send(send_buffer_)) {
    counters_.send_failures++;
    return;
  }
  counters_.heartbeats_sent++;
}

void UdpMotorDriver::send_command(const motor_system::UpsampledPoint& point, double at) {
  udp::Packet packet;
  packet.kind = udp::PacketKind::Command;
  packet.session = session_->id;
  packet.sequence = next_command_sequence_++;
  packet.sender_time = point.time;
  packet.positions.assign(point.positions.data(), point.positions.data() + point.positions.size());
  packet.guard_sequence = point.guard_sequence;
  packet.flags = point.hold ? udp::kCommandHold : 0u;
  udp::encode_sealed(packet, session_->key, send_buffer_);
  if (!socket_.send(send_buffer_)) {
    counters_.send_failures++;
    return;
  }
  counters_.commands_sent++;
  last_sent_guard_sequence_ = point.guard_sequence;
  sent_ring_[packet.sequence % kSentRing] = {packet.sequence, at};
}

bool UdpMotorDriver::accept_state(const udp::Packet& p, double at) {
  if (p.positions.size() != model_->dof()) {
    counters_.wrong_joint_states++;
    return false;
  }
  if (latest_state_ && latest_state_->packet.session == p.session && p.sequence <= latest_state_->packet.sequence) {
    counters_.stale_states++;  // reordered or duplicated
    return false;
  }
  counters_.states_received++;
  const SentCommand& sent = sent_ring_[p.status.applied_sequence % kSentRing];
  if (sent.sequence == p.status.applied_sequence && sent.sequence != 0) {
    const double rtt = at - sent.at;
    counters_.rtt_count++;
    counters_.rtt_sum_s += rtt;
    counters_.rtt_max_s = std::max(counters_.rtt_max_s, rtt);
    sent_ring_[p.status.applied_sequence % kSentRing] = {};
  }
  latest_state_ = LinkState{p, at};
  state_version_++;
  last_state_at_ = at;
  return true;
}

void UdpMotorDriver::receive(std::span<const std::uint8_t> datagram, double at) {
  const udp::DecodeResult decoded = udp::decode(datagram);
  if (!decoded.ok()) {
    counters_.malformed[udp::to_string(decoded.error)]++;
    last_malformed_ = decoded.detail;
    return;
  }
  const udp::Packet& p = decoded.packet;
  if (p.kind == udp::PacketKind::Welcome) {
    if (!handshake_) {
      // An answer to a handshake that is over (a resent hello's).
      if (udp::authentic(datagram, link_key_))
        counters_.stale_welcomes++;
      else
        counters_.unauthenticated["bad_tag"]++;
      return;
    }
    udp::Handshake::Result result = handshake_->accept(datagram, p);
    switch (result.outcome) {
      case udp::Handshake::Outcome::Accepted:
        break;
      case udp::Handshake::Outcome::OtherHello:
        counters_.stale_welcomes++;
        return;
      case udp::Handshake::Outcome::WrongSession:
        counters_.unauthenticated["unknown_session"]++;
        return;
      case udp::Handshake::Outcome::BadTag:
      case udp::Handshake::Outcome::NotAWelcome:
        counters_.unauthenticated["bad_tag"]++;
        return;
    }
    if (p.positions.size() != model_->dof()) {
      counters_.wrong_joint_states++;
      server_joints_ = p.positions.size();
      return;
    }
    if (session_) previous_session_ = session_->id;
    session_ = std::move(result.session);
    handshake_.reset();
    counters_.sessions++;
    next_command_sequence_ = 1;
    next_heartbeat_sequence_ = 1;
    std::fill(sent_ring_.begin(), sent_ring_.end(), SentCommand{});
    if (counters_.sessions > 1) {
      log().info("{}: session {} with the motor server at {}:{} ({})", where(), session_->id, host_, port_,
                 handshake_reason_);
    }
    accept_state(p, at);
    return;
  }
  if (p.kind != udp::PacketKind::State) {
    counters_.unexpected_kind++;
    return;
  }
  if (session_ && p.session == previous_session_ && previous_session_ != 0) {
    counters_.stale_states++;  // still in flight from the session before
    return;
  }
  if (!session_ || p.session != session_->id) {
    counters_.unauthenticated["unknown_session"]++;
    return;
  }
  if (!udp::authentic(datagram, session_->key)) {
    counters_.unauthenticated["bad_tag"]++;
    return;
  }
  accept_state(p, at);
}

void UdpMotorDriver::receive_all(double at) {
  std::size_t size = 0;
  for (;;) {
    const auto got = socket_.receive(receive_buffer_, size);
    if (got == UdpSocket::Received::Nothing) return;
    if (got == UdpSocket::Received::Refused) {
      counters_.refused_by_host++;
      continue;
    }
    receive(std::span<const std::uint8_t>(receive_buffer_.data(), size), at);
  }
}

void UdpMotorDriver::link_loop() {
  // A heartbeat goes out whenever nothing else has for 1 / heartbeat_hz: while idle, and
  // while a segment waits for its lead (a long one at a low tick rate).
  double next_heartbeat = now();
  double next_hold_send = now();
  std::vector<motor_system::UpsampledPoint> due;
  while (running_.load()) {
    double wake = std::min(now() + 0.05, next_heartbeat);
    {
      std::lock_guard lock(mutex_);
      const double sample_period = tick_dt_ > 0.0 ? tick_dt_ / upsample_ : 0.0;
      if (!upsampler_->idle()) {
        wake = std::min(wake, upsampler_->next_due());
      } else if (holding_ && sample_period > 0.0) {
        wake = std::min(wake, next_hold_send);
      }
      if (handshake_) wake = std::min(wake, next_hello_at_);
    }
    const double wait = wake - now();
    if (wait > 0.0) (void)socket_.wait_readable(wait);

    std::lock_guard lock(mutex_);
    const double t = now();
    receive_all(t);
    // A new session when the controller went silent (restarted?) or before the session's
    // numbers run out; the old one serves until the welcome comes.
    if (!handshake_) {
      if (t - last_state_at_ > state_timeout_s_) {
        begin_handshake("silence", t);
      } else if (next_command_sequence_ >= session_commands_) {
        begin_handshake("rekey", t);
      }
    }
    if (handshake_ && t >= next_hello_at_) {
      send_hello(t);
      next_hello_at_ = t + kHelloResendS;
    }
    const double sample_period = tick_dt_ > 0.0 ? tick_dt_ / upsample_ : 0.0;
    due.clear();
    while (auto point = upsampler_->next(t)) due.push_back(std::move(*point));
    for (const auto& point : due) {
      if (sample_period > 0.0 && t - point.time > sample_period) counters_.late_sends++;
      send_command(point, t);
    }
    if (due.empty() && holding_ && upsampler_->idle() && sample_period > 0.0 && t >= next_hold_send) {
      motor_system::UpsampledPoint last;
      last.positions = upsampler_->last_point();
      last.time = t;
      last.hold = true;
      last.guard_sequence = last_sent_guard_sequence_;
      send_command(last, t);
      due.push_back(std::move(last));
    }
    if (!due.empty()) {
      next_heartbeat = t + 1.0 / heartbeat_hz_;
      next_hold_send = t + sample_period;
    } else if (t >= next_heartbeat) {
      send_heartbeat(t);
      next_heartbeat = t + 1.0 / heartbeat_hz_;
    }
  }
}

nlohmann::json UdpMotorDriver::stats_json() const {
  nlohmann::json j = {{"commands_sent", counters_.commands_sent},
                      {"heartbeats_sent", counters_.heartbeats_sent},
                      {"hellos_sent", counters_.hellos_sent},
                      {"sessions", counters_.sessions},
                      {"session", session_ ? session_->id : 0},
                      {"stale_welcomes", counters_.stale_welcomes},
                      {"send_failures", counters_.send_failures},
                      {"refused_by_host", counters_.refused_by_host},
                      {"states_received", counters_.states_received},
                      {"stale_states", counters_.stale_states},
                      {"wrong_joint_states", counters_.wrong_joint_states},
                      {"unexpected_kind", counters_.unexpected_kind},
                      {"malformed", counters_.malformed},
                      {"unauthenticated", counters_.unauthenticated},
                      {"late_sends", counters_.late_sends},
                      {"refused_commands", refused_commands_},
                      {"rtt_count", counters_.rtt_count},
                      {"rtt_mean_us", counters_.rtt_count ? 1e6 * counters_.rtt_sum_s / counters_.rtt_count : 0.0},
                      {"rtt_max_us", 1e6 * counters_.rtt_max_s}};
  if (upsampler_) {
    const auto& u = upsampler_->counters();
    j["segments_queued"] = u.queued;
    j["segments_played"] = u.played;
    j["late_commands"] = u.late;
    j["skipped_samples"] = u.skipped_samples;
  }
  if (latest_state_) {
    const udp::ControllerStatus& s = latest_state_->packet.status;
    j["server"] = {{"holding", s.holding()},
                   {"applied", s.applied},
                   {"stale", s.stale},
                   {"duplicates", s.duplicates},
                   {"gaps", s.gaps},
                   {"malformed", s.malformed},
                   {"unauthenticated", s.unauthenticated},
                   {"rejected", s.rejected},
                   {"applied_sequence", s.applied_sequence}};
  }
  return j;
}

void UdpMotorDriver::tick(TickContext& tick) {
  const double t_now = now();
  std::optional<robot::JointState> state;
  std::optional<std::pair<std::uint64_t, motor_system::PushResult>> refused;
  std::optional<std::pair<std::uint64_t, double>> peak_mismatch;  // sequence, the factor it was checked for
  double silent_s = 0.0;
  nlohmann::json stats;
  {
    std::lock_guard lock(mutex_);
    if (!upsampler_) throw Error(where() + ": tick() before a successful start()");
    tick_dt_ = tick.dt();
    if (commands_.has_value() && commands_.version() != command_version_) {
      command_version_ = commands_.version();
      const guard::GuardedCommand& command = *commands_.latest();
      if (command.peak_factor() < guard::kTimeLawPeakFactor - 1e-12) {
        // Its velocity was checked for a constant speed within the tick; the upsampler's time
        // law peaks higher, so playing it could exceed the joints' limits.
        refused_commands_++;
        if (!refusing_) peak_mismatch.emplace(command.sequence(), command.peak_factor());
        refusing_ = true;
      } else {
        const motor_system::PushResult result = upsampler_->push(command, t_now, tick.dt());
        if (result == motor_system::PushResult::Queued || result == motor_system::PushResult::Repeated) {
          refusing_ = false;
        } else {
          refused_commands_++;
          if (!refusing_) refused.emplace(command.sequence(), result);
          refusing_ = true;
        }
      }
    }
    if (latest_state_ && state_version_ != published_state_version_) {
      published_state_version_ = state_version_;
      const udp::Packet& p = latest_state_->packet;
      robot::JointState js;
      js.time = tick.t() - (t_now - latest_state_->received_at);
      js.positions =
          Eigen::Map<const Eigen::VectorXd>(p.positions.data(), static_cast<Eigen::Index>(p.positions.size()));
      js.velocities =
          Eigen::Map<const Eigen::VectorXd>(p.velocities.data(), static_cast<Eigen::Index>(p.velocities.size()));
      js.command_sequence = p.status.applied_guard_sequence;
      state = std::move(js);
    }
    silent_s = t_now - last_state_at_;
    if (stats_every_s_ > 0.0 && tick.t() >= next_stats_t_) {
      stats = stats_json();
      next_stats_t_ = tick.t() + stats_every_s_;
    }
  }
  if (state) state_out_.publish(std::move(*state));
  if (refused) {
    const char* reason = motor_system::to_string(refused->second);
    log().error("{}: refused guarded command {} ({}): {}; holding where the robot is", where(), refused->first, reason,
                refused->second == motor_system::PushResult::Discontinuous
                    ? "it starts from a pose the robot is not at, a jump no guard checked"
                    : "it cannot be played");
    tick.emit("udp_motor_refused_command", {{"sequence", refused->first}, {"reason", reason}});
  }
  if (peak_mismatch) {
    log().error(
        "{}: refused guarded command {}: the guard checked its velocity for a time-law peak of {} times the "
        "mean speed, but this driver's upsampler peaks at {}; set velocity_peak_factor: {} on guard.collision",
        where(), peak_mismatch->first, peak_mismatch->second, guard::kTimeLawPeakFactor, guard::kTimeLawPeakFactor);
    tick.emit("udp_motor_refused_command", {{"sequence", peak_mismatch->first},
                                            {"reason", "velocity checked for a lower peak"},
                                            {"peak_factor", peak_mismatch->second},
                                            {"needs", guard::kTimeLawPeakFactor}});
  }
  if (!link_lost_ && silent_s > state_timeout_s_) {
    link_lost_ = true;
    lost_since_ = t_now - silent_s;
    log().error("{}: no state from the motor server at {}:{} for {}; the controller holds on its own", where(), host_,
                port_, seconds_text(silent_s));
    tick.emit("motor_link_lost", {{"host", host_}, {"port", port_}, {"silent_s", silent_s}});
  } else if (link_lost_ && silent_s <= state_timeout_s_) {
    link_lost_ = false;
    const double lost_for = t_now - silent_s - lost_since_;
    log().info("{}: the motor server at {}:{} answers again", where(), host_, port_);
    tick.emit("motor_link_restored", {{"host", host_}, {"port", port_}, {"lost_for_s", lost_for}});
  }
  if (!stats.is_null()) tick.emit("udp_motor_stats", std::move(stats));

  // Packets are spaced on the steady clock; a run whose time races ahead of it (the
  // simulated clock) hands over commands faster than they can be played.
  if (!first_tick_) first_tick_.emplace(tick.t(), t_now);
  const double run_elapsed = tick.t() - first_tick_->first;
  const double wall_elapsed = t_now - first_tick_->second;
  if (!warned_clock_ && run_elapsed >= 0.5 && run_elapsed > 2.0 * wall_elapsed) {
    warned_clock_ = true;
    log().error(
        "{}: the run's clock advanced {} in {} of real time; this driver plays commands in real time "
        "(use `clock: real`), so they pile up and are refused once {} wait",
        where(), seconds_text(run_elapsed), seconds_text(wall_elapsed), motor_system::UpsamplerOptions{}.max_queued);
    tick.emit("udp_motor_not_real_time", {{"run_s", run_elapsed}, {"wall_s", wall_elapsed}});
  }
}

}  // namespace selfsim::actuators
