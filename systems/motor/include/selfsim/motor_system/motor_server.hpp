// MotorServer: the reference motor controller of the UDP joint-command protocol
// (udp_protocol.hpp). `selfsim motor-server` runs one; tests and benchmarks run it in
// process.
//
// For each datagram it receives: decode it (a refused one is counted by reason and gets
// no answer); answer a hello whose tag is the link key's with a welcome that opens a new
// session (udp_auth.hpp), pending until the first authentic packet of that session comes
// from the hello's sender: then it replaces the session before. Every other packet must
// belong to the session, carry its key's tag and come from its sender's address and port;
// one that does not is counted as unauthenticated (by reason) and gets no answer. Answer a
// heartbeat with a state packet; check a command (joint count, sequence not exhausted, the
// model's position limits, and the jump from the last applied command against the model's
// velocity limits), apply it only if its sequence is newer than the session's last applied
// one (an older one is counted as stale, an equal one as a duplicate, and dropped; a jump
// counts the skipped numbers as gaps), and answer it with a state packet carrying the
// current positions. When no command has been applied for `hold_after_s` it holds
// position (velocities zero, the holding flag in its states).
//
// The velocity check: a command may move joint i by at most
//     velocity_limit_i * elapsed * (1 + 1e-6) + 1e-9   (rad or m)
// from the last applied command, where elapsed is the difference of the two commands'
// sender times (the first command of a session: the server's own time since the last
// applied one), at most the server's own elapsed time plus `jitter_s` (a sender cannot
// claim more time than passed), and at most `hold_after_s`. Joints without a positive
// finite velocity limit are not checked.
//
// Threading: poll()/serve() run on one thread (or start() runs them on its own);
// stats() and positions() may be called from any thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "selfsim/motor_system/udp_auth.hpp"
#include "selfsim/robot/robot_model.hpp"

struct sockaddr_in;

namespace selfsim::motor_system {

struct MotorServerOptions {
  std::string bind_address = "127.0.0.1";          // IPv4
  std::uint16_t port = 9750;                       // 0: any free port (port() says which)
  std::size_t joints = 0;                          // the joint count when there is no model
  std::shared_ptr<const robot::RobotModel> model;  // joint count, position and velocity limits, if given
  // Without a model the server knows no limits and refuses to start unless this says so.
  bool no_limits = false;
  std::optional<udp::Key> key;            // the link key (required)
  std::vector<double> initial_positions;  // empty: the model's neutral configuration, or zeros
  double hold_after_s = 0.5;
  double jitter_s = 0.05;  // network jitter the velocity check allows for (see above)
  // Called on the serving thread with each applied command's sequence and positions.
  std::function<void(std::uint64_t sequence, const std::vector<double>& positions)> on_applied;
};

// What the server counted since it started.
struct MotorServerStats {
  std::uint64_t received = 0;    // datagrams
  std::uint64_t applied = 0;     // commands applied
  std::uint64_t stale = 0;       // commands older than the last applied one (dropped)
  std::uint64_t duplicates = 0;  // commands equal to the last applied one (dropped)
  std::uint64_t gaps = 0;        // sequence numbers the applied commands skipped
  std::uint64_t hellos = 0;      // authentic hellos (each answered with a welcome)
  std::uint64_t sessions = 0;    // sessions established (the first authentic packet after a welcome)
  std::uint64_t heartbeats = 0;
  std::uint64_t states_sent = 0;            // states and welcomes
  std::uint64_t holds = 0;                  // times it began holding
  std::uint64_t last_applied_sequence = 0;  // in the current session
  std::uint64_t session = 0;                // the current session's id (0: none yet)
  std::string session_sender;               // its sender, "ADDRESS:PORT" ("" before the first)
  bool holding = true;
  // Refused by decode(), by reason (udp::to_string(PacketError)); every reason is present.
  std::map<std::string, std::uint64_t> malformed;
  // Refused for their authentication, never answered: "bad_tag" (not the tag of the link
  // key for a hello, of its session's key otherwise), "unknown_session" (no handshake, or
  // a session that is over), "wrong_sender" (an authentic packet of the session from
  // another address or port).
  std::map<std::string, std::uint64_t> unauthenticated;
  // Authentic but refused: "wrong_joint_count", "out_of_limits", "too_fast" (a jump the
  // velocity limits do not allow), "sequence_exhausted" (udp::kSequenceEnd),
  // "unexpected_kind".
  std::map<std::string, std::uint64_t> rejected;

  [[nodiscard]] std::uint64_t malformed_total() const;
  [[nodiscard]] std::uint64_t unauthenticated_total() const;
  [[nodiscard]] std::uint64_t rejected_total() const;
  [[nodiscard]] nlohmann::json to_json() const;
  // "received 10, applied 8, stale 1, duplicates 1, gaps 0, malformed 0 (...),
  // unauthenticated 0, rejected 0, sessions 1, holding no".
  [[nodiscard]] std::string summary() const;
};

class MotorServer {
 public:
  // Binds the UDP socket. Throws selfsim::Error naming the address and port if it cannot,
  // or when the options are inconsistent (no key, no model without no_limits, no joints, a
  // joint count that differs from the model's, initial positions of the wrong size or
  // outside the limits).
  explicit MotorServer(MotorServerOptions options);
  ~MotorServer();
  MotorServer(const MotorServer&) = delete;
  MotorServer& operator=(const MotorServer&) = delete;

  [[nodiscard]] std::uint16_t port() const { return port_; }
  [[nodiscard]] const std::string& bind_address() const { return options_.bind_address; }
  [[nodiscard]] std::size_t joints() const { return joints_; }
  [[nodiscard]] double hold_after_s() const { return options_.hold_after_s; }

  // Handles every datagram that arrives within `timeout_s`, then the hold timer.
  void poll(double timeout_s);
  // Serves until `stop` becomes true or `duration_s` passes (0: no limit).
  void serve(const std::atomic<bool>& stop, double duration_s = 0.0);
  // Serves on a thread of its own until stop() (or destruction).
  void start();
  void stop();

  [[nodiscard]] MotorServerStats stats() const;
  [[nodiscard]] std::vector<double> positions() const;

 private:
  // An IPv4 address and port, in network byte order.
  struct Endpoint {
    std::uint32_t address = 0;
    std::uint16_t port = 0;
    bool operator==(const Endpoint&) const = default;
  };
  // A session: opened by a welcome (pending), established by its first authentic packet.
  struct SessionSlot {
    udp::Session session;
    Endpoint sender;
    udp::Nonce driver_nonce{};
    udp::Nonce server_nonce{};
  };

  void handle(const std::uint8_t* data, std::size_t size, const sockaddr_in& from, double now);
  void handle_hello(const udp::Packet& hello, const sockaddr_in& from, double now);
  void send_state(const SessionSlot& slot, double now, bool welcome);
  void check_hold(double now);
  [[nodiscard]] std::string refuse_command(const std::vector<double>& positions) const;
  [[nodiscard]] std::string too_fast(const std::vector<double>& positions, double elapsed_s) const;
  [[nodiscard]] udp::ControllerStatus status() const;

  MotorServerOptions options_;
  std::size_t joints_ = 0;
  int fd_ = -1;
  std::uint16_t port_ = 0;

  mutable std::mutex mutex_;  // guards everything below
  std::vector<double> positions_;
  std::vector<double> velocities_;
  std::optional<SessionSlot> active_;
  std::vector<SessionSlot> pending_;   // welcomed, not yet established; the newest last
  std::uint64_t session_applied_ = 0;  // commands applied in the current session
  double last_command_time_ = 0.0;     // sender time of the session's last applied command
  double last_applied_at_ = 0.0;       // our steady clock when the last command was applied (or we started)
  std::uint64_t last_guard_sequence_ = 0;
  std::uint64_t state_sequence_ = 0;  // per session
  MotorServerStats stats_;
  std::map<std::string, bool> warned_;  // reasons already logged once
  std::vector<std::uint8_t> out_;

  std::atomic<bool> stop_thread_{false};
  std::thread thread_;
};

}  // namespace selfsim::motor_system
