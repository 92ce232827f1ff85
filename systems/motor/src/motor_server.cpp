#include "selfsim/motor_system/motor_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>

#include "selfsim/log.hpp"
#include "selfsim/motor_system/udp_protocol.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim::motor_system {

namespace {

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string endpoint(const std::string& address, std::uint16_t port) { return address + ":" + std::to_string(port); }

std::string endpoint(const sockaddr_in& address) {
  char text[INET_ADDRSTRLEN] = "?";
  ::inet_ntop(AF_INET, &address.sin_addr, text, sizeof text);
  return endpoint(text, ntohs(address.sin_port));
}

MotorServerStats fresh_stats() {
  MotorServerStats s;
  for (auto e : udp::all_packet_errors()) s.malformed[udp::to_string(e)] = 0;
  for (const char* reason : {"wrong_joint_count", "out_of_limits", "unexpected_kind"}) s.rejected[reason] = 0;
  return s;
}

}  // namespace

std::uint64_t MotorServerStats::malformed_total() const {
  std::uint64_t total = 0;
  for (const auto& [reason, n] : malformed) total += n;
  return total;
}

std::uint64_t MotorServerStats::rejected_total() const {
  std::uint64_t total = 0;
  for (const auto& [reason, n] : rejected) total += n;
  return total;
}

nlohmann::json MotorServerStats::to_json() const {
  return {{"received", received},
          {"applied", applied},
          {"stale", stale},
          {"duplicates", duplicates},
          {"gaps", gaps},
          {"hellos", hellos},
          {"heartbeats", heartbeats},
          {"states_sent", states_sent},
          {"holds", holds},
          {"holding", holding},
          {"last_applied_sequence", last_applied_sequence},
          {"malformed", malformed},
          {"malformed_total", malformed_total()},
          {"rejected", rejected},
          {"rejected_total", rejected_total()}};
}

std::string MotorServerStats::summary() const {
  std::ostringstream out;
  out << "received " << received << ", applied " << applied << ", stale " << stale << ", duplicates " << duplicates
      << ", gaps " << gaps << ", malformed " << malformed_total();
  std::string reasons;
  for (const auto& [reason, n] : malformed) {
    if (n > 0) reasons += (reasons.empty() ? "" : ", ") + reason + " " + std::to_string(n);
  }
  if (!reasons.empty()) out << " (" << reasons << ")";
  out << ", rejected " << rejected_total();
  reasons.clear();
  for (const auto& [reason, n] : rejected) {
    if (n > 0) reasons += (reasons.empty() ? "" : ", ") + reason + " " + std::to_string(n);
  }
  if (!reasons.empty()) out << " (" << reasons << ")";
  out << ", holding " << (holding ? "yes" : "no");
  return out.str();
}

MotorServer::MotorServer(MotorServerOptions options) : options_(std::move(options)), stats_(fresh_stats()) {
  if (options_.model) {
    joints_ = options_.model->dof();
    if (options_.joints != 0 && options_.joints != joints_) {
      throw Error("the motor server was given " + std::to_string(options_.joints) + " joints, but robot model '" +
                  options_.model->name() + "' has " + std::to_string(joints_) + " degrees of freedom");
    }
  } else {
    joints_ = options_.joints;
  }
  if (joints_ == 0) {
    throw Error(
        "the motor server needs to know how many joints it drives: give it a robot model with at least "
        "one degree of freedom or a joint count");
  }
  if (joints_ > udp::kMaxJoints) {
    throw Error("the motor server cannot drive " + std::to_string(joints_) + " joints; the protocol allows " +
                std::to_string(udp::kMaxJoints));
  }
  if (!(options_.hold_after_s > 0.0) || !std::isfinite(options_.hold_after_s)) {
    throw Error("the motor server's hold time must be a positive number of seconds, not " +
                std::to_string(options_.hold_after_s));
  }
  if (!options_.initial_positions.empty()) {
    if (options_.initial_positions.size() != joints_) {
      throw Error("the motor server drives " + std::to_string(joints_) + " joints but was given " +
                  std::to_string(options_.initial_positions.size()) + " initial positions");
    }
    positions_ = options_.initial_positions;
    if (const std::string problem = refuse_command(positions_); !problem.empty()) {
      throw Error("the motor server's initial positions are unusable: " + problem);
    }
  } else if (options_.model) {
    const Eigen::VectorXd neutral = options_.model->neutral_configuration();
    positions_.assign(neutral.data(), neutral.data() + neutral.size());
  } else {
    positions_.assign(joints_, 0.0);
  }
  velocities_.assign(joints_, 0.0);

  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(options_.port);
  if (::inet_pton(AF_INET, options_.bind_address.c_str(), &address.sin_addr) != 1) {
    throw Error("the motor server's bind address '" + options_.bind_address +
                "' is not an IPv4 address such as 127.0.0.1");
  }
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw Error(std::string("the motor server cannot open a UDP socket: ") + std::strerror(errno));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const int error = errno;
    ::close(fd_);
    fd_ = -1;
    throw Error("the motor server cannot bind UDP " + endpoint(options_.bind_address, options_.port) + ": " +
                std::strerror(error));
  }
  // Room for bursts (the kernel caps it at net.core.rmem_max).
  const int buffer = 1 << 20;
  (void)::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &buffer, sizeof buffer);
  socklen_t length = sizeof address;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&address), &length);
  port_ = ntohs(address.sin_port);
}

MotorServer::~MotorServer() {
  stop();
  if (fd_ >= 0) ::close(fd_);
}

std::string MotorServer::refuse_command(const std::vector<double>& positions) const {
  if (!options_.model) return {};
  const Eigen::VectorXd& lower = options_.model->lower_limits();
  const Eigen::VectorXd& upper = options_.model->upper_limits();
  constexpr double kTolerance = 1e-9;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    if (positions[i] < lower[k] - kTolerance || positions[i] > upper[k] + kTolerance) {
      const std::string joint = options_.model->joints()[options_.model->dof_joints()[i]].name;
      std::ostringstream out;
      out << "joint '" << joint << "' at " << positions[i] << " is outside its limits [" << lower[k] << ", " << upper[k]
          << "]";
      return out.str();
    }
  }
  return {};
}

void MotorServer::send_state(const sockaddr_in& to, double now) {
  udp::Packet state;
  state.kind = udp::PacketKind::State;
  state.sequence = ++state_sequence_;
  state.sender_time = now;
  state.positions = positions_;
  state.velocities = velocities_;
  udp::ControllerStatus& s = state.status;
  s.flags = (stats_.holding ? udp::kStateHolding : 0u) | (stats_.applied > 0 ? udp::kStateApplied : 0u);
  s.applied_sequence = stats_.last_applied_sequence;
  s.applied_guard_sequence = last_guard_sequence_;
  s.received = stats_.received;
  s.applied = stats_.applied;
  s.stale = stats_.stale;
  s.duplicates = stats_.duplicates;
  s.gaps = stats_.gaps;
  s.malformed = stats_.malformed_total();
  udp::encode(state, out_);
  if (::sendto(fd_, out_.data(), out_.size(), MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
      static_cast<ssize_t>(out_.size())) {
    stats_.states_sent++;
  }
}

void MotorServer::handle(const std::uint8_t* data, std::size_t size, const sockaddr_in& from, double now) {
  std::optional<std::pair<std::uint64_t, std::vector<double>>> applied;
  {
    std::lock_guard lock(mutex_);
    stats_.received++;
    auto warn_once = [&](const std::string& reason, const std::string& detail) {
      if (warned_[reason]) {
        log().debug("motor server: {}", detail);
        return;
      }
      warned_[reason] = true;
      log().warn("motor server: {} (counted as {}; further ones are counted without a message)", detail, reason);
    };
    const udp::DecodeResult decoded = udp::decode(std::span<const std::uint8_t>(data, size));
    if (!decoded.ok()) {
      const std::string reason = udp::to_string(decoded.error);
      stats_.malformed[reason]++;
      warn_once(reason, "dropped a packet from " + endpoint(from) + ": " + decoded.detail);
      return;
    }
    const udp::Packet& p = decoded.packet;
    switch (p.kind) {
      case udp::PacketKind::Hello:
        stats_.hellos++;
        if (p.joints != joints_) {
          warn_once("hello_joint_count", "a driver that drives " + std::to_string(p.joints) +
                                             " joints said hello; this server drives " + std::to_string(joints_));
        }
        send_state(from, now);
        return;
      case udp::PacketKind::Heartbeat:
        stats_.heartbeats++;
        send_state(from, now);
        return;
      case udp::PacketKind::State:
        stats_.rejected["unexpected_kind"]++;
        warn_once("unexpected_kind", "dropped a state packet: a motor server receives commands, not states");
        return;
      case udp::PacketKind::Command:
        break;
    }
    if (p.positions.size() != joints_) {
      stats_.rejected["wrong_joint_count"]++;
      warn_once("wrong_joint_count", "refused command " + std::to_string(p.sequence) + ": it has " +
                                         std::to_string(p.positions.size()) + " joints, this server drives " +
                                         std::to_string(joints_));
      send_state(from, now);
      return;
    }
    if (const std::string problem = refuse_command(p.positions); !problem.empty()) {
      stats_.rejected["out_of_limits"]++;
      warn_once("out_of_limits", "refused command " + std::to_string(p.sequence) + ": " + problem);
      send_state(from, now);
      return;
    }
    const std::uint64_t last = stats_.last_applied_sequence;
    if (stats_.applied > 0 && p.sequence == last) {
      stats_.duplicates++;
    } else if (p.sequence <= last) {
      stats_.stale++;
    } else {
      stats_.gaps += p.sequence - last - 1;
      const double dt = p.sender_time - last_command_time_;
      const bool rate_known = stats_.applied > 0 && dt > 0.0 && dt <= 1.0;
      for (std::size_t i = 0; i < joints_; ++i) {
        velocities_[i] = rate_known ? (p.positions[i] - positions_[i]) / dt : 0.0;
      }
      positions_ = p.positions;
      last_command_time_ = p.sender_time;
      last_applied_at_ = now;
      last_guard_sequence_ = p.guard_sequence;
      stats_.applied++;
      stats_.last_applied_sequence = p.sequence;
      if (stats_.holding) stats_.holding = false;
      if (options_.on_applied) {
        applied.emplace(p.sequence, positions_);
      }
    }
    if (!applied) {
      send_state(from, now);
      return;
    }
  }
  // The callback runs without the lock (it may call stats()), and before the answer goes
  // out: whoever hears of an applied command can rely on its having been logged.
  options_.on_applied(applied->first, applied->second);
  std::lock_guard lock(mutex_);
  send_state(from, now);
}

void MotorServer::check_hold(double now) {
  std::lock_guard lock(mutex_);
  if (stats_.holding || stats_.applied == 0) return;
  if (now - last_applied_at_ < options_.hold_after_s) return;
  stats_.holding = true;
  stats_.holds++;
  std::fill(velocities_.begin(), velocities_.end(), 0.0);
  log().info("motor server: no command for {} s; holding position (last applied command {})", options_.hold_after_s,
             stats_.last_applied_sequence);
}

void MotorServer::poll(double timeout_s) {
  pollfd p{fd_, POLLIN, 0};
  const int ms = static_cast<int>(std::ceil(std::clamp(timeout_s, 0.0, 3600.0) * 1000.0));
  const int ready = ::poll(&p, 1, ms);
  if (ready > 0) {
    std::uint8_t buffer[65536];
    for (;;) {
      sockaddr_in from{};
      socklen_t length = sizeof from;
      const ssize_t n =
          ::recvfrom(fd_, buffer, sizeof buffer, MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from), &length);
      if (n < 0) break;  // EAGAIN: drained (or an ICMP error from a driver gone away)
      handle(buffer, static_cast<std::size_t>(n), from, steady_seconds());
    }
  }
  check_hold(steady_seconds());
}

void MotorServer::serve(const std::atomic<bool>& stop, double duration_s) {
  const double until = duration_s > 0.0 ? steady_seconds() + duration_s : std::numeric_limits<double>::infinity();
  while (!stop.load()) {
    const double left = until - steady_seconds();
    if (left <= 0.0) break;
    poll(std::min(left, 0.02));
  }
}

void MotorServer::start() {
  if (thread_.joinable()) return;
  stop_thread_.store(false);
  thread_ = std::thread([this] { serve(stop_thread_); });
}

void MotorServer::stop() {
  stop_thread_.store(true);
  if (thread_.joinable()) thread_.join();
}

MotorServerStats MotorServer::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

std::vector<double> MotorServer::positions() const {
  std::lock_guard lock(mutex_);
  return positions_;
}

}  // namespace selfsim::motor_system
