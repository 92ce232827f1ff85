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
#include "selfsim/motor_system/udp_auth.hpp"
#include "selfsim/motor_system/udp_protocol.hpp"
#include "selfsim/util/error.hpp"

namespace selfsim::motor_system {

namespace {

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string endpoint(const std::string& address, std::uint16_t port) { return address + ":" + std::to_string(port); }

// Nonces compared in constant time.
bool same_nonce(const udp::Nonce& a, const udp::Nonce& b) {
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::string endpoint(const sockaddr_in& address) {
  char text[INET_ADDRSTRLEN] = "?";
  ::inet_ntop(AF_INET, &address.sin_addr, text, sizeof text);
  return endpoint(text, ntohs(address.sin_port));
}

// How many welcomed sessions wait for their first packet at most (a replayed hello opens
// one that never comes; the oldest goes first).
constexpr std::size_t kMaxPending = 8;

MotorServerStats fresh_stats() {
  MotorServerStats s;
  for (auto e : udp::all_packet_errors()) s.malformed[udp::to_string(e)] = 0;
  for (const char* reason : {"bad_tag", "unknown_session", "wrong_sender"}) s.unauthenticated[reason] = 0;
  for (const char* reason : {"wrong_joint_count", "out_of_limits", "too_fast", "sequence_exhausted", "unexpected_kind"})
    s.rejected[reason] = 0;
  return s;
}

std::uint64_t total(const std::map<std::string, std::uint64_t>& counts) {
  std::uint64_t sum = 0;
  for (const auto& [reason, n] : counts) sum += n;
  return sum;
}

// "N (reason n, reason n)" with the non-zero reasons.
std::string with_reasons(const std::map<std::string, std::uint64_t>& counts) {
  std::string text = std::to_string(total(counts));
  std::string reasons;
  for (const auto& [reason, n] : counts) {
    if (n > 0) reasons += (reasons.empty() ? "" : ", ") + reason + " " + std::to_string(n);
  }
  if (!reasons.empty()) text += " (" + reasons + ")";
  return text;
}

}  // namespace

std::uint64_t MotorServerStats::malformed_total() const { return total(malformed); }
std::uint64_t MotorServerStats::unauthenticated_total() const { return total(unauthenticated); }
std::uint64_t MotorServerStats::rejected_total() const { return total(rejected); }

nlohmann::json MotorServerStats::to_json() const {
  return {{"received", received},
          {"applied", applied},
          {"stale", stale},
          {"duplicates", duplicates},
          {"gaps", gaps},
          {"hellos", hellos},
          {"sessions", sessions},
          {"session", session},
          {"session_sender", session_sender},
          {"heartbeats", heartbeats},
          {"states_sent", states_sent},
          {"holds", holds},
          {"holding", holding},
          {"last_applied_sequence", last_applied_sequence},
          {"malformed", malformed},
          {"malformed_total", malformed_total()},
          {"unauthenticated", unauthenticated},
          {"unauthenticated_total", unauthenticated_total()},
          {"rejected", rejected},
          {"rejected_total", rejected_total()}};
}

std::string MotorServerStats::summary() const {
  std::ostringstream out;
  out << "received " << received << ", applied " << applied << ", stale " << stale << ", duplicates " << duplicates
      << ", gaps " << gaps << ", malformed " << with_reasons(malformed) << ", unauthenticated "
      << with_reasons(unauthenticated) << ", rejected " << with_reasons(rejected) << ", sessions " << sessions
      << ", holding " << (holding ? "yes" : "no");
  return out.str();
}

MotorServer::MotorServer(MotorServerOptions options) : options_(std::move(options)), stats_(fresh_stats()) {
  if (!options_.key) {
    throw Error(
        "the motor server needs the link key its drivers share (a key file: `selfsim motor-server --key FILE`; "
        "make one with --new-key FILE)");
  }
  if (!options_.model && !options_.no_limits) {
    throw Error(
        "the motor server knows no joint limits without a robot model and would apply any position at any speed: "
        "give it the model (--robot URDF), or say so explicitly (--no-limits)");
  }
  if (!(options_.jitter_s >= 0.0) || !std::isfinite(options_.jitter_s)) {
    throw Error("the motor server's jitter allowance must be a non-negative number of seconds, not " +
                std::to_string(options_.jitter_s));
  }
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
  last_applied_at_ = steady_seconds();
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

std::string MotorServer::too_fast(const std::vector<double>& positions, double elapsed_s) const {
  if (!options_.model) return {};
  const Eigen::VectorXd& limit = options_.model->velocity_limits();
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const double v = limit[static_cast<Eigen::Index>(i)];
    if (!(v > 0.0) || !std::isfinite(v)) continue;
    const double step = std::abs(positions[i] - positions_[i]);
    const double allowed = v * elapsed_s * (1.0 + 1e-6) + 1e-9;
    if (step > allowed) {
      const std::string joint = options_.model->joints()[options_.model->dof_joints()[i]].name;
      std::ostringstream out;
      out << "joint '" << joint << "' would jump " << step << " in " << elapsed_s << " s, more than its velocity limit "
          << v << " allows (" << allowed << ")";
      return out.str();
    }
  }
  return {};
}

udp::ControllerStatus MotorServer::status() const {
  udp::ControllerStatus s;
  s.flags = (stats_.holding ? udp::kStateHolding : 0u) | (stats_.applied > 0 ? udp::kStateApplied : 0u);
  s.applied_sequence = stats_.last_applied_sequence;
  s.applied_guard_sequence = last_guard_sequence_;
  s.received = stats_.received;
  s.applied = stats_.applied;
  s.stale = stats_.stale;
  s.duplicates = stats_.duplicates;
  s.gaps = stats_.gaps;
  s.malformed = stats_.malformed_total();
  s.unauthenticated = stats_.unauthenticated_total();
  s.rejected = stats_.rejected_total();
  return s;
}

void MotorServer::send_state(const SessionSlot& slot, double now, bool welcome) {
  udp::Packet state;
  state.kind = welcome ? udp::PacketKind::Welcome : udp::PacketKind::State;
  state.session = slot.session.id;
  state.sequence = welcome ? 0 : ++state_sequence_;
  state.sender_time = now;
  state.positions = positions_;
  state.velocities = velocities_;
  state.status = status();
  if (welcome) {
    state.driver_nonce = slot.driver_nonce;
    state.server_nonce = slot.server_nonce;
  }
  // A welcome is sealed with the link key (the driver has no session key yet), a state
  // with its session's.
  udp::encode_sealed(state, welcome ? *options_.key : slot.session.key, out_);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr.s_addr = slot.sender.address;
  to.sin_port = slot.sender.port;
  if (::sendto(fd_, out_.data(), out_.size(), MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
      static_cast<ssize_t>(out_.size())) {
    stats_.states_sent++;
  }
}

void MotorServer::handle_hello(const udp::Packet& hello, const sockaddr_in& from, double now) {
  const Endpoint sender{from.sin_addr.s_addr, from.sin_port};
  stats_.hellos++;
  if (hello.joints != joints_ && !warned_["hello_joint_count"]) {
    warned_["hello_joint_count"] = true;
    log().warn("motor server: a driver that drives {} joints said hello from {}; this server drives {}", hello.joints,
               endpoint(from), joints_);
  }
  // The same hello again (a resend, or a late copy): the same welcome, so whichever copy
  // the driver takes, both ends agree on the session.
  auto same = [&](const SessionSlot& slot) {
    return slot.sender == sender && same_nonce(slot.driver_nonce, hello.driver_nonce);
  };
  if (active_ && same(*active_)) {
    send_state(*active_, now, true);
    return;
  }
  for (const SessionSlot& slot : pending_) {
    if (same(slot)) {
      send_state(slot, now, true);
      return;
    }
  }
  SessionSlot slot;
  slot.sender = sender;
  slot.driver_nonce = hello.driver_nonce;
  slot.server_nonce = udp::random_nonce();
  slot.session = udp::derive_session(*options_.key, slot.driver_nonce, slot.server_nonce);
  if (pending_.size() >= kMaxPending) pending_.erase(pending_.begin());
  pending_.push_back(std::move(slot));
  send_state(pending_.back(), now, true);
}

void MotorServer::handle(const std::uint8_t* data, std::size_t size, const sockaddr_in& from, double now) {
  std::optional<std::pair<std::uint64_t, std::vector<double>>> applied;
  const std::span<const std::uint8_t> datagram(data, size);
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
    const udp::DecodeResult decoded = udp::decode(datagram);
    if (!decoded.ok()) {
      const std::string reason = udp::to_string(decoded.error);
      stats_.malformed[reason]++;
      warn_once(reason, "dropped a packet from " + endpoint(from) + ": " + decoded.detail);
      return;
    }
    const udp::Packet& p = decoded.packet;
    auto what = [&] { return std::string("a ") + udp::to_string(p.kind) + " from " + endpoint(from); };
    auto unauthenticated = [&](const std::string& reason, const std::string& detail) {
      stats_.unauthenticated[reason]++;
      warn_once(reason, "refused " + what() + ": " + detail);
    };
    switch (p.kind) {
      case udp::PacketKind::Hello:
        if (!udp::authentic(datagram, *options_.key)) {
          unauthenticated("bad_tag", "its tag is not this server's link key's (a driver with another key, or none)");
          return;
        }
        handle_hello(p, from, now);
        return;
      case udp::PacketKind::State:
      case udp::PacketKind::Welcome:
        stats_.rejected["unexpected_kind"]++;
        warn_once("unexpected_kind", "dropped " + what() + ": a motor server receives commands, not states");
        return;
      case udp::PacketKind::Heartbeat:
      case udp::PacketKind::Command:
        break;
    }

    // The session: the established one, or a welcomed one whose first packet this is.
    SessionSlot* slot = nullptr;
    bool pending = false;
    if (active_ && active_->session.id == p.session) {
      slot = &*active_;
    } else {
      for (auto it = pending_.rbegin(); it != pending_.rend() && !slot; ++it) {
        if (it->session.id == p.session) {
          slot = &*it;
          pending = true;
        }
      }
    }
    if (!slot) {
      unauthenticated("unknown_session",
                      "session " + std::to_string(p.session) +
                          " is not one this server opened (no handshake, or a session that is over)");
      return;
    }
    if (!udp::authentic(datagram, slot->session.key)) {
      unauthenticated("bad_tag", "its tag is not the key's of session " + std::to_string(p.session));
      return;
    }
    const Endpoint sender{from.sin_addr.s_addr, from.sin_port};
    if (!(slot->sender == sender)) {
      unauthenticated("wrong_sender", "session " + std::to_string(p.session) + " belongs to another sender");
      return;
    }
    if (pending) {
      // A new session replaces the one before (a restarted driver, or a new handshake).
      SessionSlot established = std::move(*slot);
      pending_.clear();
      const std::string replaced = active_ ? " (it replaces session " + std::to_string(active_->session.id) + " with " +
                                                 stats_.session_sender + ")"
                                           : "";
      active_ = std::move(established);
      stats_.sessions++;
      stats_.session = active_->session.id;
      stats_.session_sender = endpoint(from);
      stats_.last_applied_sequence = 0;
      session_applied_ = 0;
      state_sequence_ = 0;
      log().info("motor server: session {} with {} established{}", active_->session.id, endpoint(from), replaced);
    }
    const SessionSlot& session = *active_;

    if (p.kind == udp::PacketKind::Heartbeat) {
      stats_.heartbeats++;
      send_state(session, now, false);
      return;
    }
    if (p.positions.size() != joints_) {
      stats_.rejected["wrong_joint_count"]++;
      warn_once("wrong_joint_count", "refused command " + std::to_string(p.sequence) + ": it has " +
                                         std::to_string(p.positions.size()) + " joints, this server drives " +
                                         std::to_string(joints_));
      send_state(session, now, false);
      return;
    }
    if (p.sequence >= udp::kSequenceEnd) {
      stats_.rejected["sequence_exhausted"]++;
      warn_once("sequence_exhausted",
                "refused command " + std::to_string(p.sequence) + " of session " + std::to_string(session.session.id) +
                    ": sequence numbers end below it; the driver must open a new session (a new hello)");
      send_state(session, now, false);
      return;
    }
    if (const std::string problem = refuse_command(p.positions); !problem.empty()) {
      stats_.rejected["out_of_limits"]++;
      warn_once("out_of_limits", "refused command " + std::to_string(p.sequence) + ": " + problem);
      send_state(session, now, false);
      return;
    }
    const std::uint64_t last = stats_.last_applied_sequence;
    if (session_applied_ > 0 && p.sequence == last) {
      stats_.duplicates++;
    } else if (p.sequence <= last) {
      stats_.stale++;
    } else {
      // How long the joints had to get there: the sender's time since the session's last
      // applied command, but no more than passed here (plus jitter), nor than the hold time.
      const double here = now - last_applied_at_;
      double elapsed = here + options_.jitter_s;
      if (session_applied_ > 0) elapsed = std::min(elapsed, std::max(0.0, p.sender_time - last_command_time_));
      elapsed = std::min(elapsed, options_.hold_after_s);
      if (const std::string problem = too_fast(p.positions, elapsed); !problem.empty()) {
        stats_.rejected["too_fast"]++;
        warn_once("too_fast", "refused command " + std::to_string(p.sequence) + ": " + problem);
        send_state(session, now, false);
        return;
      }
      stats_.gaps += p.sequence - last - 1;
      const double dt = p.sender_time - last_command_time_;
      const bool rate_known = session_applied_ > 0 && dt > 0.0 && dt <= 1.0;
      for (std::size_t i = 0; i < joints_; ++i) {
        velocities_[i] = rate_known ? (p.positions[i] - positions_[i]) / dt : 0.0;
      }
      positions_ = p.positions;
      last_command_time_ = p.sender_time;
      last_applied_at_ = now;
      last_guard_sequence_ = p.guard_sequence;
      stats_.applied++;
      session_applied_++;
      stats_.last_applied_sequence = p.sequence;
      if (stats_.holding) stats_.holding = false;
      if (options_.on_applied) {
        applied.emplace(p.sequence, positions_);
      }
    }
    if (!applied) {
      send_state(session, now, false);
      return;
    }
  }
  // The callback runs without the lock (it may call stats()), and before the answer goes
  // out: whoever hears of an applied command can rely on its having been logged.
  options_.on_applied(applied->first, applied->second);
  std::lock_guard lock(mutex_);
  if (active_) send_state(*active_, now, false);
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
